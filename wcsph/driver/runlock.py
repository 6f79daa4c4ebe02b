"""One run per folder: an exclusive ``fcntl.flock`` on ``RUN_DIR/.wcsph.lock``, taken before compiling.

The lock lives as long as the process (the kernel drops it when the process ends, however it ends), so
a lock file left by a dead process is simply taken over; the file holds the holder's pid, for the
message a second run gets.  A run that ends removes the file (while holding the lock; a run that opened
it meanwhile finds it gone and opens it anew).  A second ``wcsph run``, sweep point or ``--resume`` into the same folder
exits 2 at once, before it writes or deletes anything there.
"""

import fcntl
import os
import time
from pathlib import Path

from wcsph.errors import DeckError

NAME = ".wcsph.lock"
_HELD = {}  # folder -> fd: held until the process exits


def _holder(fd):
    try:
        os.lseek(fd, 0, os.SEEK_SET)
        text = os.read(fd, 64).decode("ascii", "replace").strip()
        return int(text.split()[0]) if text else None
    except (OSError, ValueError, IndexError):
        return None


def acquire(folder, option="--out"):
    """Lock ``folder`` for this process; a DeckError naming ``option`` and the holder's pid if another has it.
    Returns the pid a stale lock file named (a process that died holding it), or None."""
    folder = Path(folder)
    key = str(folder.resolve())
    if key in _HELD:
        return None
    path = folder / NAME
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            pid = _holder(fd)
            for _ in range(40):  # the holder writes its pid just after it takes the lock: give it that moment
                if pid is not None:
                    break
                time.sleep(0.025)
                pid = _holder(fd)
            os.close(fd)
            who = f"pid {pid}" if pid else "another process"
            raise DeckError(
                (
                    option,
                    str(folder),
                    f"another wcsph run ({who}) is writing into this folder (it "
                    f"holds {path}); wait for it to end, or choose another folder",
                )
            ) from None
        try:
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # the holder ended and removed the file between our open and our lock: open it anew
    stale = _holder(fd)
    os.ftruncate(fd, 0)
    os.lseek(fd, 0, os.SEEK_SET)
    os.write(fd, f"{os.getpid()}\n".encode("ascii"))
    _HELD[key] = fd
    return stale if stale != os.getpid() else None


def release(folder):
    """Remove the lock file and drop the lock on ``folder`` (a process that ends without it, killed, leaves the
    file unlocked: the next run takes it over)."""
    fd = _HELD.pop(str(Path(folder).resolve()), None)
    if fd is not None:
        try:
            os.unlink(Path(folder) / NAME)  # while still holding it: a run that opened it meanwhile retries
        except OSError:
            pass
        os.close(fd)
