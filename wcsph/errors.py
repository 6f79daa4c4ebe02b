"""Errors the CLI turns into exit codes and one-line messages (never tracebacks)."""


class DeckError(Exception):
    """A deck is invalid.  Exit code 2.  ``problems`` is a list of (key path, value, what is allowed)."""

    exit_code = 2

    def __init__(self, problems):
        if isinstance(problems, tuple):
            problems = [problems]
        self.problems = list(problems)
        super().__init__(self.render())

    def render(self):
        lines = []
        for path, value, allowed in self.problems:
            shown = "(missing)" if value is _MISSING else str(value).lower() if isinstance(value, bool) else repr(value)
            if isinstance(shown, str) and len(shown) > 80:
                shown = shown[:77] + "..."
            lines.append(f"{path or '<deck>'} = {shown}: {allowed}")
        return "\n".join(lines)


class _Missing:
    def __repr__(self):
        return "(missing)"


_MISSING = _Missing()
MISSING = _MISSING


class InstabilityError(Exception):
    """The run became unstable; exit code 3.  The driver has written the last good frame."""

    exit_code = 3

    def __init__(self, step, time, particle, quantity, value, detail="", t_last_good=None):
        self.step, self.time, self.particle, self.quantity, self.value = step, time, particle, quantity, value
        self.t_last_good = t_last_good
        msg = f"unstable at step {step}, t = {time:.6g} s: particle {particle}, {quantity} = {value!r}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class Interrupted(Exception):
    """SIGINT / SIGTERM: the step was finished, a frame and a checkpoint written.  Exit code 4."""

    exit_code = 4

    def __init__(self, signum):
        import signal

        self.signum = signum
        name = signal.Signals(signum).name
        super().__init__(f"stopped by {name} after finishing the step; checkpoint written, continue with --resume")


class StepLimit(Exception):
    """``time.max_steps`` was reached before ``time.t_end``: a frame and a checkpoint written.  Exit code 6."""

    exit_code = 6

    def __init__(self, step, time, max_steps):
        self.step, self.time = step, time
        super().__init__(
            f"time.max_steps = {max_steps} reached at step {step}, t = {time:.6g} s, before time.t_end; "
            f"checkpoint written, continue with --resume and a larger --set time.max_steps=..."
        )


class ScoreError(Exception):
    """A run's data cannot be scored (too short, failed early).  Exit code 1, one line, no traceback."""

    exit_code = 1
