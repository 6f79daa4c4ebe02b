"""``make bench``: speed of the solver on the dam break, output off.

For about 5k, 20k and 80k particles it reports particle-steps/s of the
predictor-corrector (two RHS evaluations per step, counted once), of Verlet
(one) and of the plain-loop probe (``probe.py``, one RHS and a rebuild per
step), all three in one process in alternating blocks (medians of 3, timed
once the column flows, from t = 0.03 s); at 20k and 80k the same on one thread;
the cost per particle-step relative to the smallest case (linearity),
the cold compile time (empty numba cache), the start-up time of ``wcsph run``
with a warm cache, peak memory per particle, and the 20k case under the
threading policies on a quiet machine and with one core taken by a foreign
busy process.  Ratios are measured within this one run.  Results go to
``bench/bench.json`` and ``bench/bench.md``.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DECK = ROOT / "decks" / "dam_break_martin_moyce.toml"
A = 0.057
SIZES = {"5k": A / 50, "20k": A / 100, "80k": A / 200}


T_START = 0.03  # [s] measure in the flowing column (T = 0.56), not in the still start


def _measure(dx, steps, repeats=3, sets=()):
    """In this process: the predictor-corrector, Verlet and the plain-loop probe (``probe.py``) on the same
    particles, in alternating blocks of ``steps`` so that a change of load hits all three alike.  Returns a dict
    of medians (particle-steps/s) and every block's rate, timed after t = T_START."""
    import wcsph  # noqa: F401
    from wcsph.deck.load import load_deck
    from wcsph.engine.solver import Solver
    from wcsph.scene.build import build
    from wcsph.tools.probe import probe

    solvers = {}
    for integ in ("predictor_corrector", "verlet"):
        deck = load_deck(DECK, [f"particles.dx={dx}", "output.enabled=false", f'time.integrator="{integ}"', *sets])
        scene = build(deck)
        solvers[integ] = sv = Solver(scene)
        while sv.t < T_START:  # a fluid at rest never takes the viscosity's branches: flow first
            sv.step()
    n = solvers["predictor_corrector"].state.n
    st, prm = solvers["predictor_corrector"].state, scene.params
    rates = {"predictor_corrector": [], "verlet": [], "probe": []}
    for _ in range(repeats):
        for integ, sv in solvers.items():
            t0 = time.perf_counter()
            for _ in range(steps):
                sv.step()
            rates[integ].append(n * steps / (time.perf_counter() - t0))
        rates["probe"].append(
            probe(st, prm.h, scene.derived.domain, prm.rho0, prm.B, prm.c0, prm.gy, steps=steps, repeats=1)[0]
        )
    med = {k: statistics.median(v) for k, v in rates.items()}
    return n, med, rates


def _child(args):
    n, med, rates = _measure(args.dx, args.steps, args.repeats)
    import resource

    import numba

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(
        json.dumps(
            dict(
                n=n,
                median=med["predictor_corrector"],
                rates=rates["predictor_corrector"],
                verlet=med["verlet"],
                verlet_rates=rates["verlet"],
                probe=med["probe"],
                probe_rates=rates["probe"],
                probe_ratio_pc=med["predictor_corrector"] / (0.5 * med["probe"]),
                probe_ratio_verlet=med["verlet"] / med["probe"],
                peak_rss=peak,
                threads=numba.get_num_threads(),
                layer=numba.threading_layer(),
            )
        )
    )


def _memory_child(args):
    """Peak RSS of one predictor-corrector solver running ``args.steps`` steps (the timing child holds three)."""
    import resource

    import wcsph  # noqa: F401
    from wcsph.deck.load import load_deck
    from wcsph.engine.solver import Solver
    from wcsph.scene.build import build

    deck = load_deck(DECK, [f"particles.dx={args.dx}", "output.enabled=false", 'time.integrator="predictor_corrector"'])
    sv = Solver(build(deck))
    for _ in range(args.steps):
        sv.step()
    print(json.dumps(dict(n=sv.state.n, peak_rss=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)))


def _peak(dx, steps=20):
    cmd = [sys.executable, "-m", "wcsph.tools.bench", "--memory-child", "--dx", str(dx), "--steps", str(steps)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True, timeout=1200)
    return json.loads(out.stdout.strip().splitlines()[-1])["peak_rss"]


def _run_child(dx, steps, env=None, repeats=3):
    cmd = [
        sys.executable,
        "-m",
        "wcsph.tools.bench",
        "--child",
        "--dx",
        str(dx),
        "--steps",
        str(steps),
        "--repeats",
        str(repeats),
    ]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True, timeout=1200)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _baseline_rss():
    """Peak RSS of the same measurement on a tiny scene: interpreter, libraries and kernels."""
    return _peak(A / 8, 5)


