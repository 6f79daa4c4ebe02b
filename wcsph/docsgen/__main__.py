"""``python -m wcsph.docsgen``: write every generated page (``make docs`` runs this before ``mkdocs build``).

``--check`` writes nothing and exits 1 when the README's headline table or ``docs/validation.md`` is not what the
committed JSON gives (the two generated texts that are committed; the others are build outputs, git-ignored).
"""
import sys

from wcsph.docsgen import DOCS, ROOT, cliref, deckref, headline, layout, performance


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    from wcsph.validation import report

    if "--check" in argv:
        stale = []
        text = (ROOT / "README.md").read_text()
        if headline.current_readme_block(text) != headline.readme_block():
            stale.append("README.md's headline table")
        if (DOCS / "validation.md").read_text() != report.render():
            stale.append("docs/validation.md")
        for s in stale:
            print(f"stale: {s} (run python -m wcsph.docsgen)")
        return 1 if stale else 0
    for path in (deckref.write(), cliref.write(), layout.write(), performance.write()):
        print(f"wrote {path.relative_to(ROOT)}")
    report.main()
    # the changelog lives at the repository's root; its links to docs/... are relative to docs/ on the site
    (DOCS / "changelog.md").write_text((ROOT / "CHANGELOG.md").read_text().replace("](docs/", "]("))
    if headline.update_readme():
        print("wrote README.md's headline table")
    else:
        print("README.md has no headline-table markers: left alone")
    return 0


if __name__ == "__main__":
    sys.exit(main())
