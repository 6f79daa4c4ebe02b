"""Time integration: the predictor-corrector (Monaghan 1989, as in SPHysics 2D; two RHS evaluations per step)
and Verlet (one RHS evaluation per step, with a first-order corrective step every N, as DualSPHysics).

Predictor-corrector:

With RHS evaluated at the level stated:
    predictor:  phi^{n+1/2} = phi^n + dt/2 * RHS(phi^n)
    corrector:  phi^{n+1/2} = phi^n + dt/2 * RHS(phi^{n+1/2})
    final:      phi^{n+1}   = 2 phi^{n+1/2} - phi^n
i.e. the explicit midpoint rule, second order in dt.  The same two kernels
advance every field (position with the XSPH rate, velocity with the
acceleration, density with the continuity rate); the tests apply them to an
ODE and measure the order.

Verlet: see ``verlet``.
"""

from wcsph.engine._jit import njit, prange
from wcsph.engine.kinds import FLUID
from wcsph.engine.physics.eos import tait_one

#: deck ``time.integrator`` values
INTEGRATORS = ("predictor_corrector", "verlet")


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
def advance(
    x0, y0, u0, v0, rho_n, xu, xv, ax, ay, drho, half_dt, kind, clamp, rho0, B, gamma, c0, x, y, u, v, rho, p, c, pr2
):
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


@njit(parallel=True)
def verlet(
    x, y, u, v, rho, u1, v1, rho1, xu, xv, ax, ay, drho, dt, corrective, kind, clamp, rho0, B, gamma, c0, p, c, pr2
):
    """One Verlet step (Verlet 1967; Monaghan 2005; DualSPHysics' scheme) from the rates at level n, then the EOS.

        u^{n+1}   = u^{n-1} + 2 dt F^n          rho^{n+1} = rho^{n-1} + 2 dt D^n
        r^{n+1}   = r^n + dt U^n + dt^2 F^n / 2   (U: the XSPH position rate)

    and, when ``corrective`` (every ``time.verlet_every`` steps and the first), the first-order step
    u^{n+1} = u^n + dt F^n, rho^{n+1} = rho^n + dt D^n, which ties the two interleaved leapfrog chains
    together again.  ``u1, v1, rho1`` hold level n-1 on entry and level n on exit.  Boundary particles
    move with their own velocity (paddles are placed by their law afterwards) and keep their density
    clamped to >= rho0 when ``clamp``.
    """
    for i in prange(x.shape[0]):
        un, vn, rn = u[i], v[i], rho[i]
        if corrective:
            r = rn + dt * drho[i]
            if kind[i] == FLUID:
                u[i] = un + dt * ax[i]
                v[i] = vn + dt * ay[i]
        else:
            r = rho1[i] + 2.0 * dt * drho[i]
            if kind[i] == FLUID:
                u[i] = u1[i] + 2.0 * dt * ax[i]
                v[i] = v1[i] + 2.0 * dt * ay[i]
        x[i] = x[i] + dt * xu[i] + 0.5 * dt * dt * ax[i]
        y[i] = y[i] + dt * xv[i] + 0.5 * dt * dt * ay[i]
        if clamp and kind[i] != FLUID and r < rho0:
            r = rho0
        u1[i] = un
        v1[i] = vn
        rho1[i] = rn
        rho[i] = r
        p[i], c[i], pr2[i] = tait_one(r, rho0, B, gamma, c0)
