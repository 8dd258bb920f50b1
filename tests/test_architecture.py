"""The package's shape: no import cycles, no import from a higher layer, no reads of another
module's private attributes (the properties the layering of docs/architecture.md promises)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "hsrwalk"
#: Sub-packages and top-level modules, lowest first; a module imports only its own layer or lower.
#: A dotted name (``robot.kinematics``) places a sub-package or module apart from its package.
LAYERS: list[set[str]] = [
    {"hsrwalk", "errors", "scalar", "io", "paper", "jit_cache", "progress", "plotting"},
    {"spec"},
    {"gait", "cpg", "robot", "robot.kinematics", "robot.sides", "geometry", "stats", "optim"},
    {"robot.urdf", "robot.model"},
    {"robot.importing"},
    {"robot.inputs"},
    {"robot.scaling"},
    {"sim", "sim.engines"},
    {"sim.disturb", "balance"},
    {"sim.walk"},
    {"record"},
    {"experiment"},
    {"report"},
    {"cli", "__main__"},
]
#: Private-looking attributes that are other libraries' public API: the MuJoCo bindings' struct
#: pointer (what their own C interop uses), pybullet's client id, the standard library's
#: ``os._exit`` and NamedTuple's ``_fields``.
FOREIGN_API = {"_address", "_client", "_exit", "_fields"}


def _modules() -> dict[str, Path]:
    out = {}
    for p in PACKAGE.rglob("*.py"):
        parts = list(p.relative_to(PACKAGE.parent).with_suffix("").parts)
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = p
    return out


MODULES = _modules()


def _imports(path: Path) -> set[str]:
    """The hsrwalk modules ``path`` imports anywhere (function-local imports included)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            for alias in node.names:
                name = f"{node.module}.{alias.name}"
                found.add(name if name in MODULES else node.module)
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
    return {m for m in found if m in MODULES}


GRAPH = {m: _imports(p) - {m} for m, p in MODULES.items()}


def _cycle_from(start: str) -> list[str] | None:
    """An import cycle through ``start``, if any (depth-first search)."""
    stack = [(start, [start])]
    seen = set()
    while stack:
        node, path = stack.pop()
        for nxt in GRAPH[node]:
            if nxt == start:
                return [*path, start]
            if nxt not in seen:
                seen.add(nxt)
                stack.append((nxt, [*path, nxt]))
    return None


def _layer(module: str) -> int:
    """The layer of ``module``: its most specific entry in :data:`LAYERS`."""
    parts = module.split(".")[1:] or [module]
    for depth in (2, 1):
        name = ".".join(parts[:depth])
        hit = [i for i, names in enumerate(LAYERS) if name in names]
        if len(parts) >= depth and hit:
            return hit[0]
    raise KeyError(module)


def test_every_module_has_a_layer():
    """Every module of the package is placed (a new sub-package must be given its layer); the
    sub-packages sit in the order of the data's path (kinematics below the importer, the engines
    below the pushes below the walk)."""
    for module in MODULES:
        _layer(module)
    order = ["robot.kinematics.ik", "robot.importing.imported", "sim.engines.engine"]
    order += ["sim.disturb.pushes", "sim.walk.rollout"]
    layers = [_layer(f"hsrwalk.{m}") for m in order]
    assert layers == sorted(layers) and len(set(layers)) == len(layers)


def test_the_graph_is_the_packages(monkeypatch):
    """The graph's edges are real (the compiled walk imports the pattern tape, the rollout the
    compiled walk), and an edge back from the compiled walk to the rollout would be a cycle."""
    assert "hsrwalk.gait.tape" in GRAPH["hsrwalk.sim.walk.compiled"]
    assert "hsrwalk.sim.walk.compiled" in GRAPH["hsrwalk.sim.walk.rollout"]
    back = {
        **GRAPH,
        "hsrwalk.sim.walk.compiled": GRAPH["hsrwalk.sim.walk.compiled"]
        | {"hsrwalk.sim.walk.rollout"},
    }
    monkeypatch.setitem(globals(), "GRAPH", back)
    assert _cycle_from("hsrwalk.sim.walk.rollout") == [
        "hsrwalk.sim.walk.rollout",
        "hsrwalk.sim.walk.compiled",
        "hsrwalk.sim.walk.rollout",
    ]


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_import_cycle(module):
    """No chain of imports, module-level or function-local, leads from a module back to it."""
    assert _cycle_from(module) is None


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_import_from_a_higher_layer(module):
    """A module imports only from its own layer or below (:data:`LAYERS`)."""
    higher = sorted(m for m in GRAPH[module] if _layer(m) > _layer(module))
    assert higher == []


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_private_reads_across_modules(module):
    """No module reads a ``_private`` attribute of anything but ``self``/``cls`` (other libraries'
    :data:`FOREIGN_API` aside), nor imports a ``_private`` name from another module."""
    bad = []
    for node in ast.walk(ast.parse(MODULES[module].read_text())):
        if isinstance(node, ast.Attribute) and node.attr.startswith("_"):
            own = isinstance(node.value, ast.Name) and node.value.id in ("self", "cls")
            if not (own or node.attr.startswith("__") or node.attr in FOREIGN_API):
                bad.append(f"{node.lineno}: {ast.unparse(node)}")
        if isinstance(node, ast.ImportFrom):
            names = [a.name for a in node.names]
            bad += [f"{node.lineno}: import {n}" for n in names if n[0] == "_" and n[:2] != "__"]
    assert bad == []
