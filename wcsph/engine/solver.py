"""One predictor-corrector step of the WCSPH equations on the particle state.

The step, in the order it runs:
  1. when the particles may have moved more than half the skin since the last
     build (a Verlet list): bin, counting-sort and permute the particles, build
     the neighbour list;
  2. every N steps, the density filter (MLS or Shepard) on fluid particles;
  3. RHS at level n (with Antuono's density diffusion and gradient = "exact",
     after a pass for the renormalised density gradient; "lagged" sums it in
     the RHS pass for the next evaluation; with ``physics.gradient_correction``,
     after a pass for the correction matrix, which the step's second RHS reuses);
     dt from those rates (Monaghan or Courant);
  4. predictor to n+1/2 (+ EOS), RHS at n+1/2, corrector and extrapolation to
     n+1 (+ EOS), boundary densities clamped to >= rho0;
  5. in each ``[[damping]]`` zone the fluid velocity relaxed towards rest (``physics/damping.py``);
     with ``physics.shifting``, the fluid particles shifted down the gradient of
     particle concentration (``physics/shifting.py``), then wrapped if periodic.
The list stays valid while every particle has moved less than skin/2 since it
was built: ``moved`` bounds that motion by the sum of dt * max|U| per step.
Kernels never see the deck: ``Solver`` unpacks it into scalars once.
"""
import numpy as np

from wcsph.engine.boundaries.wavemakers import make_law, place
from wcsph.engine.integrators import advance, finish, wrap_x
from wcsph.engine.kernels import KERNELS
from wcsph.engine.neighbors import Grid, NeighborSearch, gather
from wcsph.engine.physics import filters
from wcsph.engine.physics.correction import correction_matrix
from wcsph.engine.physics.damping import damp
from wcsph.engine.physics.diffusion import density_gradient
from wcsph.engine.physics.eos import tait
from wcsph.engine.physics.shifting import shift_vectors
from wcsph.engine.physics.sps import strain
from wcsph.engine.rhs import rates
from wcsph.engine.state import CARRIED, FIELD_NAMES, GRADIENT, LEVEL_N, STRESS, State
from wcsph.engine.timestep import CRITERIA, LIMITERS, max_rate, step_limit
from wcsph.errors import InstabilityError

LIMITER_NAMES = LIMITERS


