"""The docs are generated from the code and the committed data, and say what the data says.

The deck reference against ``wcsph schema``, the CLI reference against click, the README's headline table and
the validation report against their JSON, every number placeholder resolvable, no hand-typed percentage in the
pages a user reads, and the site itself built with ``mkdocs build --strict``.
"""

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from wcsph.cli import main as cli
from wcsph.tools.docsgen import cliref, deckref, headline, numbers

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _schema_paths(sch):
    """Every key path of the deck schema, walked here independently of the generator."""
    defs = sch["$defs"]

    def deref(n):
        return defs[n["$ref"].rsplit("/", 1)[-1]] if "$ref" in n else n

    def objects(n):
        n = deref(n)
        if "anyOf" in n or "oneOf" in n:
            return [o for x in n.get("anyOf", []) + n.get("oneOf", []) for o in objects(x)]
        return [n] if n.get("type") == "object" and "properties" in n else []

    out = set()

    def walk(node, prefix):
        for key, prop in node["properties"].items():
            path = f"{prefix}{key}"
            out.add(path)
            subs = objects(prop)
            if not subs and prop.get("type") == "array" and isinstance(prop.get("items"), dict):
                subs = objects(prop["items"])
                path += "[]"
            for sub in subs:
                walk(sub, path + ".")

    walk(sch, "")
    return out


def _page_keys(text):
    return set(re.findall(r"^\| \[?`([\w.\[\]]+)`", text, re.M))


@pytest.fixture(scope="module")
def cli_schema():
    res = CliRunner().invoke(cli, ["schema"])
    assert res.exit_code == 0, res.output
    return json.loads(res.output)


def test_deck_reference_lists_every_key_of_wcsph_schema(cli_schema):
    keys = _schema_paths(cli_schema)
    page = _page_keys(deckref.render(cli_schema))
    assert {
        "particles.dx",
        "physics.viscosity.nu0",
        "gauges[].surface",
        "boundaries.walls[].points",
        "time.max_steps",
        "time.dt_floor",
        "output.enabled",
        "checkpoint.every_frames",
        "reference.kind",
        "gauges[].level",
        "description",
        "domain.periodic_x",
    } <= keys
    assert keys - page == set(), f"keys missing from the reference: {sorted(keys - page)}"
    assert page - keys == set(), f"keys in the reference that the schema lacks: {sorted(page - keys)}"


def test_generator_reads_the_model_that_the_cli_prints(cli_schema):
    assert deckref.schema() == cli_schema


def test_every_default_and_bound_of_the_schema_is_on_its_row(cli_schema):
    rows = {}
    for _path, _kind, _, table in deckref.sections(cli_schema):
        for full, _typ, default, bounds, _, _ in table:
            rows.setdefault(full, []).append((default, bounds))
    checked = 0
    for d in cli_schema["$defs"].values():
        for key, prop in d.get("properties", {}).items():
            for bound, val in prop.items():
                if bound in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
                    assert any(str(val) in b for _, b in sum(rows.values(), [])), (key, bound, val)
                    checked += 1
            if isinstance(prop.get("default"), (int, float)) and not isinstance(prop["default"], bool):
                assert any(json.dumps(prop["default"]) in dflt for dflt, _ in sum(rows.values(), [])), key
                checked += 1
    assert checked > 50


def test_a_key_added_to_the_schema_shows_up(cli_schema):
    sch = json.loads(json.dumps(cli_schema))
    sch["$defs"]["Time"]["properties"]["new_knob"] = {
        "type": "number",
        "default": 0.25,
        "minimum": 0.125,
        "description": "a knob added for this test",
    }
    page = deckref.render(sch)
    row = next(line for line in page.splitlines() if "`time.new_knob`" in line)
    assert "0.25" in row and ">= 0.125" in row and "a knob added for this test" in row


def test_cli_reference_lists_every_command_and_option():
    page = cliref.render()
    cmds = cliref.commands()
    assert {"run", "check", "schema", "render", "compare", "sweep"} <= set(cmds)
    for name, opts in cmds.items():
        assert f"## `wcsph {name}`" in page
        section = page.split(f"## `wcsph {name}`")[1].split("\n## ")[0]
        for o in opts:
            assert f"`{o}`" in section, (name, o)
    codes = {c for c, _ in cliref.exit_codes()}
    assert {1, 2, 3, 4, 5, 6} <= codes and all(f"| {c} |" in page for c in codes)