def _compile_cold():
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        code = (
            "import time, wcsph; from wcsph.deck.load import load_deck; from wcsph.driver.warmup import warm_up;"
            f"d = load_deck({str(DECK)!r}); s, c = warm_up(d); print(s, c)"
        )
        cold = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
        warm = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    return float(cold.stdout.split()[0]), float(warm.stdout.split()[0])


def _startup_warm():
    with tempfile.TemporaryDirectory() as out:
        cmd = [
            sys.executable,
            "-m",
            "wcsph.cli",
            "run",
            str(DECK),
            "--set",
            "time.t_end=0.0005",
            "--set",
            "output.every=0.0005",
            "--set",
            "gauges[0].every=0.0005",
            "--out",
            out,
            "--quiet",
            "--force",
        ]
        subprocess.run(cmd, check=True, capture_output=True)  # make sure the cache is warm
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def _hog():
    return subprocess.Popen([sys.executable, "-c", "while True: pass"])


POLICIES = {
    "omp + passive wait (wcsph default)": {},
    "omp + active wait (OpenMP default)": {"OMP_WAIT_POLICY": "ACTIVE"},
    "omp + bounded spin GOMP_SPINCOUNT=20000": {"GOMP_SPINCOUNT": "20000"},
    "workqueue": {"NUMBA_THREADING_LAYER": "workqueue"},
    "1 thread": {"NUMBA_NUM_THREADS": "1"},
}


