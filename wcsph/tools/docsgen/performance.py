"""``docs/performance.md``: speed and memory, every number from ``docs/performance/*.json`` (``make bench``,
``make bench-viscosity``, ``make bench-diffusion``, ``make bench-long``) and the PySPH head-to-head
(``docs/validation/pysph_head_to_head.json``, ``make bench-pysph``)."""

import json

from wcsph.tools.docsgen import DOCS

OUT = DOCS / "performance.md"
DATA = DOCS / "performance"
GOAL_MPS = 5e6  # issue 24's goal: predictor-corrector particle-steps/s at 20k and 80k particles, 2 quiet cores
GOAL_ONE = 2.5e6  # the same on one core
GOAL_PROBE = 0.8  # and at least this fraction of the plain-loop probe's PC-equivalent rate


def _j(path):
    return json.loads(path.read_text()) if path.exists() else None


def _pc(v):
    return f"{v:.1%}".replace("%", " %")


def _m(v):
    return f"{v / 1e6:.2f}"


def _sizes(b):
    out = [
        "| case | threads | particles | predictor-corrector, M particle-steps/s | Verlet | probe (one RHS a step) "
        "| PC / (probe / 2) | cost per particle-step vs 5k | bytes/particle |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    rows = [(name, 2, r) for name, r in b["sizes"].items()]
    rows += [(k.split("_")[-1], 1, r) for k, r in b.items() if k.startswith("one_thread_")]
    for name, threads, r in rows:
        extra = f"{_m(r['verlet'])} | {_m(r['probe'])} | {r['probe_ratio_pc']:.2f}" if "verlet" in r else "- | - | -"
        cost = f"{r['cost_ratio_vs_5k']:.2f}" if "cost_ratio_vs_5k" in r else "-"
        mem = f"{r['bytes_per_particle']:.0f}" if "bytes_per_particle" in r else "-"
        out.append(
            f"| {name} | {r.get('threads', threads)} | {r['n']:,} | {_m(r['median'])} | {extra} | {cost} | {mem} |"
        )
    out += [
        "",
        f"Compile with an empty numba cache: {b['compile_cold_s']:.1f} s; loading the cache: "
        f"{b['warm_up_cached_s']:.2f} s; `wcsph run` start-up with a warm cache: {b['startup_warm_s']:.2f} s.",
        "",
    ]
    if b.get("policies"):
        out += ["| 20k particles, threading | quiet | one core loaded | loaded / quiet |", "|---|---|---|---|"]
        for label, r in b["policies"].items():
            out.append(f"| {label} | {_m(r['quiet'])} | {_m(r['loaded'])} | {r['loaded'] / r['quiet']:.2f} |")
        best = max(b["policies"].items(), key=lambda kv: kv[1]["loaded"])[0]
        worst = min(b["policies"].items(), key=lambda kv: kv[1]["loaded"])[0]
        out += [
            "",
            f"With one of the two cores taken by a foreign busy loop, the best policy in this run is "
            f"*{best}* and the worst *{worst}*.",
            "",
        ]
    return out


def _costs(d, title, command):
    if not d:
        return []
    source = f"Source: {d['_source']}" if d.get("_source") else ""
    out = [f"### {title} (`{command}`)", "", source, "", "| model | cost of a step, x the first |", "|---|---|"]
    for label, r in d.items():
        if label.startswith("_"):
            continue
        rng = f" ({r['min']:.2f}-{r['max']:.2f} over {r['runs']} runs)" if "min" in r else ""
        out.append(f"| {label} | {r['cost_vs_first']:.2f}{rng} |")
    return out + [""]


def _head_to_head():
    h = _j(DOCS / "validation" / "pysph_head_to_head.json")
    if not h:
        return []
    m, steps, rms = h["median_s"], h["steps"], h["surge_front_rms"]
    out = [
        "## wcsph against PySPH 1.0b2, alone on the machine (`make bench-pysph`)",
        "",
        f"The dam break at dx = {h['dx']:g} m (the paper's a/50), each code on {h['threads']} thread, "
        f"{h['repeats']} alternating runs, median solve times (compilation excluded), both scored by the same "
        "surge-front function against Martin & Moyce.",
        "",
        "| run | steps | solve time [s] | time / PySPH's | surge-front RMS |",
        "|---|---|---|---|---|",
    ]
    for label in m:
        out.append(f"| {label} | {steps[label]:,} | {m[label]:.1f} | {m[label] / m['pysph']:.2f} | {_pc(rms[label])} |")
    ok = [k for k in m if k != "pysph" and m[k] <= 0.5 * m["pysph"] and rms[k] <= rms["pysph"]]
    fast = [k for k in m if k != "pysph" and m[k] <= 0.5 * m["pysph"]]
    out += [
        "",
        "The goal, the paper's dam break in at most half PySPH's time at an error no worse than PySPH's, is "
        + (
            f"met by {', '.join(ok)}."
            if ok
            else "not met: "
            + (
                ", ".join(f"{k} takes {m[k] / m['pysph']:.2f} of PySPH's time at {_pc(rms[k])}" for k in fast)
                + f" against PySPH's {_pc(rms['pysph'])}."
                if fast
                else "no wcsph run takes half PySPH's time."
            )
        )
        + " [The validation report](validation.md#wcsph-and-pysph-alone-on-the-machine-make-bench-pysph) "
        "has PySPH's set-up, and the Pareto charts compare the two at equal error.",
        "",
    ]
    return out


def _pairs(d):
    """Each pair once against each pair twice (``make bench-pairs``): the lever the core does not use yet."""
    if not d:
        return []
    out = [
        "## Each pair once (`make bench-pairs`)",
        "",
        "The probe's pair physics as a serial gather loop (each pair evaluated from both ends, as the core does) and "
        "as a serial symmetric loop (each pair once, its terms added to both particles), one thread, in one "
        "process, alternating; both give the same rates. The symmetric loop writes to both particles of a pair, so "
        "on more than one thread it needs a colouring of the cells or per-thread buffers, which the core does not "
        "have yet. The third loop is the gather loop without a branch in its pair loop (the kernel's pieces as "
        "max(1 - q, 0) and max(2 - q, 0), zero beyond the support) and with its sums free to be reordered (numba's "
        "fast-math flags reassoc, nsz, contract only): LLVM vectorises it. Its rates equal the gather loop's to "
        "1e-9; it is deterministic for any thread count but not bit-identical to the unflagged loop.",
        "",
        "| case | particles | gather [ms] | symmetric [ms] | symmetric speed-up | branch-free reassociated [ms] "
        "| its speed-up |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, r in d.items():
        vec = f" {r['vector_ms']:.2f} | {r['vector_speedup']:.2f} |" if "vector_ms" in r else " not measured | |"
        out.append(
            f"| {name} | {r['n']:,} | {r['gather_ms']:.2f} | {r['symmetric_ms']:.2f} | {r['symmetric_speedup']:.2f} |"
            + vec
        )
    return out + [""]


def render():
    b = _j(DATA / "bench.json")
    out = [
        "# Performance",
        "",
        "Generated by `python -m wcsph.tools.docsgen` from `docs/performance/*.json`, which `make bench`, "
        "`make bench-viscosity` and `make bench-diffusion` write; every number below is read from those files.",
        "",
        "## Speed and memory (`make bench`)",
        "",
        "The dam break with output off at about 5k, 20k and 80k particles. A particle-step is one "
        "predictor-corrector step with its two right-hand-side evaluations, counted once, timed once the column "
        "flows. Measured on a shared 2-core x86-64 machine, where single runs vary a lot: compare numbers from "
        "one run only." + (f" This run: {b['date']}." if b and b.get("date") else ""),
        "",
    ]
    if b:
        out += [f"Source: {b['_source']}" if b.get("_source") else "", "", *_sizes(b)]
        r20, r80, one = b["sizes"].get("20k"), b["sizes"].get("80k"), b.get("one_thread_20k")
        if r20 and r80:
            met = r20["median"] >= GOAL_MPS and r80["median"] >= GOAL_MPS
            out += [
                f"The goal is {GOAL_MPS / 1e6:g} M predictor-corrector particle-steps/s at 20k and 80k particles "
                f"on 2 cores: " + ("met" if met else "not met") + f" ({_m(r20['median'])} and "
                f"{_m(r80['median'])} M in this run)."
                + (f" On one core the goal is {GOAL_ONE / 1e6:g} M: {_m(one['median'])} M." if one else "")
                + (
                    f" Against the plain-loop probe run in the same process (`wcsph/tools/probe.py`, its rate "
                    f"halved for the predictor-corrector's two evaluations) the goal is {GOAL_PROBE:g}: "
                    f"{r20['probe_ratio_pc']:.2f} at 20k."
                    if "probe_ratio_pc" in r20
                    else ""
                )
                + (
                    f" Verlet, one evaluation a step, runs {_m(r20['verlet'])} M particle-steps/s at 20k."
                    if "verlet" in r20
                    else ""
                ),
                "",
            ]
    out += [
        "## What the options cost",
        "",
        "Each model runs in the same process as the first, in alternating blocks of steps, so a change of load "
        "hits every model alike; the ratio of median block times is reported.",
        "",
    ]
    out += _pairs(_j(DATA / "pairs.json"))
    out += _costs(_j(DATA / "viscosity.json"), "Viscosity models at 20k particles", "make bench-viscosity")
    out += _costs(
        _j(DATA / "diffusion.json"),
        "Density diffusion, shifting and the gradient correction at 20k particles",
        "make bench-diffusion",
    )
    lr = _j(DATA / "long_run.json")
    if lr:
        g = lr["gauge_bytes_per_step"]
        out += [
            "## Long runs (`make bench-long`)",
            "",
            f"{lr.get('steps', 100000):,} steps of the coarse dam break: resident memory changes by "
            f"{lr['rss_growth_second_half_mib']:+.1f} MiB over the second half, and the gauge file grows "
            f"linearly ({g[0]:.2f} and {g[1]:.2f} bytes a step in the two halves).",
            "",
        ]
    out += _head_to_head()
    out += [
        "## How the core gets there",
        "",
        "See `wcsph/engine/neighbors.py` and `wcsph/engine/rhs.py`:",
        "",
        "- Particles are counting-sorted by cell, so each stencil row of three cells is one contiguous range.",
        "- A Verlet neighbour list with a 0.4 h skin is rebuilt only when particles may have moved half the "
        "skin, and it serves both RHS evaluations of a step.",
        "- The RHS is compiled for the terms a deck switches on (`rates_for`): a term that is off costs neither "
        "a branch nor an argument.",
        '- `time.integrator = "verlet"` makes one RHS evaluation a step instead of two.',
        "- The gather-form RHS is one fused loop in which each particle writes only its own entries: race-free "
        "and bit-identical for any thread count (tested).",
        "- The predictor, corrector and EOS are fused into one pass.",
        "",
        "## Threads",
        "",
        "The threading is chosen in `wcsph/engine/_jit.py`: numba's OpenMP layer with `OMP_WAIT_POLICY=PASSIVE`, "
        "falling back to numba's workqueue. OpenMP's default busy-wait spins on a descheduled thread when "
        "another process holds a core (the threading table above). With one of two cores taken, a single "
        "thread (`NUMBA_NUM_THREADS=1`) can beat two, so on a loaded 2-core laptop use one thread. Every one "
        "of these settings is only a default: set `NUMBA_NUM_THREADS`, `NUMBA_THREADING_LAYER`, "
        "`OMP_WAIT_POLICY` or `GOMP_SPINCOUNT` yourself to override it.",
        "",
    ]
    return "\n".join(out)


def write(path=OUT):
    path.write_text(render())
    return path
