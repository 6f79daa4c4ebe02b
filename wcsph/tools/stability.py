"""``make stability``: where WCSPH fails, as the solver classes each point of a sweep.

    python -m wcsph.tools.stability decks/sweeps/stability_dam_break.toml

Runs the sweep on Dask (points already done are skipped) and draws one panel
per ``report.maps`` pair of key paths: a cell per combination, coloured by the
class in the point's ``run.json`` (stable, noisy, leaking, blown_up), with the
mean pressure noise and, for a scored point, the surge front error written in
it.  Writes ``docs/validation/<name>.png``, ``<name>.csv`` and ``<name>.md``
(the table the report includes).
"""

import argparse
from pathlib import Path

from wcsph.driver.health import CLASSES
from wcsph.io import atomic

COLOURS = {"stable": "#4caf50", "noisy": "#ffd54f", "leaking": "#ff9800", "blown_up": "#e53935", None: "#bdbdbd"}
DOCS = Path("docs/validation")


def _cls(row):
    c = row.get("class")
    if row.get("status") in ("timeout", "error", "step_limit"):  # unfinished: shown by its status
        return None
    return c if c in CLASSES else None


def _short(key):
    return key.split(".")[-1]


def _cell_rows(rows, plan, xkey, ykey):
    """The rows of the grid whose keys are exactly (xkey, ykey)."""
    out = {}
    for p, r in zip(plan.points, rows):
        if set(p.overrides) == {xkey, ykey}:
            out[(p.overrides[xkey], p.overrides[ykey])] = r
    return out


def plot(rows, plan, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    maps = plan.report.get("maps", [])
    fig, axes = plt.subplots(1, len(maps), figsize=(5.4 * len(maps), 4.6), squeeze=False)
    for ax, (xkey, ykey) in zip(axes[0], maps):
        cells = _cell_rows(rows, plan, xkey, ykey)
        xs = sorted({k[0] for k in cells}, key=_order)
        ys = sorted({k[1] for k in cells}, key=_order)
        for (xv, yv), r in cells.items():
            i, j = xs.index(xv), ys.index(yv)
            ax.add_patch(plt.Rectangle((i - 0.5, j - 0.5), 1, 1, color=COLOURS[_cls(r)], ec="white", lw=2))
            text = _cls(r) or r.get("status", "?")
            if r.get("pressure_noise") not in (None, ""):
                text += f"\nnoise {float(r['pressure_noise']):.3f}"
            if r.get("m_rms") not in (None, ""):
                text += f"\nerr {100 * float(r['m_rms']):.1f}%"
            ax.text(i, j, text, ha="center", va="center", fontsize=6.5)
        ax.set_xlim(-0.5, len(xs) - 0.5)
        ax.set_ylim(-0.5, len(ys) - 0.5)
        ax.set_xticks(range(len(xs)), [str(v) for v in xs])
        ax.set_yticks(range(len(ys)), [str(v) for v in ys])
        ax.set_xlabel(xkey)
        ax.set_ylabel(ykey)
    handles = [Patch(color=COLOURS[c], label=c) for c in CLASSES] + [Patch(color=COLOURS[None], label="timeout/error")]
    fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=8)
    fig.suptitle(f"{plan.name}: class of each point (every other setting as in the sweep file)")
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    atomic.save_figure(fig, path)


def _order(v):
    return (0, float(v), "") if isinstance(v, (int, float)) else (1, 0.0, str(v))


def markdown(rows, plan):
    lines = []
    for xkey, ykey in plan.report.get("maps", []):
        cells = _cell_rows(rows, plan, xkey, ykey)
        xs = sorted({k[0] for k in cells}, key=_order)
        ys = sorted({k[1] for k in cells}, key=_order)
        lines += [
            f"| {_short(ykey)} \\ {_short(xkey)} | " + " | ".join(str(x) for x in xs) + " |",
            "|---|" + "---|" * len(xs),
        ]
        for yv in ys:
            cols = []
            for xv in xs:
                r = cells.get((xv, yv))
                if r is None:
                    cols.append("")
                    continue
                c = _cls(r) or r.get("status", "?")
                extra = f" ({float(r['pressure_noise']):.3f})" if r.get("pressure_noise") not in (None, "") else ""
                cols.append(c + extra)
            lines.append(f"| {yv} | " + " | ".join(cols) + " |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    from wcsph.tools.sweep.execute import execute, write_table
    from wcsph.tools.sweep.plan import load_plan

    ap = argparse.ArgumentParser(prog="python -m wcsph.tools.stability", description=__doc__.splitlines()[0])
    ap.add_argument("sweep")
    ap.add_argument("--docs", default=str(DOCS))
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--rerun-stale", action="store_true", help="run again the points other solver code ran")
    args = ap.parse_args(argv)
    plan = load_plan(args.sweep, workers=args.workers)
    execute(plan, rerun_stale=args.rerun_stale)
    from wcsph.tools.sweep.execute import previous

    rows = [previous(p) or {"point": p.label, "status": "missing"} for p in plan.points]
    docs = Path(args.docs)
    docs.mkdir(parents=True, exist_ok=True)
    write_table(docs / f"{plan.name}.csv", rows, plan.keys)
    plot(rows, plan, docs / f"{plan.name}.png")
    atomic.write_text(docs / f"{plan.name}.md", markdown(rows, plan))
    counts = {}
    for r in rows:
        counts[_cls(r) or r.get("status")] = counts.get(_cls(r) or r.get("status"), 0) + 1
    print(f"{plan.name}: " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) + f" -> {docs}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