def test_headline_table_follows_the_json(tmp_path, monkeypatch):
    val = tmp_path / "validation"
    shutil.copytree(DOCS / "validation", val)
    first = headline.table()
    res = json.loads((val / "pareto_dam_break.json").read_text())
    assert f"{res['cheapest_meeting_requirement']['errors']['m_rms']:.1%}".replace("%", " %") in first
    res["cheapest_meeting_requirement"]["errors"]["m_rms"] = 0.0777
    (val / "pareto_dam_break.json").write_text(json.dumps(res))
    monkeypatch.setattr(headline, "VAL", val)
    changed = headline.table()
    assert "7.8 % as run" in changed and changed != first
    assert len(headline.rows()) == 5


def test_readme_carries_the_headline_table_of_the_committed_json():
    text = (ROOT / "README.md").read_text()
    block = headline.current_readme_block(text)
    assert block is not None, "README.md lost its headline-table markers"
    assert block == headline.readme_block(), "README's table is stale: run python -m wcsph.tools.docsgen"


def test_readme_is_short():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 160


def test_validation_report_is_what_its_json_gives():
    from wcsph.tools.validation import report

    assert (DOCS / "validation.md").read_text() == report.render(), "run python -m wcsph.tools.validation.report"


def _hand_pages():
    generated = {
        "reference/deck.md",
        "reference/cli.md",
        "reference/layout.md",
        "performance.md",
        "changelog.md",
        "validation.md",
    }
    record = {"findings.md", "notes.md", "waves.md"}  # dated records of experiments, not user-facing numbers
    return [
        p
        for p in DOCS.rglob("*.md")
        if str(p.relative_to(DOCS)) not in generated | record
        and not str(p.relative_to(DOCS)).startswith(("validation/", "performance/"))
    ]


def test_every_number_placeholder_resolves():
    found = 0
    for page in _hand_pages():
        text = page.read_text()
        for token in numbers.placeholders(text):
            found += 1
            numbers.expand("{{ " + token + " }}")
        assert "{{" not in numbers.expand(text), page
    assert found >= 5


def test_a_placeholder_to_a_missing_value_fails():
    with pytest.raises(LookupError):
        numbers.expand("{{ n:validation/pareto_dam_break.json:no.such.key:.1% }}")
    n = json.loads((DOCS / "validation" / "dam_break.json").read_text())["50"]["n_particles"]
    assert numbers.expand("{{ n:validation/dam_break.json:50.n_particles:, }}") == f"{n:,}"


_QUOTED = re.compile(r"\d+(?:\.\d+)?\s?%|\d+(?:\.\d+)?\s?M particle-steps")


def _prose(text):
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    text = re.sub(r"`[^`\n]*`", "", text)
    return numbers.PLACEHOLDER.sub("", text)


#: pages whose percentages are limits the code enforces (70 % of the free memory), not measurements
LIMITS = {"howto/check.md"}


def test_user_pages_quote_measured_numbers_only_from_the_data():
    offenders = []
    pages = [p for p in _hand_pages() if str(p.relative_to(DOCS)) not in LIMITS]
    for page in pages + [ROOT / "README.md"]:
        text = page.read_text()
        if page.name == "README.md":
            text = text.replace(headline.current_readme_block(text) or "", "")
        offenders += [f"{page.relative_to(ROOT)}: {m}" for m in _QUOTED.findall(_prose(text))]
    assert offenders == [], "hand-typed numbers (quote them with {{ n:FILE:PATH:FMT }}):\n" + "\n".join(offenders)


def test_every_nav_page_exists_or_is_generated():
    nav = re.findall(r":\s+([\w/.-]+\.md)\s*$", (ROOT / "mkdocs.yml").read_text(), re.M)
    generated = {"reference/deck.md", "reference/cli.md", "reference/layout.md", "performance.md", "changelog.md"}
    assert len(nav) > 20
    missing = [p for p in nav if p not in generated and not (DOCS / p).exists()]
    assert missing == []


