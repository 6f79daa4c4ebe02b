"""The ``wcsph`` command line.

    wcsph run DECK [--variant NAME] [--set key.path=value ...] [--out DIR] [--force] [--quiet]
    wcsph run DECK --resume DIR [--set time.t_end=...]
    wcsph check DECK [--set ...]
    wcsph schema [--out FILE]
    wcsph render RUN_DIR --time T [--time T ...] [--field F] [--window X0 X1 Y0 Y1] [--out PATH]
    wcsph compare RUN [--partial]
    wcsph sweep SWEEP [--out DIR] [--scheduler ADDRESS] [--workers N] [--threads N] [--rerun-failed] [--rerun-stale]

Exit codes: 0 done, 2 bad deck (or bad command line), 3 the run became
unstable, 4 stopped by SIGINT/SIGTERM with a checkpoint written, 5 a file
could not be written (disk full, no permission), 6 stopped at time.max_steps
with a checkpoint written, 1 anything else.  Errors are one clear message, never a traceback
(set WCSPH_DEBUG=1 to see one).
"""

import json
import os
import sys
from pathlib import Path

import click

from wcsph.errors import DeckError, InstabilityError, Interrupted, ScoreError, StepLimit

SET_HELP = (
    "override a deck value, e.g. --set particles.dx=0.002 (repeatable; TOML literal); a gauge by name: "
    "--set gauges.NAME.x=1.5; an inline table sets the keys it names and keeps the others (a new kind "
    "replaces the table)"
)


def _fail(message, code):
    click.echo(message, err=True)
    sys.exit(code)


def _guard(fn):
    """Turn the project's exceptions into messages and exit codes."""

    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except DeckError as e:  # a command line's own mistake (--time, RUN_DIR) is no deck's
            label = (
                "deck error"
                if any(not (str(k).startswith("-") or str(k).isupper()) for k, _, _ in e.problems)
                else "error"
            )
            _fail(f"{label}:\n" + "\n".join("  " + line for line in e.render().splitlines()), 2)
        except InstabilityError as e:
            _fail(f"error: run {e}", 3)
        except Interrupted as e:
            _fail(f"interrupted: {e}", 4)
        except StepLimit as e:
            _fail(f"stopped: {e}", 6)
        except ScoreError as e:
            _fail(f"error: {e}", 1)
        except KeyboardInterrupt:
            _fail("interrupted", 130)
        except BrokenPipeError:  # stdout closed by a pager or `head`: nothing more to say, nowhere to say it
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            sys.exit(1)
        except OSError as e:
            where = f" {e.filename}" if e.filename else ""
            kept = "; the last checkpoint is intact" if fn.__name__ == "run" else ""
            _fail(f"error: cannot write{where}: {e.strerror or e}{kept}", 5)
        except SystemExit:
            raise
        except Exception as e:  # noqa: BLE001 - the promise is: no traceback, exit 1
            if os.environ.get("WCSPH_DEBUG"):
                raise
            _fail(f"error: {type(e).__name__}: {e}", 1)

    wrapper.__name__ = fn.__name__
    wrapper.__doc__ = fn.__doc__
    return wrapper


@click.group()
@click.version_option(package_name="wcsph")
def main():
    """wcsph: 2D weakly-compressible SPH for dam breaks and coastal waves."""


def _load(deck_path, sets, variant=None):
    from wcsph.deck.load import load_deck

    return load_deck(deck_path, sets, variant=variant)


VARIANT_HELP = "apply the deck's [variants.NAME] overrides (before any --set), e.g. --variant paper"


def _prepare_out(out, deck, force, resume):
    from wcsph.driver import runlock
    from wcsph.driver.simulation import OWN_FILES

    if resume and not out.is_dir():
        _fail(f"error: --resume {out}: no such folder (nothing to resume; a new run takes --out)", 2)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        _fail(f"error: cannot create {out}: {e.strerror}", 5)
    try:
        runlock.acquire(out, "--resume" if resume else "--out")  # before anything is deleted or compiled
    except OSError as e:
        _fail(f"error: cannot write into {out}: {e.strerror}", 5)
    # every file this run would write, where one is there already (a gauge's CSV may be a user's own file)
    ours = [
        p
        for p in [out / f for f in OWN_FILES]
        + sorted(out.glob("particles_*.vtu"))
        + [out / f"{g.name}.csv" for g in deck.gauges]
        if p.exists()
    ]
    if resume:
        if not (out / "checkpoint.npz").exists():
            _fail(f"error: --resume {out}: no checkpoint.npz there", 2)
        return
    if ours and not force:
        _fail(
            f"error: {out} holds files this run would write ({', '.join(p.name for p in ours[:3])}"
            f"{', ...' if len(ours) > 3 else ''}): an earlier run's; use --force to replace them "
            f"or --out to choose another folder",
            2,
        )
    if force:
        for path in ours:
            path.unlink()
    probe = out / ".wcsph-write-test"
    try:
        probe.write_text("")
        probe.unlink()
    except OSError as e:
        _fail(f"error: cannot write into {out}: {e.strerror}", 5)


