"""Print the package's import map as a Mermaid flowchart (docs/interfaces.md).

    python tools/import_map.py

The graph is the one tests/test_imports.py reads from the source (every import, at
module level or in a function), folded to one node per module or subpackage of
``shcsnake`` (``init`` is ``shcsnake/__init__.py``) plus ``workflow`` (the imports of
``workflow/rules/*.smk``), restricted to the study's nouns and their users, and
reduced: an arrow a --> b means a imports b, and an arrow a longer path already
implies is left out.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))

from test_imports import import_graph  # noqa: E402

NODES = ("workflow", "cli", "figures", "scorecard", "replicates", "claim_metrics",
         "readings", "layout", "stages", "experiments", "learn", "environments",
         "sim", "control", "channels", "metrics", "init", "config", "seeds")  # fmt: skip


def _group(module: str) -> str:
    parts = module.split(".")
    return "init" if len(parts) == 1 else parts[1]


def folded() -> dict[str, set[str]]:
    """Node → the nodes it imports (module and subpackage level)."""
    out: dict[str, set[str]] = {}
    for a, bs in import_graph().items():
        for b in bs:
            if _group(a) != _group(b):
                out.setdefault(_group(a), set()).add(_group(b))
    rules = "".join(p.read_text() for p in (REPO / "workflow/rules").glob("*.smk"))
    found = re.findall(r"^(?:from|import) shcsnake(?:\.(\w+))?", rules, re.M)
    out["workflow"] = {m or "init" for m in found}
    return out


def reduced(graph: dict[str, set[str]]) -> list[tuple[str, str]]:
    """The arrows between :data:`NODES` that no longer path through them implies."""

    def reach(a: str) -> set[str]:
        seen: set[str] = set()
        todo = [a]
        while todo:
            for b in graph.get(todo.pop(), ()):
                if b not in seen:
                    seen.add(b)
                    todo.append(b)
        return seen

    r = {n: reach(n) for n in NODES}
    return [
        (a, b)
        for a in NODES
        for b in NODES
        if a != b
        and b in graph.get(a, ())
        and not any(c not in (a, b) and c in r[a] and b in r[c] for c in NODES)
    ]


def main() -> int:
    print("flowchart TD")
    for a, b in reduced(folded()):
        print(f"  {a} --> {b}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
