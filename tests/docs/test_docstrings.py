"""Every module, public function and class of the package says what it does, in its own words:
read from the source, so that a docstring a library generates (a dataclass's signature, an
enumeration's default) does not count."""

import ast
from pathlib import Path

SRC = Path(__file__).parents[2] / "src" / "rlv_takeoff"


def undocumented(source: str, module: str) -> list[str]:
    """The module (if its docstring is missing) and its public top-level functions and classes
    with no docstring of their own."""
    tree = ast.parse(source)
    missing = [] if (ast.get_docstring(tree) or "").strip() else [module]
    for node in tree.body:
        kinds = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)
        if isinstance(node, kinds) and not node.name.startswith("_"):
            if not (ast.get_docstring(node) or "").strip():
                missing.append(f"{module}.{node.name}")
    return missing


def test_every_public_function_class_and_module_has_a_docstring():
    missing = []
    for path in sorted(SRC.rglob("*.py")):
        module = ".".join(path.relative_to(SRC.parent).with_suffix("").parts)
        missing += undocumented(path.read_text(), module)
    assert not missing, "no docstring: " + ", ".join(missing)


def test_a_dataclass_or_an_enumeration_without_its_own_docstring_is_found():
    source = (
        '"""A module."""\n'
        "from dataclasses import dataclass\n"
        "from enum import IntEnum\n"
        "@dataclass\nclass Timing:\n    runs: int\n"
        "class Kind(IntEnum):\n    A = 0\n"
        'def f():\n    """Does f."""\n'
        "def _private():\n    pass\n"
    )
    assert undocumented(source, "m") == ["m.Timing", "m.Kind"]
    assert undocumented("x = 1\n", "m") == ["m"]