class Solver:
    def __init__(self, scene):
        deck, d = scene.deck, scene.derived
        self.state = scene.state
        self.d = d
        self._shift_work = None  # shifting's scratch arrays, made on its first call
        ph = deck.physics
        gc = ph.gradient_correction
        self.kgc = gc.kind == "kgc"
        self.kgc_blend = (gc.blend[0], gc.blend[1])
        self._kgc = (np.ones(1), np.zeros(1), np.ones(1))  # L of every particle; a dummy when off
        self.h = d.h
        self.kernel = KERNELS[ph.kernel.kind]
        visc = ph.viscosity
        self.alpha = getattr(visc, "alpha", 0.0) if visc.kind == "artificial" else 0.0
        self.nu0 = visc.nu0 if visc.kind == "laminar_sps" else 0.0
        self.use_sps = visc.kind == "laminar_sps" and visc.sps
        self.cs_delta2 = self.ci_delta2 = 0.0
        self.exact_stress = self.use_sps and visc.stress == "exact"
        if self.use_sps:
            delta = d.dx if visc.delta == "dx" else 0.5 * np.sqrt(2.0) * d.dx
            self.cs_delta2 = (visc.cs * delta) ** 2
            self.ci_delta2 = visc.ci * delta * delta
        self.eta2 = d.eta2
        self.eps = ph.xsph.epsilon
        self.gx, self.gy = d.gx, d.gy
        self.rho0, self.B, self.gamma, self.c0 = d.rho0, d.B, d.gamma, d.c0
        self.filter = ph.density_filter.kind
        dd = ph.density_diffusion
        self.ddt = 2.0 * dd.delta * d.h * d.c0 if dd.kind != "none" else 0.0
        self.ddt_hydro = d.rho0 / d.c0 ** 2 if dd.kind == "fourtakas" else 0.0
        self.ddt_gradient = dd.kind == "antuono" and dd.gradient == "exact"
        self.lag_gradient = dd.kind == "antuono" and dd.gradient == "lagged"
        self.filter_every = ph.density_filter.every
        sh = ph.shifting
        self.shifting = sh.kind == "fickian"
        self.shift_args = (sh.A, sh.threshold, sh.cap)
        self.clamp = deck.boundaries.clamp_density
        self.cfl = deck.time.cfl
        self.criterion = CRITERIA[deck.time.dt_criterion]
        self.dt_min = deck.time.dt_floor * d.dt0
        xmin, xmax, ymin, ymax = d.domain
        periodic = deck.domain is not None and deck.domain.periodic_x
        grid = Grid.covering(xmin, xmax, ymin, ymax, d.cell, periodic)
        self.period = grid.period
        self.xmin = xmin
        self.search = NeighborSearch(grid, self.state.n, d.cell, columns=self._columns(deck))
        self.step_no = 0
        self.t = 0.0
        self.dt = 0.0
        self.limiter_counts = dict.fromkeys(LIMITER_NAMES, 0)
        self.moved = np.inf          # bound on the motion since the last list build [m]
        self.expect = 0.0            # motion expected in the next step [m]
        self.rebuilds = 0
        self.law = make_law(deck.wavemaker, d.g, scene.deck_dir) if deck.wavemaker is not None else None
        if self.law is not None:
            self.flap = self.law.motion == "flap"
            self.hinge = (deck.wavemaker.x0, deck.wavemaker.y[0])
            self._place(0.0)
        n = self.state.n
        self.xb = np.empty(n)        # positions at the last list build (checkpoints rebuild the same list)
        self.yb = np.empty(n)
        self.filter_fallbacks = 0
        self.damping = [(z.x[0], z.x[1], z.rate) for z in deck.damping]

    @staticmethod
    def _columns(deck):
        r = 2.0 * deck.particles.h_over_dx * 1.1
        per_layer = 2 if deck.boundaries.layout == "staggered" else 1
        return int(np.pi * r * r * 1.3 * per_layer) + 8

    def _place(self, t):
        """Paddle particles where the wavemaker law puts them at time t."""
        if self.law is None:
            return
        s = self.state
        q, rate = self.law.at(t)
        place(s.kind, s.x_ref, s.y_ref, self.flap, q, rate, self.hinge[0], self.hinge[1], s.x, s.y, s.u, s.v)

    def _eos(self):
        s = self.state
        tait(s.rho, self.rho0, self.B, self.gamma, self.c0, s.p, s.c, s.pr2)

    def _rates(self):
        s, ns = self.state, self.search
        if self.exact_stress:
            strain(s.x, s.y, s.u, s.v, s.rho, s.m, s.kind, ns.nbr, ns.nn, self.h, self.kernel,
                   self.cs_delta2, self.ci_delta2, self.period, s.txx, s.txy, s.tyy)
        if self.ddt_gradient:
            density_gradient(s.x, s.y, s.rho, s.m, s.kind, ns.nbr, ns.nn, self.h, self.kernel, self.period,
                             s.grx, s.gry)
        rates(s.x, s.y, s.u, s.v, s.rho, s.pr2, s.c, s.m, s.kind, ns.nbr, ns.nn,
              self.h, self.kernel, self.alpha, self.eta2, self.eps, self.gx, self.gy,
              self.nu0, self.use_sps, self.cs_delta2, self.ci_delta2, s.txx, s.txy, s.tyy, self.period,
              self.ddt, self.ddt_hydro, s.grx, s.gry, self.lag_gradient, self.kgc, *self._kgc,
              s.ax, s.ay, s.drho, s.xu, s.xv, s.vsig, s.txx_new, s.txy_new, s.tyy_new, s.nu_t, s.grx_new, s.gry_new)
        if self.use_sps and not self.exact_stress:
            s.swap_carried(STRESS)
        if self.lag_gradient:
            s.swap_carried(GRADIENT)

    def _correct(self):
        """The gradient correction L at level n, which both RHS evaluations of the step use (positions move a
        small fraction of h in a step; a pass per evaluation would cost ~1.7x a plain step, one per step 1.33x)."""
        if not self.kgc:
            return
        s, ns = self.state, self.search
        if self._kgc[0].shape[0] != s.n:   # made on the first call (and after a removal): off costs nothing
            self._kgc = (np.empty(s.n), np.empty(s.n), np.empty(s.n))
        correction_matrix(s.x, s.y, s.rho, s.m, s.kind, ns.nbr, ns.nn, self.h, self.kernel, self.period,
                          *self.kgc_blend, *self._kgc)

    def _nu_max(self):
        if self.nu0 == 0.0 and not self.use_sps:
            return 0.0
        return self.nu0 + (float(self.state.nu_t.max()) if self.use_sps else 0.0)

    def _advance(self, half_dt):
        """Every field from level n by half_dt times its current rate, then the EOS."""
        s = self.state
        advance(s.x0, s.y0, s.u0, s.v0, s.rho_n, s.xu, s.xv, s.ax, s.ay, s.drho, half_dt, s.kind,
                self.clamp, self.rho0, self.B, self.gamma, self.c0, s.x, s.y, s.u, s.v, s.rho, s.p, s.c, s.pr2)

    def _finish(self):
        s = self.state
        finish(s.x0, s.y0, s.u0, s.v0, s.rho_n, s.kind, self.clamp, self.rho0, self.B, self.gamma, self.c0,
               s.x, s.y, s.u, s.v, s.rho, s.p, s.c, s.pr2)

    def _shift(self, dt):
        """Particle shifting at level n+1 (``physics/shifting.py``); the list stays valid: ``moved`` counts it."""
        s, ns = self.state, self.search
        coef, threshold, cap = self.shift_args
        work = self._shift_work
        if work is None or work[0].shape[0] != s.n:  # only runs that shift pay for these (and after a removal)
            work = self._shift_work = tuple(np.empty(s.n) for _ in range(6))
        biggest = shift_vectors(s.x, s.y, s.u, s.v, s.rho, s.m, s.kind, ns.nbr, ns.nn, self.h, self.kernel,
                                self.period, coef, dt, threshold, cap, s.shx, s.shy, *work)
        s.x += s.shx
        s.y += s.shy
        self.moved += biggest

    def apply_filter(self):
        s, ns = self.state, self.search
        if self.filter == "mls":
            filters.mls(s.x, s.y, s.rho, s.m, s.kind, ns.nbr, ns.nn, self.h, self.kernel, self.period, s.tmp,
                        s.fallback)
            self.filter_fallbacks += int(s.fallback.sum())
        else:
            filters.shepard(s.x, s.y, s.rho, s.m, s.kind, ns.nbr, ns.nn, self.h, self.kernel, self.period, s.tmp)
        s.rho[:] = s.tmp
        self._eos()

    def prepare(self):
        """Sort by cell, build the neighbour list, EOS (scratch is not permuted)."""
        s = self.state
        perm = self.search.sort(s.x, s.y)
        s.permute(perm, gather)
        self.search.build(s.x, s.y)
        self.xb[:] = s.x
        self.yb[:] = s.y
        self._eos()
        self.moved = 0.0
        self.rebuilds += 1

    def remove(self, gone):
        """Drop the particles where the mask ``gone`` is true (fluid that left the domain).  The neighbour list
        is rebuilt from the kept particles' positions at its last build, as a checkpoint restores it: the same
        list less the removed, still valid for the skin, and the order still the cell order of that build."""
        self._shrink(~np.asarray(gone, bool))
        perm = self.search.sort(self.xb, self.yb)
        if not np.array_equal(perm, np.arange(perm.size)):  # cannot happen: a subsequence of a sorted order
            raise AssertionError("particles out of the cell order of the last list build")
        self.search.build(self.xb, self.yb)
        self._eos()

    def _shrink(self, keep):
        s, ns = self.state, self.search
        new = State(**{name: getattr(s, name)[keep] for name in FIELD_NAMES})
        for name in (*CARRIED, *LEVEL_N):  # level n too: a stop later in this step writes the last good state
            getattr(new, name)[:] = getattr(s, name)[keep]
        self.state = new
        self.xb, self.yb = self.xb[keep], self.yb[keep]
        self.search = NeighborSearch(ns.grid, new.n, ns.radius, columns=ns.nbr.shape[1])

    # --- checkpoints ------------------------------------------------------------------------------
    SCALARS = ("step_no", "t", "dt", "moved", "expect", "rebuilds", "filter_fallbacks")

    def snapshot(self):
        """(arrays, scalars) that restore this solver exactly, neighbour list included."""
        s = self.state
        arrays = {name: getattr(s, name) for name in (*FIELD_NAMES, *CARRIED)}
        arrays.update(x_build=self.xb, y_build=self.yb)
        scalars = {k: getattr(self, k) for k in self.SCALARS}
        scalars.update(limiter_counts=dict(self.limiter_counts), columns=int(self.search.nbr.shape[1]))
        return arrays, scalars

    def restore(self, arrays, scalars):
        s = self.state
        if arrays["x"].shape[0] < s.n and np.isin(arrays["id"], s.id).all():  # particles removed before it
            self._shrink(np.isin(s.id, arrays["id"]))
            s = self.state
        if arrays["x"].shape != s.x.shape:
            raise ValueError(f"checkpoint holds {arrays['x'].shape[0]} particles, the deck makes {s.n}")
        for name in FIELD_NAMES:
            getattr(s, name)[:] = arrays[name]
        for name in CARRIED:   # absent from checkpoints of versions before the lagged SPS stress / gradient
            getattr(s, name)[:] = arrays[name] if name in arrays else 0.0
        self.xb[:] = arrays["x_build"]
        self.yb[:] = arrays["y_build"]
        # the list is rebuilt from the positions it was built from, in the same order: identical
        perm = self.search.sort(self.xb, self.yb)
        if not np.array_equal(perm, np.arange(s.n)):
            raise ValueError("checkpoint particles are not in cell order")
        if self.search.nbr.shape[1] != scalars["columns"]:
            self.search.nbr = np.zeros((s.n, scalars["columns"]), np.uint32)
        self.search.build(self.xb, self.yb)
        self._eos()
        for k in self.SCALARS:
            setattr(self, k, scalars[k])
        self.limiter_counts = dict(scalars["limiter_counts"])

    def step(self):
        s = self.state
        half_skin = 0.5 * self.d.skin
        if self.moved + self.expect >= half_skin:
            self.prepare()
        if self.filter != "none" and self.step_no > 0 and self.step_no % self.filter_every == 0:
            self.apply_filter()
        s.save_level()
        self._correct()
        self._rates()
        dt, which, who, umax = step_limit(s.ax, s.ay, s.u, s.v, s.xu, s.xv, s.c, s.vsig, s.kind,
                                          self.h, self.cfl, self.criterion, self._nu_max())
        if self.moved + 0.5 * dt * umax >= half_skin:   # rare: motion grew faster than expected
            self.prepare()
            s.save_level()
            self._correct()                     # the particles were permuted
            self._rates()
            dt, which, who, umax = step_limit(s.ax, s.ay, s.u, s.v, s.xu, s.xv, s.c, s.vsig, s.kind,
                                              self.h, self.cfl, self.criterion, self._nu_max())
        if not dt >= self.dt_min:
            pid = int(s.id[who]) if who >= 0 else -1
            raise InstabilityError(self.step_no, self.t, pid, "time step dt", float(dt),
                                   f"below the floor {self.dt_min:.3g} s = time.dt_floor x first dt; "
                                   f"limited by the {LIMITER_NAMES[which]} criterion", t_last_good=self.t)
        self.limiter_counts[LIMITER_NAMES[which]] += 1
        half = 0.5 * dt
        self._advance(half)                      # predictor: phi^{n+1/2} = phi^n + dt/2 RHS(phi^n)
        self._place(self.t + half)               # the wavemaker follows its law exactly
        self._rates()                            # RHS at n + 1/2
        self._advance(half)                      # corrector: phi^{n+1/2} = phi^n + dt/2 RHS(phi^{n+1/2})
        self._finish()                           # phi^{n+1} = 2 phi^{n+1/2} - phi^n
        self._place(self.t + dt)
        for start, end, rate in self.damping:     # numerical beaches: fluid velocity relaxed to rest
            damp(s.x, s.u, s.v, s.kind, start, end, rate, dt)
        umax_half = max_rate(s.xu, s.xv)
        self.moved += dt * umax_half
        if self.shifting:
            self._shift(dt)
        if self.period > 0.0:
            wrap_x(s.x, self.xmin, self.period)
        self.expect = 1.5 * dt * max(umax, umax_half)
        self.dt = dt
        self.t += dt
        self.step_no += 1
        return dt


