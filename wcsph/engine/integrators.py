"""Predictor-corrector time integration (Monaghan 1989), as in SPHysics 2D.

With RHS evaluated at the level stated:
    predictor:  phi^{n+1/2} = phi^n + dt/2 * RHS(phi^n)
    corrector:  phi^{n+1/2} = phi^n + dt/2 * RHS(phi^{n+1/2})
    final:      phi^{n+1}   = 2 phi^{n+1/2} - phi^n
i.e. the explicit midpoint rule, second order in dt.  The same two kernels
advance every field (position with the XSPH rate, velocity with the
acceleration, density with the continuity rate); the tests apply them to an
ODE and measure the order.
"""
from wcsph.engine._jit import njit, prange
from wcsph.engine.kinds import FLUID
from wcsph.engine.physics.eos import tait_one

#: deck ``time.integrator`` values (one for now, a registry for more)
INTEGRATORS = ("predictor_corrector",)


@njit(parallel=True)
def half_step(q0, rate, half_dt, q):
    """q = q0 + dt/2 * rate."""
    for i in prange(q.shape[0]):
        q[i] = q0[i] + half_dt * rate[i]


@njit(parallel=True)
def extrapolate(q, q0):
    """q = 2 q - q0  (phi^{n+1} from phi^{n+1/2})."""
    for i in prange(q.shape[0]):
        q[i] = 2.0 * q[i] - q0[i]


@njit(parallel=True)
def clamp_boundary_density(rho, kind, rho_min):
    """Dynamic boundary particles never go below rho0 (SPHysics 2D), so they never pull fluid."""
    for i in prange(rho.shape[0]):
        if kind[i] != FLUID and rho[i] < rho_min:
            rho[i] = rho_min


@njit(parallel=True)
def advance(x0, y0, u0, v0, rho_n, xu, xv, ax, ay, drho, half_dt, kind, clamp, rho0, B, gamma, c0,
            x, y, u, v, rho, p, c, pr2):
    """Every field from level n by dt/2 times its rate (predictor, corrector), then the EOS.

    Fused into one pass (one thread launch) on purpose; ``half_step`` is the
    same update written for one array.  Boundary densities are clamped to
    >= rho0 when ``clamp``.
    """
    for i in prange(x.shape[0]):
        x[i] = x0[i] + half_dt * xu[i]
        y[i] = y0[i] + half_dt * xv[i]
        u[i] = u0[i] + half_dt * ax[i]
        v[i] = v0[i] + half_dt * ay[i]
        r = rho_n[i] + half_dt * drho[i]
        if clamp and kind[i] != FLUID and r < rho0:
            r = rho0
        rho[i] = r
        p[i], c[i], pr2[i] = tait_one(r, rho0, B, gamma, c0)


@njit(parallel=True)
def finish(x0, y0, u0, v0, rho_n, kind, clamp, rho0, B, gamma, c0, x, y, u, v, rho, p, c, pr2):
    """phi^{n+1} = 2 phi^{n+1/2} - phi^n for every field, the clamp, then the EOS (one pass)."""
    for i in prange(x.shape[0]):
        x[i] = 2.0 * x[i] - x0[i]
        y[i] = 2.0 * y[i] - y0[i]
        u[i] = 2.0 * u[i] - u0[i]
        v[i] = 2.0 * v[i] - v0[i]
        r = 2.0 * rho[i] - rho_n[i]
        if clamp and kind[i] != FLUID and r < rho0:
            r = rho0
        rho[i] = r
        p[i], c[i], pr2[i] = tait_one(r, rho0, B, gamma, c0)


@njit(parallel=True)
def wrap_x(x, xmin, period):
    """Positions back into [xmin, xmin + period) in a domain periodic in x."""
    for i in prange(x.shape[0]):
        if x[i] < xmin:
            x[i] += period
        elif x[i] >= xmin + period:
            x[i] -= period
