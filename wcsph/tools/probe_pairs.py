"""Each pair once against each pair twice, and a loop LLVM can vectorise: the probe's pair physics (``probe.py``) as a
serial gather loop, as a serial symmetric loop (each pair in the half stencil evaluated once, its terms added to
both particles) and as the gather loop without a branch and with its sums free to be reordered (``rhs_vector``), on
one thread, in one process, alternating, medians (issue 24's "measure before choosing").

    python -m wcsph.tools.probe_pairs [--out docs/performance]       (make bench-pairs; writes pairs.json)

The symmetric loop writes to b as well as to a, so it cannot run under ``prange`` as it is: on more threads it
needs a colouring of the cells or per-thread buffers, which this does not measure.  Every loop is checked to
give the gather loop's rates (to 1e-9 of their largest) before they are timed.
"""

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from wcsph.engine._jit import njit
from wcsph.tools import probe as P

ROOT = Path(__file__).resolve().parents[2]
SIZES = {"5k": 0.00114, "20k": 0.00057, "80k": 0.000285}  # the dam break's dx for about 6k, 22k and 84k particles


@njit(inline="always")
def kern(q, s, sf):
    if q < 1.0:
        return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q), sf * (-3.0 + 2.25 * q)
    t = 2.0 - q
    return 0.25 * s * t * t * t, -0.75 * sf * t * t / q


@njit
def rhs_gather(
    x,
    y,
    u,
    v,
    rho,
    pr2,
    c,
    m,
    kind,
    start,
    xmin,
    ymin,
    inv_cell,
    ncx,
    ncy,
    h,
    alpha,
    eta2,
    eps,
    gy,
    ax,
    ay,
    drho,
    xu,
    xv,
):
    inv_h = 1.0 / h
    s = 10.0 / (7.0 * math.pi * h * h)
    sf = s / (h * h)
    support2 = 4.0 * h * h
    for a in range(x.shape[0]):
        xa, ya, ua, va, ra = x[a], y[a], u[a], v[a], rho[a]
        cx = min(max(int((xa - xmin) * inv_cell), 0), ncx - 1)
        cy = min(max(int((ya - ymin) * inv_cell), 0), ncy - 1)
        fx = fy = dr = sx = sy = 0.0
        for yy in range(max(cy - 1, 0), min(cy + 1, ncy - 1) + 1):
            for b in range(start[yy * ncx + max(cx - 1, 0)], start[yy * ncx + min(cx + 1, ncx - 1) + 1]):
                dx = xa - x[b]
                dy = ya - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= support2 or r2 == 0.0:
                    continue
                w, f = kern(math.sqrt(r2) * inv_h, s, sf)
                dux = ua - u[b]
                duy = va - v[b]
                vr = dux * dx + duy * dy
                mb = m[b]
                dr += mb * vr * f
                inv_rab = 2.0 / (ra + rho[b])
                mu = h * vr / (r2 + eta2)
                coef = (pr2[a] + pr2[b] - alpha * 0.5 * (c[a] + c[b]) * min(mu, 0.0) * inv_rab) * f
                fx -= mb * coef * dx
                fy -= mb * coef * dy
                if kind[b] == 0:
                    wx = mb * w * inv_rab
                    sx -= wx * dux
                    sy -= wx * duy
        drho[a] = dr
        ax[a] = fx
        ay[a] = fy + gy
        xu[a] = ua + eps * sx
        xv[a] = va + eps * sy
    for a in range(x.shape[0]):
        if kind[a] != 0:
            ax[a] = ay[a] = xu[a] = xv[a] = 0.0


