"""``docs/reference/cli.md``: every command and option of ``wcsph``, read from the click group itself."""

import re

import click

from wcsph.tools.docsgen import DOCS

OUT = DOCS / "reference" / "cli.md"


def _cell(text):
    """Text for a table cell: pipes, brackets (not links) and angle brackets (not HTML) escaped."""
    return " ".join(str(text).split()).replace("|", "\\|").replace("[", "\\[").replace("]", "\\]").replace("<", "&lt;")


def _param_row(p):
    if isinstance(p, click.Argument):
        return None
    names = ", ".join(f"`{o}`" for o in p.opts + p.secondary_opts)
    if p.is_flag:
        value = "flag"
    else:
        value = p.metavar or (
            ("one of " + ", ".join(f"`{c}`" for c in p.type.choices))
            if isinstance(p.type, click.Choice)
            else p.type.name.upper()
        )
        if p.nargs > 1:
            value = f"{value} (x{p.nargs})" if not p.metavar else value
        if p.multiple:
            value += ", repeatable"
    unset = getattr(click.core, "UNSET", None)
    default = p.default
    if isinstance(default, tuple):
        default = " ".join(map(str, default))
    default = "" if p.is_flag or p.multiple or default in (None, "", False) or default is unset else f"`{default}`"
    if p.required:
        default = "required"
    return f"| {names} | {_cell(value)} | {_cell(default)} | {_cell(p.help or '')} |"


def render():
    from wcsph.cli import main

    out = [
        "# Command-line reference",
        "",
        "Generated from the click commands in `wcsph/cli.py` by `python -m wcsph.tools.docsgen`; "
        "`wcsph COMMAND --help` "
        "prints the same. After `make run` the command is `.venv/bin/wcsph` (or `wcsph` once "
        "`source .venv/bin/activate` has run).",
        "",
        "## Exit codes",
        "",
        "Read from the command line's error handler (`wcsph/cli.py`, `_guard`) and the exceptions' docstrings "
        "(`wcsph/errors.py`). 0 is a run that finished. Set `WCSPH_DEBUG=1` to see a traceback instead of the "
        "one-line message.",
        "",
        "| code | when |",
        "|---|---|",
        *(f"| {code} | {_cell(what)} |" for code, what in exit_codes()),
        "",
    ]
    ctx = click.Context(main, info_name="wcsph")
    for name in main.list_commands(ctx):
        cmd = main.get_command(ctx, name)
        sub = click.Context(cmd, info_name=name, parent=ctx)
        out += [
            f"## `wcsph {name}`",
            "",
            "```",
            cmd.get_usage(sub).replace("Usage: ", ""),
            "```",
            "",
            (cmd.help or "").strip(),
            "",
        ]
        args = [p for p in cmd.params if isinstance(p, click.Argument)]
        if args:
            out += ["Arguments: " + ", ".join(f"`{(a.metavar or a.name).upper()}`" for a in args) + ".", ""]
        rows = [r for r in map(_param_row, cmd.params) if r]
        if rows:
            out += ["| option | value | default | description |", "|---|---|---|---|", *rows, ""]
    return "\n".join(out)


def exit_codes():
    """[(code, what)] from ``_guard`` in ``wcsph/cli.py``: each ``except`` clause and the code it exits with."""
    import ast
    import inspect

    import wcsph.cli
    import wcsph.errors

    tree = ast.parse(inspect.getsource(wcsph.cli._guard))
    out = []
    for handler in (n for n in ast.walk(tree) if isinstance(n, ast.ExceptHandler)):
        codes = [
            c.args[1].value
            for c in ast.walk(handler)
            if isinstance(c, ast.Call)
            and getattr(c.func, "id", None) == "_fail"
            and isinstance(c.args[1], ast.Constant)
        ]
        codes += [
            c.args[0].value
            for c in ast.walk(handler)
            if isinstance(c, ast.Call)
            and getattr(c.func, "attr", None) == "exit"
            and c.args
            and isinstance(c.args[0], ast.Constant)
        ]
        if not codes or handler.type is None:
            continue
        name = ast.unparse(handler.type)
        cls = getattr(wcsph.errors, name, None)
        doc = re.split(r"(?<=[\w)])\.\s", " ".join((cls.__doc__ or "").split()))[0] if cls is not None else ""
        doc = re.sub(r"[;,]?\s*[Ee]xit code \d+\.?", "", doc).strip()
        what = {
            "KeyboardInterrupt": "Ctrl-C before the run could stop cleanly",
            "BrokenPipeError": "stdout closed by a pager or `head`",
            "OSError": "a file could not be written (disk full, no permission); a run's last checkpoint is intact",
            "Exception": "anything else, with a one-line message",
        }.get(name, doc)
        out.append((codes[0], f"{what} (`{name}`)"))
    return sorted(out)


def commands():
    """{command name: [option names]} of the click group, for the test that compares it with the page."""
    from wcsph.cli import main

    ctx = click.Context(main, info_name="wcsph")
    return {
        n: [o for p in main.get_command(ctx, n).params if not isinstance(p, click.Argument) for o in p.opts]
        for n in main.list_commands(ctx)
    }


def write(path=OUT):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render())
    return path
