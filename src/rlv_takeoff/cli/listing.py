"""The commands of cli/, read from the source of its modules without importing them: their
names and first lines (what ``rlv-takeoff --help`` lists) and which of them write a folder
that another's ``--force`` may replace. Every module of cli/ that makes ``commands = group()``
holds commands (decorated ``@commands.command()``), in the modules' ``ORDER``."""

from __future__ import annotations

import ast
import functools
import os

FORCE_HELP = "force_help"  # common.force_help: the --force of a command that writes a folder


@functools.cache
def _sources() -> dict[str, ast.Module]:
    """The modules of cli/ that hold commands, parsed: name -> its syntax tree, in ``ORDER``."""
    here = os.path.dirname(__file__)  # importlib.resources would cost more than the parse
    trees = {}
    for name in sorted(os.listdir(here)):
        if name.endswith(".py"):
            with open(os.path.join(here, name), encoding="utf-8") as file:
                tree = ast.parse(file.read())
            if "commands" in _assigned(tree):
                trees[name[:-3]] = tree
    order = {name: ast.literal_eval(_assigned(tree)["ORDER"]) for name, tree in trees.items()}
    return {name: trees[name] for name in sorted(trees, key=order.__getitem__)}


def groups() -> list[str]:
    """The modules of cli/ that hold commands, in their ``ORDER`` (the order of ``--help``)."""
    return list(_sources())


@functools.cache
def _declarations() -> tuple[tuple[str, str, str, ast.stmt], ...]:
    """Every command: (its name, its module, its help, the statement that declares it), in the
    order of ``groups()``: a function under ``@commands.command()`` (its ``name=`` or its own
    name, dashed) and a sub-app under ``commands.add_typer(app, name=...)`` (the app's
    ``help=``)."""
    found: list[tuple[str, str, str, ast.stmt]] = []
    for module, tree in _sources().items():
        made = _assigned(tree)
        for node in tree.body:
            call = _on_commands(node)
            if call is None:
                continue
            name = _keyword(call, "name")
            if isinstance(node, ast.FunctionDef):
                name = name or node.name.replace("_", "-")
                found.append((name, module, ast.get_docstring(node) or "", node))
            elif name is not None:  # commands.add_typer(sub_app, name=...)
                made_by = made[ast.unparse(call.args[0])]
                assert isinstance(made_by, ast.Call)
                found.append((name, module, _keyword(made_by, "help") or "", node))
    return tuple(found)


@functools.cache
def declared() -> dict[str, tuple[str, str]]:
    """Every command: its name -> (its module, its help), in the order of ``groups()``."""
    return {name: (module, text) for name, module, text, _ in _declarations()}


@functools.cache
def replaceable() -> tuple[str, ...]:
    """The commands that write a folder of their own kind, in the order of ``--help``: those
    whose ``--force`` is helped by ``force_help`` (the folders another's ``--force`` may
    replace)."""
    return tuple(
        name
        for name, _, _, node in _declarations()
        if any(
            isinstance(call, ast.Call)
            and isinstance(call.func, ast.Name)
            and call.func.id == FORCE_HELP
            for call in ast.walk(node)
        )
    )


def _assigned(tree: ast.Module) -> dict[str, ast.expr]:
    """What the top of a module assigns: name -> its expression."""
    return {
        node.targets[0].id: node.value
        for node in tree.body
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name)
    }


def _keyword(call: ast.Call, name: str) -> str | None:
    """The text given to ``call`` as ``name=``, if it is."""
    return next((ast.literal_eval(k.value) for k in call.keywords if k.arg == name), None)


def _on_commands(node: ast.stmt) -> ast.Call | None:
    """The ``commands.command(...)`` decorating ``node``, or the statement
    ``commands.add_typer(...)``: ``node`` declares a command of its module."""
    calls = [node.value] if isinstance(node, ast.Expr) else getattr(node, "decorator_list", [])
    for call in calls:
        if (
            isinstance(call, ast.Call)
            and isinstance(call.func, ast.Attribute)
            and isinstance(call.func.value, ast.Name)
            and call.func.value.id == "commands"
            and call.func.attr in ("command", "add_typer")
        ):
            return call
    return None