@njit(reassoc=True)
def rhs_vector(
    x,
    y,
    u,
    v,
    rho,
    pr2,
    c,
    m,
    kind,
    start,
    xmin,
    ymin,
    inv_cell,
    ncx,
    ncy,
    h,
    alpha,
    eta2,
    eps,
    gy,
    ax,
    ay,
    drho,
    xu,
    xv,
):
    """``rhs_gather`` without a branch in the pair loop, its sums free to be reordered (``_jit.REASSOC``): the kernel
    as max(1 - q, 0) and max(2 - q, 0) polynomials, zero beyond the support, so every candidate is computed and
    LLVM can vectorise the loop (with unsigned bounds, as ``probe.py``); a particle's own terms vanish with r_ab
    and u_ab."""
    inv_h = 1.0 / h
    s = 10.0 / (7.0 * math.pi * h * h)
    sf = s / (h * h)
    for a in range(x.shape[0]):
        xa, ya, ua, va, ra, pa, ca = x[a], y[a], u[a], v[a], rho[a], pr2[a], c[a]
        cx = min(max(int((xa - xmin) * inv_cell), 0), ncx - 1)
        cy = min(max(int((ya - ymin) * inv_cell), 0), ncy - 1)
        fx = fy = dr = sx = sy = 0.0
        for yy in range(max(cy - 1, 0), min(cy + 1, ncy - 1) + 1):
            b0 = np.uint64(start[yy * ncx + max(cx - 1, 0)])  # unsigned: contiguous loads, not gathers
            b1 = np.uint64(start[yy * ncx + min(cx + 1, ncx - 1) + 1])
            for b in range(b0, b1):
                dx = xa - x[b]
                dy = ya - y[b]
                r2 = dx * dx + dy * dy
                q = math.sqrt(r2) * inv_h
                p1 = max(1.0 - q, 0.0)
                p2 = max(2.0 - q, 0.0)
                w = s * (0.25 * p2 * p2 * p2 - p1 * p1 * p1)
                f = sf * (3.0 * p1 * p1 - 0.75 * p2 * p2) / max(q, 1e-12)
                dux = ua - u[b]
                duy = va - v[b]
                vr = dux * dx + duy * dy
                mb = m[b]
                dr += mb * vr * f
                inv_rab = 2.0 / (ra + rho[b])
                mu = h * vr / (r2 + eta2)
                coef = (pa + pr2[b] - alpha * 0.5 * (ca + c[b]) * min(mu, 0.0) * inv_rab) * f
                fx -= mb * coef * dx
                fy -= mb * coef * dy
                wx = (1.0 if kind[b] == 0 else 0.0) * mb * w * inv_rab  # a particle's own term: dux = duy = 0
                sx -= wx * dux
                sy -= wx * duy
        drho[a] = dr
        ax[a] = fx
        ay[a] = fy + gy
        xu[a] = ua + eps * sx
        xv[a] = va + eps * sy
    for a in range(x.shape[0]):
        if kind[a] != 0:
            ax[a] = ay[a] = xu[a] = xv[a] = 0.0


@njit
def rhs_sym(
    x,
    y,
    u,
    v,
    rho,
    pr2,
    c,
    m,
    kind,
    start,
    xmin,
    ymin,
    inv_cell,
    ncx,
    ncy,
    h,
    alpha,
    eta2,
    eps,
    gy,
    ax,
    ay,
    drho,
    xu,
    xv,
):
    inv_h = 1.0 / h
    s = 10.0 / (7.0 * math.pi * h * h)
    sf = s / (h * h)
    support2 = 4.0 * h * h
    n = x.shape[0]
    for a in range(n):
        ax[a] = ay[a] = drho[a] = xu[a] = xv[a] = 0.0
    for a in range(n):
        xa, ya, ua, va, ra = x[a], y[a], u[a], v[a], rho[a]
        cx = min(max(int((xa - xmin) * inv_cell), 0), ncx - 1)
        cy = min(max(int((ya - ymin) * inv_cell), 0), ncy - 1)
        ma = m[a]
        fx = fy = dr = sx = sy = 0.0
        for yy in range(cy, min(cy + 1, ncy - 1) + 1):  # this row from a on, the next row whole
            if yy == cy:
                b0, b1 = a + 1, start[yy * ncx + min(cx + 1, ncx - 1) + 1]
            else:
                b0, b1 = start[yy * ncx + max(cx - 1, 0)], start[yy * ncx + min(cx + 1, ncx - 1) + 1]
            for b in range(b0, b1):
                dx = xa - x[b]
                dy = ya - y[b]
                r2 = dx * dx + dy * dy
                if r2 >= support2 or r2 == 0.0:
                    continue
                w, f = kern(math.sqrt(r2) * inv_h, s, sf)
                dux = ua - u[b]
                duy = va - v[b]
                vr = dux * dx + duy * dy
                mb = m[b]
                dr += mb * vr * f
                drho[b] += ma * vr * f
                inv_rab = 2.0 / (ra + rho[b])
                mu = h * vr / (r2 + eta2)
                coef = (pr2[a] + pr2[b] - alpha * 0.5 * (c[a] + c[b]) * min(mu, 0.0) * inv_rab) * f
                fx -= mb * coef * dx
                fy -= mb * coef * dy
                ax[b] += ma * coef * dx
                ay[b] += ma * coef * dy
                if kind[b] == 0:
                    wx = mb * w * inv_rab
                    sx -= wx * dux
                    sy -= wx * duy
                if kind[a] == 0:
                    wx = ma * w * inv_rab
                    xu[b] += wx * dux
                    xv[b] += wx * duy
        drho[a] += dr
        ax[a] += fx
        ay[a] += fy
        xu[a] += sx
        xv[a] += sy
    for a in range(n):
        if kind[a] == 0:
            ay[a] += gy
            xu[a] = u[a] + eps * xu[a]
            xv[a] = v[a] + eps * xv[a]
        else:
            ax[a] = ay[a] = xu[a] = xv[a] = 0.0


