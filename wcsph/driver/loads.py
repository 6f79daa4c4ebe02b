"""Load gauges: wall pressure sensors and forces on a wall segment or the paddle (docs/guide/loads.md).

``WallPressure``: at each point of the sensor, the Shepard mean of the fluid pressures within 2h of the point
``offset`` off the face, each carried hydrostatically to the sensor's point on the face,

    p_s = sum_i W(r_o - r_i) (p_i + rho0 g . (r_s - r_i)) / sum_i W(r_o - r_i),

NaN (dry) where the fluid's kernel completeness sum_i W m_i / rho_i at r_o is below ``dry_below``.  A segment
reads the mean over its points, a dry one counting 0 (atmospheric), NaN only when all are dry.

``Force``: minus the sum over the fluid of the pair forces that the gauge's boundary particles b exert on it in
the momentum equation (``engine/rhs.py``: pressure with Pi_ab or the Riemann solver's dissipation, laminar or
Morris viscosity, SPS), weighted by the share of b in the segment (``scene.wall_gauges.behind``), per unit width
[N/m]; and the power sum_b F_b . u_b [W/m] of the paddle.  Evaluated on the state at the end of the step.
"""

import math

import numpy as np

from wcsph.driver.sampling import _probe_at
from wcsph.engine._jit import njit
from wcsph.engine.kernels import KERNELS, kernel_wf
from wcsph.engine.kinds import FLUID, PADDLE, WALL
from wcsph.engine.neighbors import min_image
from wcsph.engine.physics.pressure import pressure
from wcsph.engine.physics.riemann import riemann_dissipation
from wcsph.engine.physics.sps import sps_divergence
from wcsph.engine.physics.viscosity import artificial, laminar, morris, mu_ab


def wall_sample(x, y, kind, p, m, rho, xo, yo, xs, ys, h, kernel, rho0, gx, gy, dry_below):
    """(p at the sensor (xs, ys) from the fluid around the sample point (xo, yo), its kernel completeness)."""
    ps, _, _, vol = _probe_at(x, y, kind, p, p, p, m, rho, xo, yo, h, kernel, xs, ys, rho0 * gx, rho0 * gy)
    if vol < dry_below or not ps == ps:
        return np.nan, vol
    return ps, vol


class WallPressure:
    """A wall's pressure at a point of its face, or the mean over a segment of it (module docstring)."""

    def __init__(self, spec, derived, deck=None, level=None):
        from wcsph.scene.wall_gauges import faces, sensor_points

        self.name, self.every = spec.name, spec.every
        self.offset = spec.offset if spec.offset is not None else 2.0 * derived.h
        self.pts, self.samples = sensor_points(spec, faces(deck), derived, self.offset)
        self.h, self.kernel = derived.h, KERNELS[deck.physics.kernel.kind]
        self.rho0, self.gx, self.gy, self.dry = derived.rho0, derived.gx, derived.gy, spec.dry_below
        self.columns = ("t", "p", "wet")
        self.units = ("s", "Pa", "1")
        where = (
            f"at ({self.pts[0, 0]:.6g}, {self.pts[0, 1]:.6g}) m"
            if spec.at is not None
            else f"mean over {len(self.pts)} points along {spec.segment} m (a dry point reads 0)"
        )
        self.describe = (
            f"wall pressure {where}: Shepard mean of the fluid pressures within 2h of the point "
            f"{self.offset:.6g} m off the face (and off a corner's other face), each corrected "
            "hydrostatically to the face, p_i + rho0 g . (r_sensor - r_i); NaN when dry (fluid kernel "
            f"completeness below {self.dry:g}); wet = the fraction of the points that are wet"
        )

    def sample(self, t, state):
        # only the fluid within 2h of the sample points can count: picked once per sample, in their order (the
        # sums are those over every particle, bit for bit), so a long segment costs one pass, not one per point
        r, box = 2.0 * self.h, np.asarray(self.samples, float).reshape(-1, 2)
        s = state
        near = np.flatnonzero(
            (s.x > box[:, 0].min() - r)
            & (s.x < box[:, 0].max() + r)
            & (s.y > box[:, 1].min() - r)
            & (s.y < box[:, 1].max() + r)
            & (s.kind == FLUID)
        )
        x, y, kind, p, m, rho = (a[near] for a in (s.x, s.y, s.kind, s.p, s.m, s.rho))
        vals = [
            wall_sample(
                x,
                y,
                kind,
                p,
                m,
                rho,
                xo,
                yo,
                xs,
                ys,
                self.h,
                self.kernel,
                self.rho0,
                self.gx,
                self.gy,
                self.dry,
            )[0]
            for (xo, yo), (xs, ys) in zip(self.samples, self.pts)
        ]
        vals = np.asarray(vals)
        wet = np.isfinite(vals)
        if not wet.any():
            return (t, np.nan, 0.0)
        return (t, float(np.sum(vals[wet]) / vals.size), float(wet.mean()))


