"""The package's shape: short modules and functions, imports that go one way, no cycles.

The layers, bottom to top (a module may import its own layer and the ones below):

``exceptions, paths, units, generated`` -> ``model, actuators, objects, taxonomy`` ->
``tendons`` -> ``hand`` -> ``ik, grasp, render`` -> ``kapandji, gestures, motion`` ->
``schedule`` -> ``sim, hardware`` -> ``bench`` -> ``cli`` (and the package's facade,
``cyjplan/__init__.py``).

Every import counts, at module level or inside a function, under ``TYPE_CHECKING`` or not.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "cyjplan"
MAX_MODULE_LINES = 500
MAX_FUNCTION_LINES = 80

LAYERS: tuple[tuple[str, ...], ...] = (
    ("exceptions", "paths", "units", "generated", "deadline"),
    ("model", "actuators", "objects", "taxonomy"),
    ("tendons",),
    ("hand",),
    ("ik", "grasp", "render"),
    ("kapandji", "gestures", "motion"),
    ("schedule",),
    ("sim", "hardware", "viz"),
    ("bench",),
    ("cli", "__main__", ""),
)


@cache
def modules() -> dict[str, Path]:
    """Dotted module name -> file, for every module of the package."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _targets(name: str, path: Path, node: ast.Import | ast.ImportFrom) -> Iterator[str]:
    known = modules()
    if isinstance(node, ast.Import):
        candidates = [alias.name for alias in node.names]
    else:
        if node.level:
            base = name.split(".")
            if path.name != "__init__.py":
                base.pop()
            base = base[: len(base) - (node.level - 1)]
            prefix = ".".join(base + ([node.module] if node.module else []))
        else:
            prefix = node.module or ""
        candidates = [
            f"{prefix}.{a.name}" if f"{prefix}.{a.name}" in known else prefix for a in node.names
        ]
    for target in candidates:
        while target not in known and "." in target:
            target = target.rsplit(".", 1)[0]
        if target in known and target != name:
            yield target


@cache
def imports() -> dict[str, frozenset[str]]:
    """Module -> the package's modules it imports (anywhere in its body)."""
    graph = {}
    for name, path in modules().items():
        tree = ast.parse(path.read_text())
        found: set[str] = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.Import | ast.ImportFrom):
                found.update(_targets(name, path, node))
        graph[name] = frozenset(found)
    return graph


def layer(name: str) -> int:
    """The layer of a module: its top-level sub-package or module after ``cyjplan``."""
    top = name.split(".")[1] if "." in name else ""
    for index, members in enumerate(LAYERS):
        if top in members:
            return index
    raise AssertionError(f"{name}: not in any layer; add {top!r} to LAYERS in {__file__}")


def test_every_module_has_a_layer():
    for name in modules():
        layer(name)


def test_no_module_over_500_lines():
    long = {
        name: n
        for name, path in modules().items()
        if (n := len(path.read_text().splitlines())) > MAX_MODULE_LINES
    }
    assert not long, f"modules over {MAX_MODULE_LINES} lines: {long}"


def test_no_function_over_80_lines():
    long = []
    for name, path in modules().items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                length = (node.end_lineno or node.lineno) - node.lineno + 1
                if length > MAX_FUNCTION_LINES:
                    long.append(f"{name}.{node.name} ({length} lines)")
    assert not long, f"functions over {MAX_FUNCTION_LINES} lines: {long}"


def test_no_import_runs_up_the_layers():
    upward = [
        f"{name} (layer {layer(name)}) -> {target} (layer {layer(target)})"
        for name, targets in imports().items()
        for target in sorted(targets)
        if name != "cyjplan" and layer(target) > layer(name)
    ]
    assert not upward, "imports up the layers:\n" + "\n".join(upward)


def cycles(graph: dict[str, frozenset[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1:
                    found.append(sorted(component))
    return found


def test_no_import_cycle():
    # The facade imports everything and every submodule "imports" it implicitly; leave it out.
    graph = {
        name: frozenset(t for t in targets if t != "cyjplan")
        for name, targets in imports().items()
        if name != "cyjplan"
    }
    assert not cycles(graph), f"import cycles: {cycles(graph)}"


@pytest.mark.parametrize(
    "graph, expected",
    [
        ({"a": frozenset("b"), "b": frozenset("a")}, [["a", "b"]]),
        ({"a": frozenset("b"), "b": frozenset("c"), "c": frozenset()}, []),
        ({"a": frozenset("b"), "b": frozenset("c"), "c": frozenset("a")}, [["a", "b", "c"]]),
    ],
)
def test_cycle_finder(graph, expected):
    assert cycles(graph) == expected


def test_the_checks_see_the_package():
    graph = imports()
    assert len(graph) > 50
    assert "cyjplan.hand" in graph["cyjplan.ik.configuration"]
    assert layer("cyjplan.cli") > layer("cyjplan.sim.validation") > layer("cyjplan.hand")
