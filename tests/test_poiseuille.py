"""Start-up plane Poiseuille flow (Morris et al. 1997): the laminar operator, no-slip walls, periodic x.

Dynamic boundary particles put the no-slip plane on their first layer, which
lies dx/2 outside each wall line in wcsph's layout (measured: fitting the
plane gives 0.57 dx at L/dx = 20).  The flow is therefore compared with the
series solution for the channel between the first boundary layers,
width L + dx; against the nominal width L the steady profile is ~12 % off.
"""

import numpy as np
import pytest

from wcsph.deck.load import validate
from wcsph.engine.solver import Solver
from wcsph.scene.build import build
from wcsph.tools.reference import read_csv

L, NU, F = 1e-3, 1e-6, 2e-4
UMAX = F * L * L / (8 * NU)


def series(y, t, width=L, terms=200):
    """u(y, t) of ANALYTIC.md sec. 6.1 (positive F, positive flow) between plates y = 0 and y = width."""
    u = F / (2 * NU) * y * (width - y)
    for n in range(terms):
        m = 2 * n + 1
        u -= (
            4
            * F
            * width**2
            / (NU * np.pi**3 * m**3)
            * np.sin(m * np.pi * y / width)
            * np.exp(-m * m * np.pi**2 * NU * t / width**2)
        )
    return u


def test_series_matches_the_shipped_profiles():
    _, ref = read_csv("poiseuille_couette_startup_profiles_computed.csv")
    for tau in ("0.0225", "0.1125", "1"):
        assert np.allclose(series(ref["eta"] * L, float(tau) * L * L / NU) / UMAX, ref[f"pois_tau{tau}"], atol=2e-6)


def _deck(n_across):
    dx = L / n_across
    lx = 12 * dx
    return validate(
        {
            "name": "poiseuille",
            "particles": {"dx": dx, "h_over_dx": 1.3},
            "fluid": [{"kind": "block", "x": [0.0, lx], "y": [0.0, L], "hydrostatic": False}],
            "boundaries": {
                "layers": 3,
                "layout": "lattice",
                "walls": [
                    {"kind": "polyline", "points": [[0.0, 0.0], [lx, 0.0]]},
                    {"kind": "polyline", "points": [[lx, L], [0.0, L]]},
                ],
            },
            "domain": {"x": [0.0, lx], "y": [-0.5 * L, 1.5 * L], "periodic_x": True},
            "physics": {
                "gravity": [F, 0.0],
                "eos": {"v_max": UMAX, "coef": 10.0},
                "viscosity": {"kind": "laminar_sps", "nu0": NU, "sps": False},
                "xsph": {"epsilon": 0.0},
                "density_filter": {"kind": "none"},
            },
            "time": {"t_end": 1.0, "cfl": 0.2},
            "output": {"every": 1.0, "enabled": False},
        }
    )


@pytest.mark.slow
@pytest.mark.parametrize("n_across", [20])
def test_startup_profile_within_2_percent(n_across):
    solver = Solver(build(_deck(n_across)))
    s = solver.state
    times = [0.0225, 0.045, 0.1125, 0.225, 1.0]
    errors = {}
    while times:
        solver.step()
        if solver.t >= times[0]:
            fl = s.kind == 0
            y, u = s.y[fl], s.u[fl]
            rows = np.round(y / (L / n_across) - 0.5).astype(int)
            ym = np.array([y[rows == r].mean() for r in range(n_across)])
            um = np.array([u[rows == r].mean() for r in range(n_across)])
            dx = L / n_across
            exact = series(ym + 0.5 * dx, solver.t, width=L + dx)  # no-slip on the first boundary layers
            errors[times.pop(0)] = np.sqrt(np.mean((um - exact) ** 2)) / UMAX
            assert np.all(s.x >= 0) and np.all(s.x < 12 * L / n_across)  # wrapped into the period
    print("L2 / u_max:", {k: round(float(v), 4) for k, v in errors.items()})
    assert max(errors.values()) < 0.02, errors
    assert errors[1.0] < 0.02
