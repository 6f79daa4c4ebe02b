"""What the user sees while a run goes.

On a terminal: a rich progress bar with simulated time, steps/s and ETA.  In a
batch script (no TTY): one plain line per frame.  ``--quiet``: nothing but
errors (no warnings either: run.json lists the deck's).  All of it goes to stderr, so stdout stays clean for scripts.
"""

import sys
import time

from rich.console import Console
from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn


class Reporter:
    def __init__(self, mode="auto", stream=None):
        self.stream = stream or sys.stderr
        if mode == "auto":
            mode = "bar" if self.stream.isatty() else "plain"
        self.mode = mode
        self.console = Console(file=self.stream, highlight=False, soft_wrap=True)
        self._progress = None
        self._task = None
        self._t0 = None
        self._last = 0.0

    def say(self, text):
        if self.mode != "quiet":
            if self._progress is not None:
                self._progress.console.print(text, markup=False)
            else:
                print(text, file=self.stream, flush=True)

    def warn(self, text):
        """A warning (not in --quiet, which prints nothing but errors; run.json keeps the deck's warnings)."""
        if self.mode != "quiet":
            print(f"warning: {text}", file=self.stream, flush=True)

    def start(self, t_end):
        self._t0 = time.perf_counter()
        if self.mode == "bar":
            self._progress = Progress(
                TextColumn("t = {task.fields[t]:.4f} / {task.total:.4f} s"),
                BarColumn(),
                TextColumn("step {task.fields[step]}  {task.fields[rate]:.0f} steps/s"),
                TimeRemainingColumn(),
                console=self.console,
                transient=False,
            )
            self._progress.start()
            self._task = self._progress.add_task("run", total=t_end, t=0.0, step=0, rate=0.0)

    def step(self, t, step, steps_per_s):
        if self._progress is not None:
            self._t = (t, step, steps_per_s)
            now = time.perf_counter()
            if now - self._last > 0.1:
                self._last = now
                self._progress.update(self._task, completed=t, t=t, step=step, rate=steps_per_s)

    def frame(self, index, t, step, dt, limiter, mps):
        if self.mode == "plain":
            label = f"frame {index:5d}" if index is not None else "t" + " " * 10
            print(
                f"{label}  t = {t:.6f} s  step {step:8d}  dt = {dt:.3e} s ({limiter})  {mps:.2f} M particle-steps/s",
                file=self.stream,
                flush=True,
            )

    def stop(self):
        if self._progress is not None:
            if getattr(self, "_t", None):
                t, step, rate = self._t
                self._progress.update(self._task, completed=t, t=t, step=step, rate=rate)
            self._progress.stop()
            self._progress = None
