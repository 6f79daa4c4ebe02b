"""Surge front of a collapsing column against Martin & Moyce (1952).

Non-dimensional: Z = x_front / a, T = t sqrt(n^2 g / a) with n^2 = height / a
(T = t sqrt(2 g / a) for the paper's column of height 2a).  The error is
measured at the experimental points with Z <= z_max (the tank is 4a long):
relative error (Z_sim(T) - Z_exp) / Z_exp, its RMS and maximum, both as run
and after the best-fit shift s of the simulated time axis (Z_sim(T - s)),
which absorbs the finite gate-release time of the experiment.
"""

from dataclasses import asdict, dataclass

import numpy as np

from wcsph.tools.reference import read_csv

MM_TABLE2 = "mm1952_n2sq2_a2.25in_surge_front_table2.csv"


@dataclass
class SurgeScore:
    rms: float
    max: float
    shift: float
    rms_shifted: float
    max_shifted: float
    points: int

    def as_dict(self):
        return asdict(self)


def nondimensional(t, x, a, height, g=9.81):
    n2 = height / a
    return np.asarray(t) * np.sqrt(n2 * g / a), np.asarray(x) / a


def _errors(T_sim, Z_sim, T_exp, Z_exp, shift=0.0):
    z = np.interp(T_exp, T_sim + shift, Z_sim, left=np.nan, right=np.nan)
    return (z - Z_exp) / Z_exp


#: the time shifts tried by ``score`` (T units)
SHIFTS = np.linspace(-0.5, 0.5, 201)


def score(T_sim, Z_sim, reference=MM_TABLE2, z_max=4.0, shifts=SHIFTS):
    _, ref = read_csv(reference)
    keep = ref["Z"] <= z_max
    T_exp, Z_exp = ref["T"][keep], ref["Z"][keep]
    ok = T_exp <= T_sim.max()
    T_exp, Z_exp = T_exp[ok], Z_exp[ok]
    e0 = _errors(T_sim, Z_sim, T_exp, Z_exp)
    best = (np.inf, 0.0, None)
    for s in shifts:
        e = _errors(T_sim, Z_sim, T_exp, Z_exp, s)
        if np.all(np.isfinite(e)):
            r = float(np.sqrt(np.mean(e**2)))
            if r < best[0]:
                best = (r, float(s), e)
    return SurgeScore(
        rms=float(np.sqrt(np.nanmean(e0**2))),
        max=float(np.nanmax(np.abs(e0))),
        shift=best[1],
        rms_shifted=best[0],
        max_shifted=float(np.max(np.abs(best[2]))),
        points=int(len(T_exp)),
    )