def _rss():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def long_run(steps, out):
    """Memory and file growth over a long run (the coarse dam break sloshing for ~1e5 steps)."""
    import wcsph  # noqa: F401
    from wcsph.deck.load import load_deck
    from wcsph.driver.progress import Reporter
    from wcsph.driver.simulation import Run
    from wcsph.errors import StepLimit
    from wcsph.scene.build import build

    class Probe(Reporter):
        rows = []

        def frame(self, index, t, step, dt, limiter, mps):
            sizes = [(out / n).stat().st_size for n in ("surge_front.csv", "particles.pvd")]
            self.rows.append((step, t, _rss(), *sizes))
            print(
                f"step {step:7d}  t = {t:7.3f} s  RSS {_rss() / 2**20:7.1f} MiB  gauge {sizes[0]:8d} B  "
                f"pvd {sizes[1]:7d} B",
                flush=True,
            )

    deck = load_deck(
        DECK,
        [
            "particles.dx=0.00285",
            "time.t_end=100.0",
            f"time.max_steps={steps}",
            "output.every=0.2",
            "checkpoint.every_frames=5",
        ],
    )
    out.mkdir(parents=True, exist_ok=True)
    for f in out.iterdir():
        f.unlink()
    rep = Probe("quiet")
    try:
        Run(build(deck), out, rep).run()
    except StepLimit:  # the max_steps stop ends the loop on purpose
        pass
    rows = rep.rows
    half = len(rows) // 2
    grow = (rows[-1][2] - rows[half][2]) / 2**20
    rate1 = (rows[half][3] - rows[1][3]) / (rows[half][0] - rows[1][0])
    rate2 = (rows[-1][3] - rows[half][3]) / (rows[-1][0] - rows[half][0])
    print(
        f"RSS change over the second half ({rows[half][0]}..{rows[-1][0]} steps): {grow:+.1f} MiB; "
        f"gauge bytes/step first half {rate1:.3f}, second half {rate2:.3f}"
    )
    return dict(rows=rows, rss_growth_second_half_mib=grow, gauge_bytes_per_step=[rate1, rate2])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--memory-child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--dx", type=float, default=SIZES["20k"])
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", type=Path, default=ROOT / "bench")
    ap.add_argument("--no-load", action="store_true", help="skip the threading-policy / foreign-load part")
    ap.add_argument("--long", type=int, metavar="STEPS", help="only the long-run memory/file-growth check")
    ap.add_argument("--viscosity", action="store_true", help="only the cost of laminar / SPS against artificial")
    ap.add_argument("--diffusion", action="store_true", help="only the cost of density diffusion (delta-SPH)")
    args = ap.parse_args(argv)
    if args.child:
        return _child(args)
    if args.memory_child:
        return _memory_child(args)
    if args.viscosity:
        args.out.mkdir(parents=True, exist_ok=True)
        from wcsph.tools.bench_models import viscosity_cost

        (args.out / "viscosity.json").write_text(json.dumps(viscosity_cost(), indent=2))
        return None
    if args.diffusion:
        args.out.mkdir(parents=True, exist_ok=True)
        from wcsph.tools.bench_models import diffusion_cost

        (args.out / "diffusion.json").write_text(json.dumps(diffusion_cost(), indent=2))
        return None
    if args.long:
        args.out.mkdir(parents=True, exist_ok=True)
        res = long_run(args.long, args.out / "long_run")
        (args.out / "long_run.json").write_text(json.dumps(res, indent=2))
        return None
    args.out.mkdir(parents=True, exist_ok=True)
    res = {"sizes": {}, "policies": {}}
    base = _baseline_rss()
    steps = {"5k": 400, "20k": 100, "80k": 25}
    for name, dx in SIZES.items():
        r = _run_child(dx, steps[name])
        r["bytes_per_particle"] = (_peak(dx) - base) / r["n"]
        res["sizes"][name] = r
        print(
            f"{name:>4}: n = {r['n']:6d}  predictor-corrector {r['median'] / 1e6:6.2f}, "
            f"Verlet {r['verlet'] / 1e6:6.2f},"
            f" probe {r['probe'] / 1e6:6.2f} (one RHS) M particle-steps/s; core / probe: PC "
            f"{r['probe_ratio_pc']:.2f} (against probe / 2), Verlet {r['probe_ratio_verlet']:.2f}; peak "
            f"{r['bytes_per_particle']:.0f} B/particle",
            flush=True,
        )
        if name == "20k":  # (at 80k one thread needs minutes just to reach T_START)
            one = _run_child(dx, steps[name], env=dict(os.environ, NUMBA_NUM_THREADS="1"))
            res["one_thread_" + name] = {
                k: one[k] for k in ("n", "median", "verlet", "probe", "probe_ratio_pc", "probe_ratio_verlet", "threads")
            }
            print(
                f"      one thread: PC {one['median'] / 1e6:.2f}, Verlet {one['verlet'] / 1e6:.2f}, probe "
                f"{one['probe'] / 1e6:.2f} M particle-steps/s",
                flush=True,
            )
    small = res["sizes"]["5k"]["median"]
    for r in res["sizes"].values():
        r["cost_ratio_vs_5k"] = small / r["median"]
    res["compile_cold_s"], res["warm_up_cached_s"] = _compile_cold()
    res["startup_warm_s"] = _startup_warm()
    print(
        f"compile (empty cache): {res['compile_cold_s']:.1f} s; loading the cache: {res['warm_up_cached_s']:.2f} s; "
        f"`wcsph run` start-up with a warm cache: {res['startup_warm_s']:.2f} s",
        flush=True,
    )
    if not args.no_load:
        for label, extra in POLICIES.items():
            env = dict(os.environ, **extra)
            quiet = _run_child(SIZES["20k"], 60, env=env, repeats=1)["median"]
            hog = _hog()
            try:
                time.sleep(0.5)
                loaded = _run_child(SIZES["20k"], 60, env=env, repeats=1)["median"]
            finally:
                hog.kill()
                hog.wait()
            res["policies"][label] = {"quiet": quiet, "loaded": loaded}
            print(
                f"20k, {label:36s}: quiet {quiet / 1e6:5.2f}  loaded {loaded / 1e6:5.2f} M particle-steps/s "
                f"(loaded/quiet {loaded / quiet:.2f})",
                flush=True,
            )
    (args.out / "bench.json").write_text(json.dumps(res, indent=2))
    lines = [
        "| case | particles | PC M particle-steps/s | Verlet | probe (one RHS) | PC / (probe / 2) | "
        "cost per particle-step vs 5k | bytes/particle |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, r in res["sizes"].items():
        lines.append(
            f"| {name} | {r['n']:,} | {r['median'] / 1e6:.2f} | {r['verlet'] / 1e6:.2f} | "
            f"{r['probe'] / 1e6:.2f} | {r['probe_ratio_pc']:.2f} | {r['cost_ratio_vs_5k']:.2f} | "
            f"{r['bytes_per_particle']:.0f} |"
        )
    lines += [
        "",
        f"compile, empty cache: {res['compile_cold_s']:.1f} s; cache load: {res['warm_up_cached_s']:.2f} s; "
        f"`wcsph run` start-up, warm cache: {res['startup_warm_s']:.2f} s",
        "",
    ]
    if res["policies"]:
        lines += ["| 20k, threading | quiet | one core loaded | loaded / quiet |", "|---|---|---|---|"]
        for label, r in res["policies"].items():
            lines.append(
                f"| {label} | {r['quiet'] / 1e6:.2f} | {r['loaded'] / 1e6:.2f} | {r['loaded'] / r['quiet']:.2f} |"
            )
    (args.out / "bench.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {args.out / 'bench.md'}")


if __name__ == "__main__":
    main()
