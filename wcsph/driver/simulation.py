"""The driver: the Python loop around the solver, its schedules and its I/O.

``Run(scene, out_dir, reporter, resume=False).run()`` writes into ``out_dir``:
  resolved.toml          the deck with defaults and derived constants explicit
  particles.pvd          ParaView collection (valid at every moment)
  particles_NNNNNN.vtu   frames every ``output.every`` seconds of physical time
  <gauge>.csv            one file per ``[[gauges]]`` entry
  removed.csv            fluid particles removed on leaving the domain or the density band
                         (``checks.out_of_domain`` / ``checks.out_of_band = "remove"``)
  checkpoint.npz         the whole state, every ``checkpoint.every_frames`` frames, at the end, on a signal
  run.json               version, commit, deck hash, threads, counts, timings, status
A run that goes unstable writes its last good state as a final frame, marks
``run.json`` failed with the reason and raises :class:`InstabilityError`.
On the frame schedule :class:`wcsph.driver.health.Health` measures pressure noise and
particles through walls; ``run.json["health"]`` classes the run stable, noisy,
leaking or blown_up.
SIGINT / SIGTERM finish the step, write a frame and a checkpoint, and raise
:class:`Interrupted`; reaching ``time.max_steps`` before ``t_end`` does the same and
raises :class:`StepLimit`.  ``resume=True`` continues from ``checkpoint.npz``.
"""

import signal
import time
import zipfile
from pathlib import Path
from types import SimpleNamespace

from wcsph.driver.checks import QUANTITY, band_advice, band_detail, first_bad, sound_advice
from wcsph.driver.gauges import make_gauges
from wcsph.driver.health import LEAK, Health
from wcsph.driver.outflow import NAME as REMOVED
from wcsph.driver.outflow import Outflow, out_of_band
from wcsph.driver.resume_check import differences, resolved_text
from wcsph.driver.warmup import warm_up
from wcsph.engine import _jit
from wcsph.engine.kinds import FLUID
from wcsph.engine.physics.eos import tait
from wcsph.engine.solver import Solver
from wcsph.errors import DeckError, InstabilityError, Interrupted, StepLimit
from wcsph.io import atomic, checkpoint
from wcsph.io.runinfo import base_info
from wcsph.io.vtu import PVDWriter, frame_name, write_frame
from wcsph.scene.build import resolved, wall_lines

#: files a run writes (anything else in the folder belongs to the user)
OWN_FILES = ("resolved.toml", "particles.pvd", "run.json", checkpoint.NAME, REMOVED)


