"""A wall-pressure sensor against an experiment (Buchner 2002's dam break: the far wall at 0.2 H).

Non-dimensional: T = t sqrt(g / H), P = p / (rho0 g H).  The run's signal (every step) is first averaged over
bins of width ``bin`` in T (the data are digitised from a figure: a one-step spike is not in them); the data are
sorted in T (digitised points come unsorted).  Then, for both:

- impact time: the first T at which P reaches ``rise`` (linearly interpolated between the two samples);
- plateau: the mean of P over T in ``plateau`` (after the impact, before the return wave);
- peak: the largest P up to the plateau's end (reported beside the data's, no goal: a digitised figure's peak);
- RMS error: the root mean square of the binned signal minus the data, at the data's points from 0.5 before the
  data's impact to the plateau's end (the whole loaded part of the record, impact included);
- noise: the root mean square of the every-step signal about its own bin means over the plateau window (the
  step-to-step scatter a density diffusion or a filter is there to remove; 0 for a smooth signal).

Goals: |impact time - data's| <= impact_goal, |plateau / data's - 1| <= plateau_goal.
"""

import numpy as np

from wcsph.tools.reference import read_csv


def binned(T, P, width):
    """(bin centres, mean P) of the finite samples in bins of ``width`` from T = 0."""
    T, P = np.asarray(T, float), np.asarray(P, float)
    ok = np.isfinite(T) & np.isfinite(P)
    T, P = T[ok], P[ok]
    if T.size == 0:
        raise ValueError("no finite pressure samples")
    k = np.floor(T / width).astype(int)
    keys = np.unique(k)
    return (keys + 0.5) * width, np.array([P[k == j].mean() for j in keys])


def impact_time(T, P, rise):
    """The first T at which P reaches ``rise`` (interpolated), NaN if never."""
    above = np.nonzero(P >= rise)[0]
    if above.size == 0:
        return float("nan")
    i = int(above[0])
    if i == 0:
        return float(T[0])
    return float(T[i - 1] + (rise - P[i - 1]) * (T[i] - T[i - 1]) / (P[i] - P[i - 1]))


def measures(T, P, ref):
    """(impact time, plateau, peak) of a signal P(T), sorted in T."""
    t0, t1 = ref.plateau
    window = (T >= t0) & (T <= t1)
    if not window.any():
        raise ValueError(f"no samples in the plateau window T = {t0:g}..{t1:g}")
    return impact_time(T, P, ref.rise), float(np.mean(P[window])), float(np.max(P[T <= t1]))


def rms_error(T, P, Te, Pe, t0, t1):
    """RMS of the run's P(T) (interpolated) minus the data's, at the data's points with t0 <= T <= t1."""
    sel = (Te >= t0) & (Te <= t1)
    return float(np.sqrt(np.mean((np.interp(Te[sel], T, P) - Pe[sel]) ** 2))) if sel.any() else float("nan")


def noise(T, P, width, t0, t1):
    """RMS of the finite samples of P(T) with t0 <= T <= t1 about the mean of their bin of ``width``."""
    T, P = np.asarray(T, float), np.asarray(P, float)
    ok = np.isfinite(T) & np.isfinite(P) & (T >= t0) & (T <= t1)
    if ok.sum() < 2:
        return float("nan")
    k = np.floor(T[ok] / width).astype(int)
    keys, inv = np.unique(k, return_inverse=True)
    means = np.bincount(inv, P[ok]) / np.bincount(inv)
    return float(np.sqrt(np.mean((P[ok] - means[inv]) ** 2)))


def score_signal(t, p, ref, rho0, g):
    """The scores of a sensor's (t [s], p [Pa]) against ``ref`` (a WallPressureReference)."""
    scale = np.sqrt(g / ref.height)
    T_raw, P_raw = np.asarray(t) * scale, np.asarray(p) / (rho0 * g * ref.height)
    T, P = binned(T_raw, P_raw, ref.bin)
    if T.max() < ref.plateau[1]:
        raise ValueError(f"the run reaches T = {T.max():.3g}, short of the plateau's end {ref.plateau[1]:g}")
    _, d = read_csv(ref.file)
    order = np.argsort(d["T"], kind="stable")
    Te, Pe = d["T"][order], d["P"][order]
    t_run, plat_run, peak_run = measures(T, P, ref)
    t_exp, plat_exp, peak_exp = measures(Te, Pe, ref)
    dt = t_run - t_exp
    plat_err = plat_run / plat_exp - 1.0
    return dict(
        impact_T=t_run,
        impact_T_data=t_exp,
        impact_error=dt,
        impact_goal=ref.impact_goal,
        impact_met="yes" if abs(dt) <= ref.impact_goal else "no",
        plateau=plat_run,
        plateau_data=plat_exp,
        plateau_error=plat_err,
        plateau_goal=ref.plateau_goal,
        plateau_met="yes" if abs(plat_err) <= ref.plateau_goal else "no",
        peak=peak_run,
        peak_data=peak_exp,
        peak_ratio=peak_run / peak_exp,
        rms_error=rms_error(T, P, Te, Pe, t_exp - 0.5, ref.plateau[1]),
        noise=noise(T_raw, P_raw, ref.bin, *ref.plateau),
        samples=int(len(t)),
    )


def score(run_dir, deck, ref):
    _, d = read_csv(run_dir / f"{ref.gauge}.csv")
    return score_signal(d["t"], d["p"], ref, deck.particles.rho0, abs(deck.physics.gravity[1]))
