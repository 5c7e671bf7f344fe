"""The layering of DESIGN.md, checked on the imports themselves."""

from __future__ import annotations

import ast
from pathlib import Path

import foonplan

PACKAGE = Path(foonplan.__file__).parent


def _foonplan_imports(path: Path) -> set[str]:
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("foonplan"):
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names if alias.name.startswith("foonplan"))
    return found


def test_model_imports_nothing_but_itself_and_errors() -> None:
    for path in (PACKAGE / "model").glob("*.py"):
        for module in _foonplan_imports(path):
            assert module == "foonplan.errors" or module.startswith("foonplan.model"), (path.name, module)


def test_formats_do_not_reach_up_the_pipeline() -> None:
    allowed = ("foonplan.errors", "foonplan.model", "foonplan.formats")
    for path in (PACKAGE / "formats").glob("*.py"):
        for module in _foonplan_imports(path):
            assert module.startswith(allowed), (path.name, module)


def test_no_star_imports_and_no_prints_in_the_library() -> None:
    for path in PACKAGE.rglob("*.py"):
        if "cli" in path.parts:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                assert all(alias.name != "*" for alias in node.names), path
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
                assert node.func.id not in {"print", "exit", "quit"}, (path, node.lineno)
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
                assert (node.value.id, node.attr) != ("sys", "exit"), (path, node.lineno)
