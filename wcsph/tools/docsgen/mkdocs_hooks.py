"""MkDocs hook: expand the numbers a page quotes from the committed data (``wcsph.tools.docsgen.numbers``).

``mkdocs.yml`` names this file under ``hooks``.

A placeholder that does not resolve raises, so ``mkdocs build --strict`` fails instead of printing a stale or
missing number.
"""

from wcsph.tools.docsgen.numbers import expand


def on_page_markdown(markdown, page, config, files):
    try:
        return expand(markdown)
    except LookupError as e:
        raise SystemExit(f"{page.file.src_path}: {e}") from e
