"""``make pareto``: error against solve time for every point of a sweep, PySPH beside wcsph.

    python -m wcsph.tools.pareto decks/sweeps/pareto_dam_break.toml [--pysph-python .pysph-venv/bin/python]

Runs the sweep (skipping points already done) and, on the same Dask cluster
and in the same run, PySPH's dam break at the sweep's ``report.pysph_dx``.
Writes ``docs/validation/<name>.csv`` (every point), ``<name>.png`` (one
panel per error of ``report.errors``: error against solve time, log-log, the
wcsph Pareto front drawn) and ``<name>.json`` (the front, the cheapest point
within each goal, and PySPH's time over wcsph's at equal or lower error).
Solve time is the stepping wall time without compilation (numba's cache,
PySPH's code generation), each point on one thread.
"""

import argparse
import csv
import io
import math
from pathlib import Path

from wcsph.deck.load import read_toml
from wcsph.io import atomic

DOCS = Path("docs/validation")


def _num(v):
    try:
        f = float(v)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def error_of(row, spec):
    v = _num(row.get(spec["column"]))
    if v is None:
        return None
    return abs(1.0 - v) if spec.get("transform") == "deviation_from_1" else abs(v)


def front(points):
    """The Pareto front of (time, error, row): nothing both cheaper and more accurate exists."""
    out, best = [], math.inf
    for t, e, r in sorted(points, key=lambda p: (p[0], p[1])):
        if e < best:
            out.append((t, e, r))
            best = e
    return out


def summarise(rows, spec):
    pts = [
        (_num(r.get("step_wall_s")), error_of(r, spec), r)
        for r in rows
        if r.get("status") == "done" and r.get("code", "wcsph") == "wcsph"
    ]
    pts = [p for p in pts if p[0] and p[1] is not None]
    fr = front(pts)
    goal = spec.get("goal")
    within = [p for p in fr if goal is not None and p[1] <= goal]
    out = {
        "error": spec["column"],
        "label": spec["label"],
        "goal": goal,
        "front": [{"point": r["point"], "step_wall_s": t, "error": e} for t, e, r in fr],
        "cheapest_within_goal": (
            {"point": within[0][2]["point"], "step_wall_s": within[0][0], "error": within[0][1]} if within else None
        ),
    }
    ratios = []
    for r in rows:
        if r.get("code") != "pysph" or r.get("status") != "done":
            continue
        t_p, e_p = _num(r.get("step_wall_s")), error_of(r, spec)
        if not t_p or e_p is None:
            continue
        ok = [p for p in fr if p[1] <= e_p]
        ratios.append(
            {
                "pysph_point": r["point"],
                "pysph_error": e_p,
                "pysph_step_wall_s": t_p,
                "wcsph_point": ok[0][2]["point"] if ok else None,
                "wcsph_step_wall_s": ok[0][0] if ok else None,
                "speedup": t_p / ok[0][0] if ok else None,
            }
        )
    out["pysph_over_wcsph_at_equal_error"] = sorted(ratios, key=lambda q: q["pysph_step_wall_s"])  # coarse first
    return out


def cheapest_meeting(rows, requirement):
    """The cheapest finished wcsph point that meets every bound of ``requirement`` (a list of error specs)."""
    ok = []
    for r in rows:
        if r.get("status") != "done" or r.get("code", "wcsph") != "wcsph" or not _num(r.get("step_wall_s")):
            continue
        errs = [error_of(r, spec) for spec in requirement]
        if all(e is not None and e <= spec["goal"] for e, spec in zip(errs, requirement)):
            ok.append((_num(r["step_wall_s"]), r, errs))
    if not ok:
        return None
    t, r, errs = min(ok, key=lambda p: p[0])
    return {
        "point": r["point"],
        "step_wall_s": t,
        "errors": dict(zip([s["column"] for s in requirement], errs)),
        "overrides": {k: r[k] for k in r if "." in k and r[k] not in (None, "")},
    }


