"""``python -m wcsph.tools.docsgen``: write every generated page (``make docs`` runs this before ``mkdocs build``).

``--readme`` only renders the README's table (``make validate`` and its siblings run it after the report).
``--docs DIR`` writes the pages into another copy of ``docs/`` and leaves the README alone (the test that
builds the site does so in a scratch folder). ``--check`` writes nothing and exits 1 when the README's
headline table or ``docs/validation.md`` is not what the committed JSON gives (the two generated texts that
are committed; the others are build outputs, git-ignored).
"""

import argparse
import sys
from pathlib import Path

from wcsph.tools.docsgen import DOCS, ROOT, cliref, deckref, headline, layout, performance


def check():
    from wcsph.tools.validation import report

    stale = []
    if headline.current_readme_block((ROOT / "README.md").read_text()) != headline.readme_block():
        stale.append("README.md's headline table")
    if (DOCS / "validation.md").read_text() != report.render():
        stale.append("docs/validation.md")
    for s in stale:
        print(f"stale: {s} (run python -m wcsph.tools.docsgen)")
    return 1 if stale else 0


def write(docs=DOCS):
    from wcsph.tools.validation import report

    ref = docs / "reference"
    for path in (
        deckref.write(ref / "deck.md"),
        cliref.write(ref / "cli.md"),
        layout.write(ref / "layout.md"),
        performance.write(docs / "performance.md"),
    ):
        print(f"wrote {path}")
    report.main(docs / "validation.md")
    # the changelog lives at the repository's root; its links to docs/... are relative to docs/ on the site
    (docs / "changelog.md").write_text((ROOT / "CHANGELOG.md").read_text().replace("](docs/", "]("))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m wcsph.tools.docsgen", description=__doc__.splitlines()[0])
    ap.add_argument("--docs", type=Path, default=None, help="write into this copy of docs/ (README left alone)")
    ap.add_argument("--check", action="store_true", help="only say whether the committed generated texts are current")
    ap.add_argument("--readme", action="store_true", help="only render the README's headline table (make validate)")
    args = ap.parse_args(argv)
    if args.check:
        return check()
    if args.readme:
        print("wrote README.md's headline table" if headline.update_readme() else "README.md has no markers")
        return 0
    write(args.docs or DOCS)
    if args.docs is None:
        print(
            "wrote README.md's headline table"
            if headline.update_readme()
            else "README.md has no headline-table markers: left alone"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
