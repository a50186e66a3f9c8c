"""The package's import graph, built from the source (AST), stays a one-way street.

Dependencies point downward: cli -> farm -> pipeline -> output / stages -> scene, camera, gl ->
errors, settings. Every import counts, function-local and TYPE_CHECKING ones included, since a
cycle hidden inside a function is still a cycle. The CLI (``fxtex.cli``, ``fxtex.__main__``) is the
only place that imports argparse, and nothing in the library imports it (the ``__main__`` entry
points, ``python -m fxtex`` and ``python -m fxtex.synth``, belong to the CLI).
"""
from __future__ import annotations

import ast
import tomllib
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "fxtex"

#: Layers, top to bottom: a module may import only from its own layer's group or from layers
#: below it. The first matching prefix decides a module's layer.
LAYERS: list[tuple[str, ...]] = [
    ("fxtex.__main__", "fxtex.cli", "fxtex.synth.__main__"),
    ("fxtex.farm",),
    ("fxtex.synth",),
    ("fxtex.pipeline", "fxtex"),            # `fxtex` itself: the public API's re-exports
    ("fxtex.output",),
    ("fxtex.registration",),               # a city-wide phase before the bake (issue 12)
    ("fxtex.stages",),
    ("fxtex.scene", "fxtex.camera", "fxtex.gl", "fxtex.formats", "fxtex.cache"),
    ("fxtex.errors", "fxtex.settings", "fxtex.progress", "fxtex.shaders"),
]


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def all_modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _resolve(importer: str, is_package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = importer.split(".")
    if not is_package:
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports_of(name: str, path: Path, modules: dict[str, Path]) -> list[tuple[str, int, bool]]:
    """(imported fxtex module, line, function-local) for every import statement in one module.

    ``from PKG import NAME`` is an edge to PKG.NAME where that is a module, else to PKG (its
    ``__init__``). The implicit import of parent packages is not an edge: a package's
    ``__init__`` importing its own submodules would otherwise be a cycle with each of them."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    is_package = path.name == "__init__.py"
    found: list[tuple[str, int, bool]] = []

    def visit(node: ast.AST, local: bool) -> None:
        for child in ast.iter_child_nodes(node):
            inner = local or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            if isinstance(child, ast.Import):
                found.extend((a.name, child.lineno, local) for a in child.names)
            elif isinstance(child, ast.ImportFrom):
                base = _resolve(name, is_package, child)
                for a in child.names:
                    sub = f"{base}.{a.name}"
                    found.append((sub if sub in modules else base, child.lineno, local))
            visit(child, inner)

    visit(tree, False)
    return [(m, line, local) for m, line, local in found if m == "fxtex" or m.startswith("fxtex.") or
            m in ("argparse",)]


def import_graph() -> dict[str, set[str]]:
    modules = all_modules()
    return {name: {m for m, _, _ in imports_of(name, path, modules) if m in modules and m != name}
            for name, path in modules.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (or a module importing itself), by
    Tarjan's algorithm, each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def strongconnect(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in graph.get(v, ()):
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strongconnect(v)
    return found


def layer_of(name: str) -> int:
    best, best_len = None, -1
    for i, prefixes in enumerate(LAYERS):
        for p in prefixes:
            if (name == p or name.startswith(p + ".")) and len(p) > best_len:
                best, best_len = i, len(p)
    assert best is not None, f"{name} is in no layer of test_imports.LAYERS: add it"
    return best


def test_the_package_has_no_import_cycle():
    found = cycles(import_graph())
    assert not found, "import cycles: " + "; ".join(" <-> ".join(c) for c in found)


def test_the_cycle_check_finds_a_planted_cycle():
    """The check above is not vacuous: the real graph plus one upward edge has a cycle."""
    graph = import_graph()
    assert "fxtex.errors" in graph and "fxtex.pipeline" in graph
    graph["fxtex.errors"] = graph["fxtex.errors"] | {"fxtex.pipeline"}
    found = cycles(graph)
    assert any("fxtex.errors" in c and "fxtex.pipeline" in c for c in found)


def test_dependencies_point_downward():
    upward = []
    for name, targets in import_graph().items():
        for t in targets:
            if layer_of(t) < layer_of(name) and not name.startswith(t + "."):
                upward.append(f"{name} -> {t}")
    assert not upward, "imports against the layering (see LAYERS): " + ", ".join(sorted(upward))


def test_only_the_cli_imports_argparse_and_nothing_imports_the_cli():
    modules = all_modules()
    wrong = []
    for name, path in modules.items():
        in_cli = name.endswith(".__main__") or name == "fxtex.cli" or name.startswith("fxtex.cli.")
        for m, line, _ in imports_of(name, path, modules):
            if not in_cli and (m == "argparse" or m == "fxtex.cli" or m.startswith("fxtex.cli.")):
                wrong.append(f"{path.relative_to(PACKAGE.parent)}:{line}: imports {m}")
    assert not wrong, "; ".join(wrong)


def _local_imports_without_reason(path: Path) -> list[int]:
    """Lines of function-local imports with no comment on the line or the line above."""
    lines = path.read_text(encoding="utf-8").splitlines()
    tree = ast.parse("\n".join(lines))
    bad = []
    for fn in ast.walk(tree):
        if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        for node in ast.walk(fn):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                here = lines[node.lineno - 1]
                above = lines[node.lineno - 2] if node.lineno >= 2 else ""
                if "#" not in here and not above.strip().startswith("#"):
                    bad.append(node.lineno)
    return sorted(set(bad))


def test_function_local_imports_say_why():
    """Function-local imports hide dependencies: only for optional ones (dask, cv2) or import
    time, each with a one-line reason beside or above it."""
    bad = [f"{p.relative_to(PACKAGE.parent)}:{line}" for p in sorted(PACKAGE.rglob("*.py"))
           for line in _local_imports_without_reason(p)]
    assert not bad, "function-local imports without a reason comment: " + ", ".join(bad)


@pytest.mark.parametrize("path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(PACKAGE)))
def test_each_module_is_short_and_says_what_it_is(path):
    text = path.read_text(encoding="utf-8")
    n_lines = text.count("\n")
    assert n_lines <= 650, f"{path.name}: {n_lines} lines; split it (about 600 at most)"
    if text.strip():
        assert ast.get_docstring(ast.parse(text)), f"{path.name}: no module docstring"


def test_pyproject_ships_every_package():
    """setuptools gets an explicit package list (the shaders are mapped in from shaders/): a
    package missing there is missing from a fresh ``pip install .``."""
    listed = set(tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    packages = {module_name(p.parent / "__init__.py") for p in PACKAGE.rglob("__init__.py")}
    assert packages <= listed, f"pyproject.toml [tool.setuptools] packages lacks {sorted(packages - listed)}"