@main.command()
@click.argument("deck", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE", help=SET_HELP)
@click.option("--variant", default=None, metavar="NAME", help=VARIANT_HELP)
@click.option("--out", type=click.Path(file_okay=False), help="output folder [runs/<deck name>/]")
@click.option("--force", is_flag=True, help="replace an earlier run in the output folder")
@click.option(
    "--resume",
    type=click.Path(file_okay=False),
    default=None,
    metavar="DIR",
    help="continue the run in DIR from its checkpoint (time.t_end may be extended with --set)",
)
@click.option("--quiet", is_flag=True, help="print nothing but errors")
@click.option(
    "--progress",
    type=click.Choice(["auto", "bar", "plain"]),
    default="auto",
    help="progress display [auto: a bar on a terminal, a line per frame otherwise]",
)
@_guard
def run(deck, sets, variant, out, force, resume, quiet, progress):
    """Run DECK (a TOML file) and write VTU frames, gauges and run.json."""
    from wcsph.driver import runlock
    from wcsph.driver.progress import Reporter
    from wcsph.driver.simulation import run as run_scene
    from wcsph.scene.build import build

    for option, folder in (("--out", out), ("--resume", resume)):
        if folder is not None and not str(folder).strip():
            _fail(f"error: {option} '': an empty folder name (the run would go into the current folder); name one", 2)
    out, resume = (Path(f) if f is not None else None for f in (out, resume))
    d = _load(deck, sets, variant)
    scene = build(d, deck.parent)
    if resume and out and Path(out) != Path(resume):
        _fail("error: --resume DIR writes into DIR; leave out --out", 2)
    out = resume or out or Path("runs") / d.name
    try:
        _prepare_out(out, d, force, resume is not None)
        run_scene(scene, out, Reporter("quiet" if quiet else progress), resume=resume is not None)
    finally:  # (only a lock this process holds)
        runlock.release(out)


@main.command()
@click.argument("deck", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE", help=SET_HELP)
@click.option("--variant", default=None, metavar="NAME", help=VARIANT_HELP)
@_guard
def check(deck, sets, variant):
    """Validate DECK (and each of its [variants]) and print what a run would be, without running it."""
    from wcsph.deck.load import variant_decks
    from wcsph.scene.build import build

    d = _load(deck, sets, variant)
    scene = build(d, deck.parent)
    problems = []
    for name, other in variant_decks(deck, sets).items():  # each variant as `run --variant` would build it
        try:
            build(other, deck.parent)
        except DeckError as e:
            problems += [(f"variants.{name}: {k}", v, a) for k, v, a in e.problems]
    if problems:
        raise DeckError(problems)
    k = scene.derived
    rows = [
        ("deck", d.name),
        ("particles", f"{k.n_particles:,} ({k.n_fluid:,} fluid, {k.n_boundary:,} boundary)"),
        ("dx", f"{k.dx:.6g} m"),
        ("h", f"{k.h:.6g} m (h/dx = {k.h / k.dx:.3g})"),
        ("v_max", f"{k.v_max:.6g} m/s"),
        ("c0", f"{k.c0:.6g} m/s ({d.physics.eos.coef:g} v_max)"),
        ("B", f"{k.B:.6g} Pa"),
        ("mass", f"{k.mass_fluid:.6g} kg/m (fluid particle, rho0 dx^2)"),
        ("first dt", f"{k.dt0:.4g} s (CFL {d.time.cfl:g}, {d.time.dt_criterion})"),
        ("steps", f"~{k.steps_estimate:,} to t_end = {d.time.t_end:g} s"),
        (
            "frames",
            f"{int(d.time.t_end / d.output.every) + 1} (every {d.output.every:g} s)"
            if d.output.enabled
            else f"none (output disabled; health checked every {d.output.every:g} s)",
        ),
        ("domain", "x {:.4g}..{:.4g}, y {:.4g}..{:.4g} m".format(*k.domain)),
    ]
    for key, value in rows:
        click.echo(f"{key:>10}: {value}")
    for w in scene.warnings:
        click.echo(f"warning: {w}", err=True)


@main.command()
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), help="write to FILE instead of stdout")
@_guard
def schema(out):
    """Print the JSON Schema of a deck (for editors: completion and checking)."""
    from wcsph.deck.model import Deck

    text = json.dumps(Deck.model_json_schema(), indent=2) + "\n"
    if out:
        out.write_text(text)
    else:
        click.echo(text, nl=False)


