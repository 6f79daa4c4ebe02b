"""The package's layers, deck -> scene -> engine -> driver -> I/O, as import rules.

Every ``import`` in every module (function-level ones too) is read with ``ast``; a module may import only
from its own layer and the layers this table allows.  ``wcsph`` itself (the version, the jit policy) and
``wcsph.errors`` are below every layer.
"""

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[1] / "wcsph"
BASE = {"wcsph", "wcsph.errors"}
#: layer -> the layers it may import from (besides itself and BASE)
ALLOWED = {
    "io": set(),
    "engine": set(),
    "deck": set(),
    "scene": {"deck", "engine", "io"},
    "driver": {"deck", "scene", "engine", "io"},
    "tools": {"deck", "scene", "engine", "driver", "io", "cli"},
    "cli": {"deck", "scene", "engine", "driver", "io", "tools"},
}


def _layer(module):
    """'wcsph.engine.physics.sps' -> 'engine'; 'wcsph.cli' -> 'cli'; base modules -> None."""
    if module in BASE or not module.startswith("wcsph."):
        return None
    return module.split(".")[1]


def _module_name(path):
    rel = path.relative_to(PKG.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path):
    tree = ast.parse(path.read_text(), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == "wcsph":  # from wcsph import x: x is a module of the package or a base name
                for alias in node.names:
                    yield (
                        node.lineno,
                        f"wcsph.{alias.name}"
                        if (PKG / alias.name).exists() or (PKG / f"{alias.name}.py").exists()
                        else "wcsph",
                    )
            else:
                yield node.lineno, node.module


MODULES = sorted(p for p in PKG.rglob("*.py") if "__pycache__" not in p.parts)


def test_every_module_is_in_a_layer():
    flat = [p.name for p in PKG.glob("*.py") if p.name not in ("__init__.py", "errors.py", "cli.py")]
    assert flat == [], f"modules outside the layers' folders: {flat}"
    assert set(ALLOWED) - {"cli"} <= {p.name for p in PKG.iterdir() if p.is_dir()}


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PKG)))
def test_imports_follow_the_layers(path):
    here = _layer(_module_name(path))
    if here is None:
        return
    bad = []
    for line, target in _imports(path):
        there = _layer(target)
        if there is not None and there != here and there not in ALLOWED[here]:
            bad.append(f"line {line}: {target} ({there})")
    assert not bad, f"{here} may import only from {sorted(ALLOWED[here]) or 'itself'}: " + "; ".join(bad)


def test_the_rule_catches_an_upward_import(tmp_path):
    """The checker itself: an engine module importing the scene is refused."""
    fake = PKG / "engine" / "physics" / "sps.py"
    here = _layer(_module_name(fake))
    src = tmp_path / "x.py"
    src.write_text("def f():\n    from wcsph.scene.build import build\n")
    found = [_layer(t) for _, t in _imports(src)]
    assert here == "engine" and found == ["scene"] and "scene" not in ALLOWED[here]
