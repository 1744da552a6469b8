"""The layout holds: imports go one way, no module reaches into another's private names, no giant modules."""

import ast
from pathlib import Path

import platform_suspension

ROOT = Path(platform_suspension.__file__).parent
#: Layers, lowest first: a module may import only its own layer or lower ones.
LAYERS = [
    {"errors", "_io", "_validate", "_compiled"},
    {"models", "excitation", "iso2631", "optimization"},
    {"simulation"},
    {"platforms", "identification"},
    {"study"},
    {"report"},
    {"cli"},
]
LEVEL = {name: i for i, group in enumerate(LAYERS) for name in group}


def _modules():
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT)
        yield path, rel, rel.parts[0].removesuffix(".py")


def _imports(path, rel):
    """(package-relative target top-level name, imported names) of every import in a module."""
    tree = ast.parse(path.read_text())
    pkg = list(rel.parts[:-1])
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg[: len(pkg) - node.level + 1]
                parts = base + (node.module.split(".") if node.module else [])
            elif node.module and node.module.startswith("platform_suspension"):
                parts = node.module.split(".")[1:]
            else:
                continue
            yield parts, [a.name for a in node.names]
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("platform_suspension."):
                    yield a.name.split(".")[1:], []


def test_imports_go_down_the_layers_only():
    wrong = []
    for path, rel, top in _modules():
        if top not in LEVEL:
            continue
        for parts, _ in _imports(path, rel):
            if parts and parts[0] in LEVEL and LEVEL[parts[0]] > LEVEL[top]:
                wrong.append(f"{rel} imports {'.'.join(parts)}")
    assert not wrong, wrong


#: The package's shared infrastructure modules (atomic writes, validation of numbers and arrays, the
#: compiled functions' cache, names that load their module on first use).
SHARED = {"_io", "_validate", "_compiled", "_lazy"}


def test_no_module_imports_another_modules_private_names():
    wrong = []
    for path, rel, top in _modules():
        here = ".".join(rel.with_suffix("").parts)
        for parts, names in _imports(path, rel):
            target = ".".join(parts)
            if target in SHARED:
                continue
            private = ([n for n in names if n.startswith("_") and n not in SHARED]
                       + [p for p in parts if p.startswith("_") and p not in SHARED])
            if private and target != here:
                wrong.append(f"{rel}: {target} {private}")
    assert not wrong, wrong


def test_no_module_is_over_700_lines():
    long = [f"{rel}: {len(path.read_text().splitlines())}" for path, rel, top in _modules()
            if len(path.read_text().splitlines()) > 700]
    assert not long, long


def test_study_and_platforms_draw_and_print_nothing():
    for top in ("study", "platforms", "optimization"):
        for path in (ROOT / top).rglob("*.py"):
            text = path.read_text()
            assert "matplotlib" not in text and "import rich" not in text and "from rich" not in text, path