def same_resolution(rows, variants=("base",)):
    """PySPH's solve time over wcsph's at the same dx, for the wcsph ``variants`` (like for like)."""
    out = []
    for p in (r for r in rows if r.get("code") == "pysph" and r.get("status") == "done"):
        for w in rows:
            if (
                w.get("code", "wcsph") == "wcsph"
                and w.get("status") == "done"
                and _num(w.get("particles.dx")) == _num(p.get("particles.dx"))
                and w["point"].split("_")[0] in variants
            ):
                out.append(
                    {
                        "dx": _num(p["particles.dx"]),
                        "wcsph_point": w["point"],
                        "pysph_step_wall_s": _num(p["step_wall_s"]),
                        "wcsph_step_wall_s": _num(w["step_wall_s"]),
                        "ratio": _num(p["step_wall_s"]) / _num(w["step_wall_s"]),
                        "pysph_steps": p.get("steps"),
                        "wcsph_steps": w.get("steps"),
                        "per_particle_step_ratio": _num(w["particle_steps_per_s"]) / _num(p["particle_steps_per_s"]),
                    }
                )
    return sorted(out, key=lambda q: (q["wcsph_point"].split("_")[0], -q["dx"]))


def plot(rows, specs, path, title):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    fig, axes = plt.subplots(1, len(specs), figsize=(5.6 * len(specs) + 2.2, 4.8), squeeze=False)
    variants = sorted({r["point"].split("_")[0] for r in rows if r.get("code", "wcsph") == "wcsph"})
    cmap = plt.get_cmap("tab10")
    for ax, spec in zip(axes[0], specs):
        for i, v in enumerate(variants):
            pts = [
                (_num(r.get("step_wall_s")), error_of(r, spec))
                for r in rows
                if r.get("code", "wcsph") == "wcsph" and r["point"].split("_")[0] == v and r.get("status") == "done"
            ]
            pts = sorted(p for p in pts if p[0] and p[1] is not None)
            if pts:
                ax.plot(*zip(*pts), "o-", color=cmap(i % 10), ms=5, lw=0.8, alpha=0.85, label=f"wcsph {v}")
        ps = sorted(
            (_num(r.get("step_wall_s")), error_of(r, spec))
            for r in rows
            if r.get("code") == "pysph" and r.get("status") == "done"
        )
        ps = [p for p in ps if p[0] and p[1] is not None]
        if ps:
            ax.plot(*zip(*ps), "s--", color="k", ms=7, mfc="none", label="PySPH 1.0b2 WCSPH")
        fr = summarise(rows, spec)["front"]
        if fr:
            ax.step(
                [p["step_wall_s"] for p in fr],
                [p["error"] for p in fr],
                where="post",
                color="crimson",
                lw=2.2,
                alpha=0.5,
                label="wcsph Pareto front",
            )
        if spec.get("goal"):
            ax.axhline(spec["goal"], color="grey", ls=":", lw=1, label="the case's goal")
        blown = [r for r in rows if r.get("status") not in ("done", None)]
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("solve time [s] (one thread, compilation excluded)")
        ax.set_ylabel(spec["label"])
        ax.grid(True, which="both", alpha=0.3)
        note = f"goal {spec['goal']:.3g}" if spec.get("goal") else ""
        if blown:
            note += f"; {len(blown)} point(s) did not finish (see the CSV)"
        ax.set_title(note, fontsize=9)
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="center right")
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0, 0.84, 1))
    atomic.save_figure(fig, path)


def write_csv(rows, path):
    cols = []
    for r in rows:
        cols += [k for k in r if k not in cols]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in sorted(rows, key=lambda r: (r.get("code", "wcsph"), r["point"])):
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})
    atomic.write_text(path, buf.getvalue())


