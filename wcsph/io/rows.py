"""CSV files a run appends rows to as it goes (gauges, removed particles).

'#' lines, then a header row, then one row per sample or event whose first column is the time,
each flushed when written.  On resume a file keeps its rows up to the checkpoint's time (later
ones, written before a crash, would be duplicated) and is appended to.
"""

from wcsph.io import atomic

#: the run's list of the particles that left the domain (written by ``driver/outflow.py``)
REMOVED = "removed.csv"


def open_rows(path, comment, columns, units, resume_t=None, fill=None):
    """The open file to append rows to: ``path`` truncated to ``resume_t`` when resuming and present, else a
    new file with two '#' lines (``comment``, then each column's unit) and the ``columns`` header row.

    A file being resumed whose header is a prefix of ``columns`` (written before a version added columns)
    gets this version's header and units line, and its rows the values ``fill`` for the added columns;
    any other mismatch is refused rather than mixed."""
    units_line = "# units: " + ", ".join(f"{c} [{u}]" for c, u in zip(columns, units)) + "\n"
    header = ",".join(columns) + "\n"
    if resume_t is not None and path.exists():
        keep, added = [], ""
        for line in path.read_text(encoding="utf-8").splitlines(keepends=True):
            if not line.endswith("\n"):
                continue  # a partial last line, cut by a crash
            try:
                t = float(line.split(",", 1)[0])
            except ValueError:
                if not line.startswith("#") and line != header:  # the header row of another version
                    old = line.rstrip("\n").split(",")
                    if list(columns[: len(old)]) != old or fill is None or len(fill) != len(columns) - len(old):
                        from wcsph.errors import DeckError

                        raise DeckError(
                            (
                                "--resume",
                                str(path),
                                f"its columns {old} are not this version's "
                                f"{list(columns)}; move the file away to resume",
                            )
                        ) from None
                    added = "," + ",".join(fill)
                    line = header
                elif line.startswith("# units:"):
                    line = units_line
                keep.append(line)  # '#' lines and the header row
                continue
            if t <= resume_t * (1.0 + 1e-8) + 1e-12:  # rows carry 9 significant digits
                keep.append(line[:-1] + added + "\n")
        atomic.write_text(path, "".join(keep))
        return open(path, "a", encoding="utf-8")
    f = open(path, "w", encoding="utf-8")
    f.write(f"# {comment}\n" + units_line + header)
    f.flush()
    return f
