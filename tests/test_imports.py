"""The package's import graph has no cycle, counting the imports inside functions.

An import inside a function hides a circle from Python's start-up but not from the
design: ``a`` needs ``b`` and ``b`` needs ``a``. The graph is read from the source
(AST), every ``import``/``from ... import`` anywhere in a module, to the module named
(``from shcsnake import control`` is an edge to ``shcsnake.control``; ``from shcsnake
import ALL_CONTROLLERS`` one to the package ``shcsnake``).
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = "shcsnake"


def _module_name(path: Path, src: Path) -> str:
    parts = path.relative_to(src).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph(src: Path = SRC) -> dict[str, set[str]]:
    """Module → the package's modules it imports (at module level or in a function)."""
    files = {_module_name(p, src): p for p in sorted((src / PACKAGE).rglob("*.py"))}
    graph: dict[str, set[str]] = {m: set() for m in files}
    for module, path in files.items():
        package = module if path.name == "__init__.py" else module.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:  # relative: from . import x, from ..a import b
                    up = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join([*up, base] if base else up)
                targets = [
                    f"{base}.{a.name}" if f"{base}.{a.name}" in files else base
                    for a in node.names
                ]
            else:
                continue
            graph[module] |= {t for t in targets if t in files and t != module}
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of ``graph`` as a list of nodes (first == last), or None."""
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt) :] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


def test_the_graph_sees_function_level_imports():
    graph = import_graph()
    # cli.sensitivity imports both halves of the study inside its functions
    assert {"shcsnake.sensitivity", "shcsnake.figures.sensitivity"} <= graph[
        "shcsnake.cli.sensitivity"
    ]
    # inside check_config: the experiments extend the config, never the other way
    assert "shcsnake.config" in graph["shcsnake.environments.uneven"]
    assert not {"shcsnake.control", "shcsnake.environments"} & graph["shcsnake.config"]


def test_find_cycle_finds_one(tmp_path):
    assert find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None
    pkg = tmp_path / PACKAGE
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from shcsnake import b\n")
    (pkg / "b.py").write_text("from . import a\n")
    assert find_cycle(import_graph(tmp_path)) == [
        "shcsnake.a",
        "shcsnake.b",
        "shcsnake.a",
    ]


def test_no_import_cycle():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle or [])