@njit
def pair_forces(
    x,
    y,
    u,
    v,
    rho,
    pr2,
    c,
    m,
    kind,
    txx,
    txy,
    tyy,
    weight,
    h,
    kernel,
    alpha,
    nu0,
    eta2,
    period,
    art,
    lam,
    mor,
    sps,
    riem,
    r_eta,
    xlo,
    xhi,
    ylo,
    yhi,
):
    """(Fx, Fy, power) on the weighted boundary particles from the fluid (the RHS's pair terms, negated: pressure
    with Pi_ab or the Riemann solver's dissipation, laminar, Morris, SPS)."""
    bs = np.nonzero(weight > 0.0)[0]
    support2 = 4.0 * h * h
    inv_h = 1.0 / h
    fx = 0.0
    fy = 0.0
    power = 0.0
    for a in range(x.shape[0]):
        if kind[a] != FLUID or x[a] < xlo or x[a] > xhi or y[a] < ylo or y[a] > yhi:
            if period == 0.0 or kind[a] != FLUID:
                continue
        for b in bs:
            dx = min_image(x[a] - x[b], period) if period > 0.0 else x[a] - x[b]
            dy = y[a] - y[b]
            r2 = dx * dx + dy * dy
            if r2 >= support2:
                continue
            w, f = kernel_wf(kernel, math.sqrt(r2) * inv_h, h)
            dux = u[a] - u[b]
            duy = v[a] - v[b]
            vdotr = dux * dx + duy * dy
            mb = m[b]
            inv_r2e = 1.0 / (r2 + eta2)
            inv_rho_ab = 2.0 / (rho[a] + rho[b])
            coef = pr2[a] + pr2[b]
            if art:
                coef += artificial(alpha, mu_ab(h, vdotr, inv_r2e), c[a], c[b], inv_rho_ab)
            if riem:
                cmean = 0.5 * (c[a] + c[b])
                coef += riemann_dissipation(
                    r_eta, vdotr, math.sqrt(r2), 0.5 * (rho[a] + rho[b]) * cmean, cmean, rho[a], rho[b]
                )
            px, py = pressure(mb, coef, f, dx, dy)
            ax = -px
            ay = -py
            if lam:
                k = laminar(nu0, mb, f, r2, inv_rho_ab, inv_r2e)
                ax += k * dux
                ay += k * duy
            if mor:
                k = morris(nu0, mb, f, r2, rho[a], rho[b], inv_r2e)
                ax += k * dux
                ay += k * duy
            if sps:
                tx, ty = sps_divergence(mb, f, txx[a] + txx[b], txy[a] + txy[b], tyy[a] + tyy[b], dx, dy)
                ax += tx
                ay += ty
            wb = weight[b] * m[a]  # the force on b is minus the one on a
            fx -= wb * ax
            fy -= wb * ay
            power -= wb * (ax * u[b] + ay * v[b])
    return fx, fy, power


class Force:
    """Force per unit width on a wall segment or the paddle from the fluid, with the paddle's power."""

    def __init__(self, spec, derived, deck=None, level=None, initial=None):
        from wcsph.scene.params import engine_records
        from wcsph.scene.wall_gauges import behind, face_along, faces

        self.name, self.every = spec.name, spec.every
        terms, prm = engine_records(deck, derived)
        self.prm, self.h = prm, derived.h
        self.flags = (
            terms.viscosity == "artificial",
            terms.viscosity == "laminar",
            terms.viscosity == "morris",
            bool(terms.sps),
            bool(terms.riemann),
            prm.riemann_eta,
        )
        if initial is None:
            raise ValueError("a force gauge needs the scene's initial state")
        by_id = np.zeros(int(initial.id.max()) + 1)
        if spec.paddle:
            by_id[initial.id[initial.kind == PADDLE]] = 1.0
            self.columns, self.units = ("t", "fx", "fy", "power"), ("s", "N/m", "N/m", "W/m")
            what = "the wavemaker's paddle (all its particles), with its power sum_b F_b . u_b"
        else:
            w = behind(spec.segment, deck, derived, initial.x, initial.y, initial.kind == WALL)
            by_id[initial.id] = w
            self.normal = face_along(spec.segment, faces(deck), derived.dx).normal
            self.columns, self.units = ("t", "fx", "fy", "fn"), ("s", "N/m", "N/m", "N/m")
            what = (
                f"the wall segment {spec.segment} m ({int(np.count_nonzero(w))} boundary particles behind it, "
                "a corner's shared by its faces); fn: the component pushing into the wall"
            )
        self.by_id = by_id
        self.moving = spec.paddle
        self.kgc = terms.kgc
        self.describe = (
            f"force per unit width on {what}: minus the sum over the fluid of the pair forces of "
            "the momentum equation from those particles (pressure with Pi_ab, viscosity, SPS)"
            + ("; with the kernel gradient correction the plain gradient" if terms.kgc else "")
        )

    def sample(self, t, state):
        s, p = state, self.prm
        weight = self.by_id[s.id]
        sel = weight > 0.0
        if not sel.any():
            return (t, np.nan, np.nan, np.nan)
        r = 2.0 * self.h
        box = (s.x[sel].min() - r, s.x[sel].max() + r, s.y[sel].min() - r, s.y[sel].max() + r)
        fx, fy, power = pair_forces(
            s.x,
            s.y,
            s.u,
            s.v,
            s.rho,
            s.pr2,
            s.c,
            s.m,
            s.kind,
            s.txx,
            s.txy,
            s.tyy,
            weight,
            p.h,
            p.kernel,
            p.alpha,
            p.nu0,
            p.eta2,
            p.period,
            *self.flags,
            *box,
        )
        if self.moving:
            return (t, fx, fy, power)
        return (t, fx, fy, -(fx * self.normal[0] + fy * self.normal[1]))
