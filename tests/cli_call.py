"""The command line called in this process, for the tests about what a command prints, writes and exits with
(not about the process: thread counts, signals, kill -9, a cold cache and two runs at once stay subprocesses).

``wcsph(*args)`` runs ``wcsph ARGS`` through click's ``CliRunner`` and answers as ``subprocess.run`` does
(``returncode``, ``stdout``, ``stderr``), so a test reads the same either way. It saves a Python start, the
imports and the load of every kernel from numba's cache per call (a second or two each, ~100 calls). What a
user's terminal would show is kept: a traceback that escaped the command's guard and the warnings Python shows
by default are written to ``stderr`` as the interpreter would.
"""

import os
import traceback
import warnings
from contextlib import contextmanager
from pathlib import Path
from types import SimpleNamespace

from click.testing import CliRunner

from wcsph.cli import main


@contextmanager
def _cwd(path):
    if path is None:
        yield
        return
    before = Path.cwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(before)


def wcsph(*args, cwd=None, env=None):
    """``wcsph ARGS`` in this process: (returncode, stdout, stderr) as ``subprocess.run(..., text=True)``."""
    with _cwd(cwd), warnings.catch_warnings(record=True) as caught:
        warnings.resetwarnings()  # the interpreter's default filters, not pytest's
        warnings.simplefilter("default")
        for category in (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning):
            warnings.filterwarnings("ignore", category=category)
        res = CliRunner().invoke(main, [str(a) for a in args], env=env)
    err = res.stderr
    err += "".join(warnings.formatwarning(w.message, w.category, w.filename, w.lineno) for w in caught)
    if res.exception is not None and not isinstance(res.exception, SystemExit):
        err += "Traceback (most recent call last):\n" + "".join(traceback.format_tb(res.exc_info[2]))
        err += f"{type(res.exception).__name__}: {res.exception}\n"
    return SimpleNamespace(returncode=res.exit_code, stdout=res.stdout, stderr=err, args=args)