def setup(dx):
    """The dam break's particles at ``dx``, cell-sorted, with random velocities: the arguments of both loops."""
    from wcsph.deck.load import load_deck
    from wcsph.scene.build import build

    deck = load_deck(ROOT / "decks" / "dam_break_martin_moyce.toml", [f"particles.dx={dx}", "output.enabled=false"])
    sc = build(deck)
    st, d = sc.state, sc.derived
    xmin, xmax, ymin, ymax = d.domain
    side = 2 * d.h
    ncx, ncy = int(math.ceil((xmax - xmin) / side)), int(math.ceil((ymax - ymin) / side))
    a = [np.array(getattr(st, k)) for k in ("x", "y", "u", "v", "rho", "m")] + [st.kind.astype(np.int8)]
    rng = np.random.default_rng(1)
    a[2], a[3] = rng.normal(0, 0.1, a[0].size), rng.normal(0, 0.1, a[0].size)
    n = a[0].size
    cell, perm = np.empty(n, np.int64), np.empty(n, np.int64)
    start, fill = np.empty(ncx * ncy + 1, np.int64), np.empty(ncx * ncy, np.int64)
    P._bin(a[0], a[1], xmin, ymin, 1 / side, ncx, ncy, cell)
    P._sort(cell, start, fill, perm)
    b = [z[perm] for z in a]
    pr2, c = np.zeros(n), np.zeros(n)
    P._eos(b[4], d.rho0, d.B, d.c0, pr2, c)
    return (*b[:5], pr2, c, b[5], b[6], start, xmin, ymin, 1 / side, ncx, ncy, d.h, 0.3, 0.01 * d.h**2, 0.5, d.gy)


LOOPS = {"g": rhs_gather, "s": rhs_sym, "v": rhs_vector}


def compare(args, repeats=7, calls=5):
    """(max relative difference of the other loops' rates from the gather loop's, {loop: median seconds per call})
    for the gather ("g"), symmetric ("s") and branch-free reassociated ("v") loops."""
    n = args[0].shape[0]
    outs = {k: [np.zeros(n) for _ in range(5)] for k in LOOPS}
    for k, fn in LOOPS.items():
        fn(*args, *outs[k])
    diff = max(
        np.abs(g - o).max() / max(np.abs(g).max(), 1e-300) for k in ("s", "v") for g, o in zip(outs["g"], outs[k])
    )
    t = {k: [] for k in LOOPS}
    for _ in range(repeats):
        for k, fn in LOOPS.items():
            t0 = time.perf_counter()
            for _ in range(calls):
                fn(*args, *outs[k])
            t[k].append((time.perf_counter() - t0) / calls)
    return diff, {k: float(np.median(v)) for k, v in t.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "performance")
    a = ap.parse_args(argv)
    res = {}
    for name, dx in SIZES.items():
        args = setup(dx)
        diff, t = compare(args)
        if diff > 1e-9:
            raise SystemExit(f"{name}: a loop's rates differ from the gather loop's by {diff:.3g}")
        n = args[0].shape[0]
        tg, ts, tv = t["g"], t["s"], t["v"]
        res[name] = dict(
            n=n,
            gather_ms=1e3 * tg,
            symmetric_ms=1e3 * ts,
            symmetric_speedup=tg / ts,
            vector_ms=1e3 * tv,
            vector_speedup=tg / tv,
            gather_M_per_s=n / tg / 1e6,
            symmetric_M_per_s=n / ts / 1e6,
            vector_M_per_s=n / tv / 1e6,
            max_rel_diff=diff,
        )
        print(
            f"{name}: {n} particles, gather {1e3 * tg:.2f} ms, symmetric {1e3 * ts:.2f} ms ({tg / ts:.2f}x), "
            f"branch-free reassociated {1e3 * tv:.2f} ms ({tg / tv:.2f}x)",
            flush=True,
        )
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "pairs.json").write_text(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