class Run:
    def __init__(self, scene, out_dir, reporter, resume=False):
        self.scene = scene
        self.deck = scene.deck
        self.d = scene.derived
        self.out = Path(out_dir)
        self.rep = reporter
        self.resume = resume
        self.frames = 0
        self.step_wall = 0.0
        self.next_frame = self.deck.output.every
        self.times = sorted(set(self.deck.output.times))  # frames at chosen times, besides the schedule
        self.next_time = 0  # the index of the next of them
        self.stop_signal = None
        self.outflow = None

    # --- output -------------------------------------------------------------------------------
    def _frame(self, solver, level_n=False, t=None):
        if not self.deck.output.enabled:
            return
        s = solver.state
        fields = s.by_id(level_n=level_n)
        p = fields["rho"].copy()
        c, pr2 = p.copy(), p.copy()
        prm = solver.prm
        tait(fields["rho"], prm.rho0, prm.B, prm.gamma, prm.c0, p, c, pr2)
        name = frame_name(self.frames)
        write_frame(self.out / name, fields, p)
        self.pvd.add(solver.t if t is None else t, name)
        self.frames += 1

    def _past_times(self, t):
        while self.next_time < len(self.times) and self.times[self.next_time] <= t + 1e-12:
            self.next_time += 1

    def _checkpoint(self, solver, gauges):
        arrays, scalars = solver.snapshot()
        meta = dict(
            solver=scalars,
            frames=self.frames,
            next_frame=self.next_frame,
            next_time=self.next_time,
            gauges={g.gauge.name: g.next_t for g in gauges},
            pvd=self.pvd.entries,
            step_wall=self.step_wall,
            resolved=resolved(self.deck, self.d),
            health=dict(noise=[float(v) for v in self.health.noise], leaked=list(self.health.leaked)),
            outflow=self.outflow.counts() if self.outflow is not None else None,
        )
        checkpoint.write(self.out / checkpoint.NAME, arrays, meta)

    def _info(self, solver, status, **extra):
        steps = solver.step_no
        mps = self.d.n_particles * (steps - self.first_step) / self.step_wall if self.step_wall > 0 else 0.0
        info = dict(
            self.info,
            status=status,
            steps=steps,
            t=solver.t,
            frames=self.frames,
            wall_s=round(time.perf_counter() - self.t_start, 3),
            step_wall_s=round(self.step_wall, 3),
            compile_s=round(self.compile_s, 3),
            particle_steps_per_s=round(mps, 1),
            dt_limited_by=dict(solver.limiter_counts),
            neighbour_rebuilds=solver.rebuilds,
            mls_shepard_fallbacks=solver.filter_fallbacks,
            resumed_at_step=self.resumed_at,
            health=self.health.summary(stopped_by=extra.get("failed_quantity") if status == "failed" else None),
        )
        info.update(extra)
        atomic.write_json(self.out / "run.json", info)
        return info

    # --- start: fresh or from a checkpoint ----------------------------------------------------------
    def _start_fresh(self, solver):
        self.pvd = PVDWriter(self.out / "particles.pvd")
        gauges = make_gauges(self.deck, self.d, self.out, initial=self.initial, walls=wall_lines(self.deck))
        self._start_outflow()
        solver.prepare()
        self._frame(solver)
        for g in gauges:
            g.write(solver.t, solver.state)
        return gauges

    def _start_resumed(self, solver):
        path = self.out / checkpoint.NAME
        if not path.exists():
            raise DeckError(("--resume", str(self.out), f"no {checkpoint.NAME} there to resume from"))
        try:
            arrays, meta = checkpoint.read(path)
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile) as e:
            if isinstance(e, OSError) and not isinstance(e, zipfile.BadZipFile) and e.errno is not None:
                raise
            raise DeckError(
                (
                    "--resume",
                    str(self.out),
                    f"its {checkpoint.NAME} cannot be read, it is damaged or "
                    f"truncated ({type(e).__name__}: {e}); the run cannot continue from it",
                )
            ) from None
        diffs = list(differences(meta["resolved"], resolved(self.deck, self.d), deck=self.deck))
        if diffs:
            raise DeckError(
                [
                    (
                        k,
                        b,
                        f"differs from the checkpointed run ({a!r}); only time.t_end and "
                        f"time.max_steps may change on --resume",
                    )
                    for k, a, b in diffs[:5]
                ]
            )
        solver.restore(arrays, meta["solver"])
        t_ck = solver.t
        if self.deck.time.t_end <= t_ck * (1 + 1e-12):
            raise DeckError(
                (
                    "time.t_end",
                    self.deck.time.t_end,
                    f"the run in {self.out} is already at t = {t_ck:.6g} s: "
                    "pass a later --set time.t_end=... to continue it",
                )
            )
        past = meta.get("health") or {}  # the samples before the checkpoint (none in checkpoints before 2026-12-18)
        self.health.noise, self.health.leaked = list(past.get("noise", [])), list(past.get("leaked", []))
        self.frames = meta["frames"]
        self.next_frame = meta["next_frame"]
        self.next_time = meta.get("next_time", sum(t <= meta["solver"]["t"] + 1e-12 for t in self.times))
        self.step_wall = meta["step_wall"]
        self.pvd = PVDWriter(self.out / "particles.pvd", [tuple(e) for e in meta["pvd"]])
        self.pvd.write()  # frames written after the checkpoint (before a crash) are dropped
        for f in self.out.glob("particles_*.vtu"):
            if f.name not in {e[1] for e in self.pvd.entries}:
                f.unlink()
        gauges = make_gauges(
            self.deck,
            self.d,
            self.out,
            resume_t=t_ck,
            next_t=meta["gauges"],
            initial=self.initial,
            walls=wall_lines(self.deck),
        )
        self._start_outflow(resume_t=t_ck, counts=meta.get("outflow"))
        self.rep.say(f"resuming at step {solver.step_no}, t = {t_ck:.6g} s, from {path}")
        return gauges

    def _removes(self, code):
        """Whether the deck removes fluid that fails check ``code`` (4: density band, 5: domain) instead of stopping."""
        checks = self.deck.checks
        return (checks.out_of_band if code == 4 else checks.out_of_domain) == "remove"

    def _start_outflow(self, resume_t=None, counts=None):
        if "remove" in (self.deck.checks.out_of_domain, self.deck.checks.out_of_band):
            self.outflow = self.health.outflow = Outflow(self.out / REMOVED, resume_t, counts)

    def _on_signal(self, signum, frame):
        self.stop_signal = signum

    # --- the loop -----------------------------------------------------------------------------
    def run(self):
        deck, d, rep = self.deck, self.d, self.rep
        self.t_start = time.perf_counter()
        for stale in self.out.glob(".*.tmp"):  # left by a process killed mid-write
            stale.unlink()
        text = resolved_text(self.scene)
        rep.say(
            f"{deck.name}: {d.n_particles:,} particles ({d.n_fluid:,} fluid), h = {d.h:.4g} m, "
            f"c0 = {d.c0:.4g} m/s, first dt ~ {d.dt0:.3g} s"
        )
        for w in self.scene.warnings:
            rep.warn(w)
        rep.say("preparing numba kernels (compiling on a first run, cached afterwards) ...")
        self.compile_s, compiled = warm_up(deck)
        rep.say(f"kernels {'compiled' if compiled else 'loaded from cache'} in {self.compile_s:.1f} s")
        layer, threads = _jit.threading_info()
        self.info = dict(base_info(deck, d, text, threads, layer), warnings=list(self.scene.warnings))
        # the state at t = 0, before the solver sorts it or a checkpoint overwrites it: mass gauges measure from it
        self.initial = SimpleNamespace(
            **{k: getattr(self.scene.state, k).copy() for k in ("x", "y", "kind", "m", "rho", "id")}
        )
        solver = Solver(self.scene)
        self.health = Health(self.scene)
        gauges = self._start_resumed(solver) if self.resume else self._start_fresh(solver)
        atomic.write_text(self.out / "resolved.toml", text)
        self.first_step = solver.step_no
        self.resumed_at = solver.step_no if self.resume else None
        self._info(solver, "running")
        old = {sig: signal.signal(sig, self._on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
        try:
            return self._loop(solver, gauges)
        finally:
            for sig, handler in old.items():
                signal.signal(sig, handler)
            for g in gauges:
                g.close()
            if self.outflow is not None:
                self.outflow.close()

    def _loop(self, solver, gauges):
        deck, d, rep = self.deck, self.d, self.rep
        t_end, every = deck.time.t_end, deck.output.every
        ck_every = deck.checkpoint.every_frames
        rep.start(t_end)
        xmin, xmax, ymin, ymax = d.domain
        lo, hi = (r * d.rho0 for r in deck.checks.rho_band)
        frames_since_ck = 0
        try:
            while solver.t < t_end - 1e-12 * t_end:
                if solver.step_no >= deck.time.max_steps:
                    raise StepLimit(solver.step_no, solver.t, deck.time.max_steps)
                t_n = solver.t
                t0 = time.perf_counter()
                dt = solver.step()
                self.step_wall += time.perf_counter() - t0
                s = solver.state
                code, i, value = first_bad(s.x, s.y, s.u, s.v, s.rho, s.kind, xmin, xmax, ymin, ymax, lo, hi)
                while code in (4, 5) and s.kind[i] == FLUID and self._removes(code):  # removed, not a stop
                    gone = out_of_band(s, lo, hi) if code == 4 else None
                    self.outflow.take(solver, self.health.through, gone, "density" if code == 4 else "domain")
                    s = solver.state
                    code, i, value = first_bad(s.x, s.y, s.u, s.v, s.rho, s.kind, xmin, xmax, ymin, ymax, lo, hi)
                if code:
                    detail = band_detail(code, lo, hi, d.domain)
                    if code == 5 and s.kind[i] == FLUID:
                        detail += '; checks.out_of_domain = "remove" would take such fluid out and go on'
                    if code == 4:
                        detail += band_advice(s, d, deck)
                    if code == 5 and s.kind[i] == FLUID and self.health.through(s.x[i], s.y[i]):
                        detail += (
                            f"; it went through a wall first ({max(self.health.leaked, default=0)} fluid "
                            "particles were through walls at the last health sample): a wall of more layers "
                            f"holds better than boundaries.layers = {deck.boundaries.layers}"
                        )
                    raise InstabilityError(
                        solver.step_no, solver.t, int(s.id[i]), QUANTITY[code], float(value), detail, t_last_good=t_n
                    )
                for g in gauges:
                    if g.due(solver.t):
                        g.write(solver.t, s)
                rep.step(solver.t, solver.step_no, (solver.step_no - self.first_step) / self.step_wall)
                last = solver.t >= t_end - 1e-12 * t_end
                if solver.t >= self.next_frame - 1e-12 or last:
                    sick = self.health.sample(solver)
                    if sick:
                        raise InstabilityError(
                            solver.step_no, solver.t, *sick[:3], sick[3] + sound_advice(solver.state, d, deck)
                        )
                    self._frame(solver)
                    while self.next_frame <= solver.t + 1e-12:
                        self.next_frame += every
                    self._past_times(solver.t)
                    mps = d.n_particles * (solver.step_no - self.first_step) / self.step_wall / 1e6
                    limiter = max(solver.limiter_counts, key=solver.limiter_counts.get)
                    rep.frame(
                        self.frames - 1 if deck.output.enabled else None, solver.t, solver.step_no, dt, limiter, mps
                    )
                    frames_since_ck += 1
                    if ck_every and frames_since_ck >= ck_every and not last:
                        self._checkpoint(solver, gauges)
                        frames_since_ck = 0
                    self._info(solver, "running")
                elif self.next_time < len(self.times) and solver.t >= self.times[self.next_time] - 1e-12:
                    self._frame(solver)  # a chosen time's frame, between the schedule's
                    self._past_times(solver.t)
                if self.stop_signal is not None:
                    raise Interrupted(self.stop_signal)
        except InstabilityError as exc:
            rep.stop()
            if exc.t_last_good is not None and not (self.frames and self.pvd.entries[-1][0] == exc.t_last_good):
                self._frame(solver, level_n=True, t=exc.t_last_good)  # (at step 1 that state is frame 0 already)
            elif exc.quantity in ("pressure noise", LEAK):
                self._frame(solver)  # the state that was judged, for a look in ParaView
            self._info(
                solver,
                "failed",
                reason=str(exc),
                failed_step=exc.step,
                failed_particle=exc.particle,
                failed_quantity=exc.quantity,
            )
            raise
        except (Interrupted, StepLimit) as exc:
            rep.stop()
            if self.frames == 0 or self.pvd.entries[-1][0] != solver.t:
                self._frame(solver)
            self._checkpoint(solver, gauges)
            self._info(solver, "interrupted" if isinstance(exc, Interrupted) else "step_limit", reason=str(exc))
            raise
        rep.stop()
        self._checkpoint(solver, gauges)
        info = self._info(solver, "done")
        h = info["health"]
        if h["class"] == "noisy":
            rep.warn(
                f"the run is noisy: mean pressure noise {h['pressure_noise_mean']:.3g} over checks.noisy = "
                f"{h['noisy_threshold']:g} (add viscosity or a density filter, or lower time.cfl)"
            )
        elif h["class"] == "leaking":
            rep.warn(
                f"fluid leaked through a wall: up to {h['leaked_max']} particles (add boundary layers "
                f"or lower time.cfl)"
            )
        if h.get("removed"):
            band = h.get("removed_out_of_band", 0)
            what = (
                f"were removed, {h['removed'] - band} on leaving the domain and {band} the density band"
                if band
                else "left the domain and were removed"
            )
            rep.warn(
                f"{h['removed']} fluid particles {what} ({h['removed_mass']:.4g} kg/m, "
                f"{h['removed_through_walls']} of them through a wall first; listed in {REMOVED})"
            )
        limits = ", ".join(f"{k} {v}" for k, v in solver.limiter_counts.items())
        rep.say(
            f"done: {solver.step_no} steps to t = {solver.t:.6g} s in {info['wall_s']:.1f} s "
            f"(stepping {self.step_wall:.1f} s, {info['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s, "
            f"compile {self.compile_s:.1f} s); dt limited by: {limits}; {self.frames} frames in {self.out}"
        )
        return info


def run(scene, out_dir, reporter, resume=False):
    return Run(scene, out_dir, reporter, resume=resume).run()
