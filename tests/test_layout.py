"""The layout is the architecture: the import graph of the project's packages, built from the
sources, has no cycle and no upward edge.

``scene`` is at the bottom and imports none of the others; ``continuum`` (the model) and
``lammps_inputs`` (the decks) import only ``scene``; ``analysis`` imports ``scene``, the
model's closures (``continuum.closures``) and itself. Every import counts, at module level
or inside a function, so that a function-level import cannot hide a cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("scene", "continuum", "lammps_inputs", "analysis")
#: what each package may import besides itself (a name allows the module and its submodules)
ALLOWED = {
    "scene": (),
    "continuum": ("scene",),
    "lammps_inputs": ("scene",),
    "analysis": ("scene", "continuum.closures"),
}


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for pkg in PACKAGES for p in sorted((ROOT / pkg).rglob("*.py"))}


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The project modules ``name`` imports anywhere in its source (``from pkg import sub``
    counts as an import of the submodule when ``sub`` is one, else of the package)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module
            targets = [f"{source}.{alias.name}" if f"{source}.{alias.name}" in modules else source
                       for alias in node.names]
        else:
            continue
        for target in targets:
            # the innermost project module the dotted name refers to
            while target and target not in modules:
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


def import_graph() -> dict[str, set[str]]:
    """Module -> the project modules it imports (module- and function-level)."""
    modules = _modules()
    return {name: _imports(name, path, modules) for name, path in modules.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def _within(module: str, prefix: str) -> bool:
    return module == prefix or module.startswith(prefix + ".")


def test_graph_sees_module_and_function_level_imports(tmp_path):
    source = tmp_path / "probe.py"
    source.write_text("from scene import errors\nimport continuum.closures as cl\n\n"
                      "def late():\n    from analysis.dem.tables import bin_run\n    from .compare import rms\n")
    modules = {"scene", "scene.errors", "continuum", "continuum.closures", "analysis", "analysis.compare",
               "analysis.dem", "analysis.dem.tables", "analysis.probe"}
    found = _imports("analysis.probe", source, dict.fromkeys(modules, source))
    assert found == {"scene.errors", "continuum.closures", "analysis.dem.tables", "analysis.compare"}
    graph = import_graph()
    assert "scene.errors" in graph["scene.case"] and "continuum.closures" in graph["analysis.calibration.shear"]
    assert len(graph) >= 50


def test_cycles_are_found():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_between_modules():
    assert cycles(import_graph()) == []


@pytest.mark.parametrize("package", PACKAGES)
def test_no_package_imports_upward(package):
    allowed = (package, *ALLOWED[package])
    upward = sorted(f"{module} -> {target}" for module, targets in import_graph().items()
                    if _within(module, package)
                    for target in targets if not any(_within(target, a) for a in allowed))
    assert upward == []
