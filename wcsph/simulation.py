"""The driver: the Python loop around the solver, its schedules and its I/O.

``run(scene, out_dir, reporter)`` writes into ``out_dir``:
  resolved.toml          the deck with defaults and derived constants explicit
  particles.pvd          ParaView collection (valid at every moment)
  particles_NNNNNN.vtu   frames every ``output.every`` seconds of physical time
  <gauge>.csv            one file per ``[[gauges]]`` entry
  run.json               version, commit, deck hash, threads, counts, timings, status
A run that goes unstable writes its last good state as a final frame, marks
``run.json`` failed with the reason and raises :class:`InstabilityError`.
"""
import time
from pathlib import Path

import tomli_w

from wcsph import _jit
from wcsph.checks import QUANTITY, first_bad
from wcsph.errors import InstabilityError
from wcsph.gauges import make_gauges
from wcsph.io import atomic
from wcsph.io.runinfo import base_info
from wcsph.io.vtu import PVDWriter, frame_name, write_frame
from wcsph.physics.eos import tait
from wcsph.scene import resolved
from wcsph.solver import LIMITER_NAMES, Solver
from wcsph.warmup import warm_up

#: files a run writes (anything else in the folder belongs to the user)
OWN_FILES = ("resolved.toml", "particles.pvd", "run.json")


def resolved_text(scene):
    return tomli_w.dumps(resolved(scene.deck, scene.derived))


class Run:
    def __init__(self, scene, out_dir, reporter):
        self.scene = scene
        self.deck = scene.deck
        self.d = scene.derived
        self.out = Path(out_dir)
        self.rep = reporter
        self.frames = 0
        self.step_wall = 0.0

    # --- output -------------------------------------------------------------------------------
    def _frame(self, solver, level_n=False):
        if not self.deck.output.enabled:
            return
        s = solver.state
        fields = s.by_id(level_n=level_n)
        p = fields["rho"].copy()
        c, pr2 = p.copy(), p.copy()
        tait(fields["rho"], solver.rho0, solver.B, solver.gamma, solver.c0, p, c, pr2)
        name = frame_name(self.frames)
        write_frame(self.out / name, fields, p)
        self.pvd.add(solver.t if not level_n else self._t_level_n, name)
        self.frames += 1

    def _info(self, solver, status, **extra):
        steps = solver.step_no
        mps = self.d.n_particles * steps / self.step_wall if self.step_wall > 0 else 0.0
        info = dict(self.info, status=status, steps=steps, t=solver.t, frames=self.frames,
                    wall_s=round(time.perf_counter() - self.t_start, 3), step_wall_s=round(self.step_wall, 3),
                    compile_s=round(self.compile_s, 3), particle_steps_per_s=round(mps, 1),
                    dt_limited_by={k: v for k, v in solver.limiter_counts.items()},
                    neighbour_rebuilds=solver.rebuilds, mls_shepard_fallbacks=solver.filter_fallbacks)
        info.update(extra)
        atomic.write_json(self.out / "run.json", info)
        return info

    # --- the loop -----------------------------------------------------------------------------
    def run(self):
        deck, d, rep = self.deck, self.d, self.rep
        self.t_start = time.perf_counter()
        text = resolved_text(self.scene)
        atomic.write_text(self.out / "resolved.toml", text)
        rep.say(f"{deck.name}: {d.n_particles:,} particles ({d.n_fluid:,} fluid), h = {d.h:.4g} m, "
                f"c0 = {d.c0:.4g} m/s, first dt ~ {d.dt0:.3g} s")
        for w in self.scene.warnings:
            rep.warn(w)
        rep.say("preparing numba kernels (compiling on a first run, cached afterwards) ...")
        self.compile_s, compiled = warm_up(deck)
        rep.say(f"kernels {'compiled' if compiled else 'loaded from cache'} in {self.compile_s:.1f} s")
        layer, threads = _jit.threading_info()
        self.info = base_info(deck, d, text, threads, layer)
        solver = Solver(self.scene)
        self.pvd = PVDWriter(self.out / "particles.pvd")
        gauges = make_gauges(deck, d, self.out)
        solver.prepare()
        self._frame(solver)
        for g in gauges:
            g.write(solver.t, solver.state)
        self._info(solver, "running")
        t_end, every = deck.time.t_end, deck.output.every
        next_frame = every
        rep.start(t_end)
        xmin, xmax, ymin, ymax = d.domain
        lo, hi = (r * d.rho0 for r in deck.checks.rho_band)
        s = solver.state
        try:
            while solver.t < t_end - 1e-12 * t_end:
                if solver.step_no >= deck.time.max_steps:
                    raise InstabilityError(solver.step_no, solver.t, -1, "step count", solver.step_no,
                                           f"time.max_steps = {deck.time.max_steps} reached before t_end")
                self._t_level_n = solver.t
                t0 = time.perf_counter()
                dt = solver.step()
                self.step_wall += time.perf_counter() - t0
                s = solver.state
                code, i, value = first_bad(s.x, s.y, s.u, s.v, s.rho, s.kind, xmin, xmax, ymin, ymax, lo, hi)
                if code:
                    raise InstabilityError(solver.step_no, solver.t, int(s.id[i]), QUANTITY[code], float(value),
                                           _band_detail(code, lo, hi, d.domain))
                for g in gauges:
                    if g.due(solver.t):
                        g.write(solver.t, s)
                rate = solver.step_no / self.step_wall if self.step_wall else 0.0
                rep.step(solver.t, solver.step_no, rate)
                if solver.t >= next_frame - 1e-12 or solver.t >= t_end - 1e-12 * t_end:
                    self._frame(solver)
                    while next_frame <= solver.t + 1e-12:
                        next_frame += every
                    mps = d.n_particles * solver.step_no / self.step_wall / 1e6
                    limiter = max(solver.limiter_counts, key=solver.limiter_counts.get)
                    rep.frame(self.frames - 1, solver.t, solver.step_no, dt, limiter, mps)
                    self._info(solver, "running")
        except InstabilityError as exc:
            rep.stop()
            self._frame(solver, level_n=True)
            self._info(solver, "failed", reason=str(exc), failed_step=exc.step, failed_particle=exc.particle,
                       failed_quantity=exc.quantity)
            raise
        except KeyboardInterrupt:
            rep.stop()
            self._info(solver, "interrupted")
            raise
        finally:
            for g in gauges:
                g.close()
        rep.stop()
        info = self._info(solver, "done")
        limits = ", ".join(f"{k} {v}" for k, v in solver.limiter_counts.items())
        rep.say(f"done: {solver.step_no} steps to t = {solver.t:.6g} s in {info['wall_s']:.1f} s "
                f"(stepping {self.step_wall:.1f} s, {info['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s, "
                f"compile {self.compile_s:.1f} s); dt limited by: {limits}; {self.frames} frames in {self.out}")
        return info


def _band_detail(code, lo, hi, domain):
    if code == 4:
        return f"allowed [{lo:g}, {hi:g}] kg/m^3"
    if code == 5:
        return f"domain x {domain[0]:.4g}..{domain[1]:.4g}, y {domain[2]:.4g}..{domain[3]:.4g} m"
    return ""


def run(scene, out_dir, reporter):
    return Run(scene, out_dir, reporter).run()



