"""The architecture as a test: every import inside the package (at module level or inside
a function, where the heavy layers are imported lazily) runs down the floors of
``docs/architecture.md``, never up and never sideways to a peer on the same floor, so
there are no import circles; click lives in the command line only."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "undulate"

#: The floors, bottom first. A layer may import the layers of lower floors (and itself).
FLOORS = (
    ("_version", "_kernel_signatures", "_threads", "_gait_bounds"),
    ("__init__", "errors", "summary"),
    ("geometry", "theory"),
    ("media",),
    ("bodies", "bodies3d"),
    ("gaits",),
    ("solver",),
    ("geometric", "dissipation", "kinematics"),
    ("io",),
    ("estimate", "neuromech", "hydro"),
    ("flagella",),
    ("inertial", "motility", "elastic"),
    ("analysis", "classic"),
    ("viz",),
    ("figures",),
    ("report",),
    ("kernels",),
    ("tasks",),
    ("sweep",),
    ("cli",),
    ("__main__",),
)
FLOOR = {layer: level for level, layers in enumerate(FLOORS) for layer in layers}


def _module_name(path: Path) -> tuple[str, str]:
    """(module, its package) of a file, e.g. ('undulate.hydro.swim', 'undulate.hydro')."""
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    if parts[-1] == "__init__":
        return ".".join(parts[:-1]), ".".join(parts[:-1])
    return ".".join(parts), ".".join(parts[:-1])


def _imports(path: Path):
    """(line, imported module) of every import of ``undulate`` modules in ``path``."""
    _, package = _module_name(path)
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                base = node.module or ""
            else:
                parts = package.split(".")
                parts = parts[: len(parts) - (node.level - 1)]
                base = ".".join(parts + ([node.module] if node.module else []))
            if node.module is None:  # from .. import a, b: each name may be a module
                for alias in node.names:
                    yield node.lineno, f"{base}.{alias.name}"
            else:
                yield node.lineno, base


def _layer(module: str) -> str:
    parts = module.split(".")
    layer = parts[1] if len(parts) > 1 else "__init__"
    return "__init__" if layer == "__version__" else layer


FILES = sorted(PACKAGE.rglob("*.py"))


def test_every_layer_has_a_floor():
    layers = {_layer(_module_name(f)[0]) for f in FILES}
    assert layers - set(FLOOR) == set(), "add the new layer to FLOORS and docs/architecture.md"


#: Known upward imports, each a debt with its reason (nothing else may be added here).
#: None today: the optimiser's core, once in the ``optimize`` task, is the library's
#: ``solver.gait_optimization`` (issue 24), which the optimal-gaits figure calls.
KNOWN_DEBTS: dict[str, set] = {}


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_run_down_the_floors(path):
    own = _layer(_module_name(path)[0])
    allowed = KNOWN_DEBTS.get(str(path.relative_to(PACKAGE)), set())
    wrong = [
        f"line {line}: {own} (floor {FLOOR[own]}) imports {target} (floor {FLOOR[_layer(target)]})"
        for line, target in _imports(path)
        if target.startswith("undulate")
        and _layer(target) != own
        and _layer(target) not in allowed
        and FLOOR.get(_layer(target), 99) >= FLOOR[own]
    ]
    assert wrong == []


def test_known_debts_are_still_owed():
    """Every entry of KNOWN_DEBTS is still needed: a debt paid is removed from the list."""
    for name, layers in KNOWN_DEBTS.items():
        targets = {_layer(t) for _, t in _imports(PACKAGE / name) if t.startswith("undulate")}
        assert layers <= targets, f"{name} no longer imports {layers - targets}: remove it"


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_click_lives_in_the_command_line_only(path):
    if _layer(_module_name(path)[0]) == "cli":
        return
    clicks = [line for line, target in _imports(path) if target.split(".")[0] == "click"]
    assert clicks == [], f"{path.name} imports click on line(s) {clicks}"


def test_the_floors_are_the_documented_ones():
    """docs/architecture.md's layer table lists the layers in the order of FLOORS."""
    text = (PACKAGE.parents[1] / "docs" / "architecture.md").read_text(encoding="utf-8")
    rows = [line for line in text.splitlines() if line.startswith("| `")]
    documented = []
    for row in rows:
        cell = row.split("|")[1]
        documented += [name.strip("` ") for name in cell.split(",")]
    order = [layer for layers in FLOORS for layer in layers if not layer.startswith("__")]
    assert [name for name in documented if name in FLOOR] == order