def by_case(rows, labels, columns):
    """{case label: [its points, coarsest first]}, each point its dx, class, solve time and ``columns``: what a
    page quotes point by point (``{{ n:validation/NAME.json:by_case.LABEL.0.m_plateau_error }}``)."""
    out = {}
    for r in rows:
        if r.get("code", "wcsph") != "wcsph" or r.get("status") != "done":
            continue
        label = max((lb for lb in labels if r["point"].startswith(f"{lb}_")), key=len, default=None)
        if label is None:
            continue
        out.setdefault(label, []).append(
            {
                "dx": _num(r.get("particles.dx")),
                "class": r.get("class"),
                "step_wall_s": _num(r.get("step_wall_s")),
                **{c: _num(r.get(c)) for c in columns},
            }
        )
    for pts in out.values():
        pts.sort(key=lambda q: -(q["dx"] or 0.0))
    return out


def main(argv=None):
    from wcsph.tools.pareto.tasks import pysph_point
    from wcsph.tools.sweep.execute import execute
    from wcsph.tools.sweep.plan import load_plan

    ap = argparse.ArgumentParser(prog="python -m wcsph.tools.pareto", description=__doc__.splitlines()[0])
    ap.add_argument("sweep")
    ap.add_argument("--pysph-python", default=None, help="PySPH's interpreter (none: wcsph points only)")
    ap.add_argument("--docs", default=str(DOCS))
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--rerun-stale", action="store_true", help="run again the points other solver code ran")
    args = ap.parse_args(argv)
    plan = load_plan(args.sweep, workers=args.workers)
    tasks = []
    if args.pysph_python:
        for dx in plan.report.get("pysph_dx", []):
            folder = (plan.out / "pysph" / f"dx={dx:g}").resolve()
            tasks.append((f"pysph_dx={dx:g}", pysph_point, (args.pysph_python, dx, str(folder))))
    rows = execute(plan, tasks=tasks, rerun_stale=args.rerun_stale)
    for r in rows:
        r.setdefault("code", "wcsph")
    docs = Path(args.docs)
    specs = plan.report.get("errors", [])
    docs.mkdir(parents=True, exist_ok=True)
    write_csv(rows, docs / f"{plan.name}.csv")
    plot(rows, specs, docs / f"{plan.name}.png", f"{plan.name}: error against solve time")
    requirement = plan.report.get("requirement", specs)
    summary = {
        "sweep": plan.name,
        "points": len(rows),
        "panels": [summarise(rows, s) for s in specs],
        "requirement": requirement,
        "cheapest_meeting_requirement": cheapest_meeting(rows, requirement),
        "same_resolution": same_resolution(rows, plan.report.get("like_for_like", ["base"])),
        "by_case": by_case(
            rows,
            [c.get("label") for c in read_toml(args.sweep).get("cases", []) if c.get("label")],
            [s["column"] for s in specs],
        ),
    }
    atomic.write_json(docs / f"{plan.name}.json", summary)
    print(
        f"cheapest point meeting {[(q['column'], q['goal']) for q in requirement]}: "
        f"{summary['cheapest_meeting_requirement']}"
    )
    for q in summary["same_resolution"]:
        print(
            f"  same dx {q['dx']:g}: PySPH {q['pysph_step_wall_s']:.2f} s / {q['wcsph_point']} "
            f"{q['wcsph_step_wall_s']:.2f} s = {q['ratio']:.2f} (per particle-step {q['per_particle_step_ratio']:.2f})"
        )
    for panel in summary["panels"]:
        print(
            f"{panel['label']}: front of {len(panel['front'])} points; cheapest within goal "
            f"{panel['goal']}: {panel['cheapest_within_goal']}"
        )
        for q in panel["pysph_over_wcsph_at_equal_error"]:
            sp = f"{q['speedup']:.2f}x" if q["speedup"] else "no wcsph point as accurate"
            print(
                f"  {q['pysph_point']}: error {q['pysph_error']:.4f}, {q['pysph_step_wall_s']:.2f} s; wcsph "
                f"{q['wcsph_point']} {q['wcsph_step_wall_s']} s -> PySPH/wcsph {sp}"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