@pytest.mark.slow
def test_site_builds_strictly(tmp_path):
    """The whole site, generated pages included, in a scratch copy (the tree's own files are left alone)."""
    pytest.importorskip("mkdocs")
    pytest.importorskip("material")
    shutil.copytree(DOCS, tmp_path / "docs")
    shutil.copy(ROOT / "mkdocs.yml", tmp_path)
    (tmp_path / "wcsph").symlink_to(ROOT / "wcsph")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1", PYTHONPATH=str(ROOT))
    gen = subprocess.run(
        [sys.executable, "-m", "wcsph.tools.docsgen", "--docs", str(tmp_path / "docs")],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
    )
    assert gen.returncode == 0, gen.stdout + gen.stderr
    res = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", "site"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
    )
    assert res.returncode == 0, res.stderr[-3000:]
    site = tmp_path / "site"
    assert (site / "reference" / "deck" / "index.html").exists()
    html = (site / "index.html").read_text()
    assert "{{" not in html and "surge front RMS" in html


def test_the_deck_walk_through_holds_the_decks_own_values():
    """The guide's annotated listing of the default deck is the deck: same tables, same values."""
    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib

    page = (DOCS / "guide" / "decks.md").read_text()
    listing = tomllib.loads(re.search(r"```toml\n(.*?)```", page, re.S).group(1))
    deck = tomllib.loads((ROOT / "decks" / "dam_break_martin_moyce.toml").read_text())

    def same(a, b, path=""):
        if isinstance(b, dict):
            assert isinstance(a, dict) and set(b) <= set(a) | {"variants"}, (path, set(b) - set(a))
            for k, v in b.items():
                if k in a:
                    same(a[k], v, f"{path}.{k}")
        elif isinstance(b, list) and b and isinstance(b[0], dict):
            assert len(a) == len(b), path
            for x, y in zip(a, b):
                same(x, y, path)
        else:
            assert a == b, (path, a, b)

    same(listing, deck)


def test_the_readmes_commands_are_commands_of_wcsph():
    """Each `wcsph ...` line of the README parses with the click command line (commands and options exist)."""
    import shlex

    text = (ROOT / "README.md").read_text()
    lines = [
        ln.split(" #")[0].strip() for block in re.findall(r"```sh\n(.*?)```", text, re.S) for ln in block.splitlines()
    ]
    calls = [shlex.split(ln)[1:] for ln in lines if ln.startswith(("wcsph ", ".venv/bin/wcsph "))]
    assert len(calls) >= 5
    for args in calls:
        if "--help" in args:
            continue
        ctx = cli.make_context("wcsph", list(args))
        cmd = cli.get_command(ctx, args[0])
        assert cmd is not None, args
        cmd.make_context(args[0], list(args[1:]))
    assert "source .venv/bin/activate" in text and ".venv/bin/wcsph" in text


def test_make_run_installs_the_wcsph_that_the_readme_names():
    make = (ROOT / "Makefile").read_text()
    assert re.search(r"^run: \$\(CORE\)\n\t\$\(WCSPH\) run", make, re.M)
    assert "WCSPH  := $(VENV)/bin/wcsph" in make and "VENV   ?= .venv" in make
    assert 'wcsph = "wcsph.cli:main"' in (ROOT / "pyproject.toml").read_text()


def test_performance_page_follows_its_json(tmp_path, monkeypatch):
    from wcsph.tools.docsgen import performance

    shutil.copytree(DOCS / "performance", tmp_path / "performance")
    bench = json.loads((tmp_path / "performance" / "bench.json").read_text())
    page = performance.render()
    assert f"{bench['sizes']['20k']['median'] / 1e6:.2f}" in page
    for size in ("20k", "80k"):
        bench["sizes"][size]["median"] = 5.456e6
    (tmp_path / "performance" / "bench.json").write_text(json.dumps(bench))
    monkeypatch.setattr(performance, "DATA", tmp_path / "performance")
    page = performance.render()
    assert "| 20k | 2 | 22,007 | 5.46 |" in page and "on 2 cores: met (5.46 and 5.46 M" in page
    bench["sizes"]["80k"]["median"] = 4.9e6
    (tmp_path / "performance" / "bench.json").write_text(json.dumps(bench))
    assert "on 2 cores: not met (5.46 and 4.90 M" in performance.render()


def test_the_deck_and_target_tables_come_from_the_files():
    decks = numbers.expand("{{ decks_table }}")
    names = sorted(p.name for p in (ROOT / "decks").glob("*.toml"))
    assert [ln.split("`")[1] for ln in decks.splitlines()[2:]] == [f"decks/{n}" for n in names]
    targets = numbers.expand("{{ make_targets }}")
    for t in ("run", "test", "docs", "lint", "validate", "validate-beach", "validate-beach-paper", "pareto"):
        assert f"| `make {t}` |" in targets