@main.command()
@click.argument("run_dir", type=click.Path(path_type=Path))
@click.option(
    "--time",
    "times",
    type=float,
    multiple=True,
    required=True,
    metavar="T",
    help="physical time [s] to show; the nearest frame is used (repeatable)",
)
@click.option(
    "--field",
    default="pressure",
    show_default=True,
    metavar="NAME",
    help="colour by pressure, density, velocity (magnitude), kind or id",
)
@click.option("--fluid-only", is_flag=True, help="leave out the wall and paddle particles")
@click.option(
    "--out",
    type=click.Path(path_type=Path),
    default=None,
    metavar="PATH",
    help="a .png file (one time; several get _t<time>) or a folder [RUN_DIR]",
)
@click.option(
    "--clim",
    type=float,
    nargs=2,
    default=None,
    metavar="LO HI",
    help="colour range [min..max over the fluid of all chosen frames]",
)
@click.option(
    "--size", type=int, nargs=2, default=(1200, 500), show_default=True, metavar="W H", help="image size in pixels"
)
@click.option(
    "--window",
    type=float,
    nargs=4,
    default=None,
    metavar="X0 X1 Y0 Y1",
    help="draw only this rectangle [m] (e.g. the breaking zone) [every particle]",
)
@_guard
def render(run_dir, times, field, fluid_only, out, clim, size, window):
    """Draw the frames of RUN_DIR nearest to the --time values as PNG images."""
    from wcsph.tools.render import render_frames

    render_frames(
        run_dir, times, field=field, fluid_only=fluid_only, out=out, clim=clim, size=size, log=click.echo, window=window
    )


@main.command()
@click.argument("run_dir", metavar="RUN", type=click.Path(file_okay=False, path_type=Path))
@click.option(
    "--partial",
    is_flag=True,
    help="score a run that did not finish (metrics.json says complete: false and the time reached)",
)
@_guard
def compare(run_dir, partial):
    """Score the finished run in RUN against the reference its deck names; writes RUN/metrics.json."""
    from wcsph.tools.compare import compare as score_run

    out = score_run(run_dir, partial=partial)
    if not out["complete"]:
        click.echo(
            f"warning: {run_dir} is not done ({out['status']}, t = {out['t_reached']:.6g} of "
            f"{out['t_end']:g} s): these scores are of a partial run",
            err=True,
        )
    click.echo(
        f"{run_dir}: against {out['reference']['kind']}"
        + (f" ({out['reference'].get('file')})" if out["reference"].get("file") else "")
    )
    for key, value in out["metrics"].items():
        if isinstance(value, float):
            click.echo(f"  {key:>24}: {value:.6g}")
        elif isinstance(value, (int, str)):
            click.echo(f"  {key:>24}: {value}")
        elif isinstance(value, list) and value and not isinstance(value[0], dict):
            click.echo(f"  {key:>24}: {', '.join(f'{v:.6g}' for v in value)}")
    click.echo(f"wrote {run_dir / 'metrics.json'}")


@main.command()
@click.argument("sweep_file", metavar="SWEEP", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="sweep folder [the sweep file's out, or runs/<name>]",
)
@click.option(
    "--scheduler",
    default=None,
    metavar="ADDRESS",
    help="run on an existing Dask cluster (e.g. tcp://host:8786) instead of a local one",
)
@click.option("--workers", type=click.IntRange(1, 1024), default=None, help="local workers [cores // threads]")
@click.option("--threads", type=click.IntRange(1, 256), default=None, help="numba threads per point [1]")
@click.option("--rerun-failed", is_flag=True, help="run again the points that did not finish done")
@click.option("--rerun-stale", is_flag=True, help="run again the points that other solver code ran (code_sha)")
@click.option("--dry-run", is_flag=True, help="list the points and their overrides, run nothing")
@_guard
def sweep(sweep_file, out, scheduler, workers, threads, rerun_failed, rerun_stale, dry_run):
    """Run every point of SWEEP (a base deck and a grid of overrides) on Dask; writes table.csv."""
    from wcsph.tools.sweep.execute import execute
    from wcsph.tools.sweep.plan import load_plan

    plan = load_plan(sweep_file, out=out, workers=workers, threads=threads)
    if dry_run:
        for p in plan.points:
            click.echo(f"{p.label}: " + " ".join(f"--set {s}" for s in p.sets))
        return
    from wcsph.driver import runlock

    try:
        rows = execute(plan, scheduler=scheduler, rerun_failed=rerun_failed, log=click.echo, rerun_stale=rerun_stale)
    finally:
        runlock.release(plan.out)
    counts = {}
    for r in rows:
        counts[r.get("status")] = counts.get(r.get("status"), 0) + 1
    click.echo(f"table: {plan.out / 'table.csv'} (" + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) + ")")


if __name__ == "__main__":
    main()
