"""The ``rlv-takeoff`` command line (typer + rich), assembled. Every user mistake is one line on
stderr and exit code 2; a run that fails (tail strike, excursion, divergence) is a result, not
a crash, and ``run`` exits 1 for it; Ctrl-C is one line and exit code 130.

Every module of cli/ that makes ``commands = group()`` holds commands (decorated
``@commands.command()``), listed by ``rlv-takeoff --help`` in the modules' ``ORDER``; a command
is loaded, with its module, only when it runs or shows its help. ``--help`` and ``--version``
read the names and first lines from the modules' source (cli/listing.py), so they import
none of the heavy modules (numba's core, numpy, pydantic, pandas, matplotlib, scipy)."""

from __future__ import annotations

import functools
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import import_module
from typing import Annotated, Any

import typer
from typer.core import TyperCommand, TyperGroup
from typer.core import _click as click

from rlv_takeoff import __version__
from rlv_takeoff.cli.common import compiled_interrupts, err, fail, out
from rlv_takeoff.cli.listing import declared


@functools.cache
def _loaded(module: str) -> TyperGroup:
    """The commands of cli/``module``, imported and built."""
    return typer.main.get_group(import_module(f"{__package__}.{module}").commands)


class _Root(TyperGroup):
    """The command group: it lists the commands of ``groups()`` and loads one when it is called.
    A mistake in the options or arguments of any command (campaign's too, as they are parsed
    within this group's invocation) is one line and exit 2 like every other mistake (click
    would print three), and a Ctrl-C that escapes a command, or comes while the options are
    read, is one line too (typer would exit 130 silently)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return list(declared())

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name not in declared():
            return None
        return _loaded(declared()[cmd_name][0]).commands[cmd_name]

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        listed = [TyperCommand(name=name, help=text) for name, (_, text) in declared().items()]
        TyperGroup(commands=listed).format_commands(ctx, formatter)  # nothing imported

    def make_context(
        self,
        info_name: str | None,
        args: list[str],
        parent: click.Context | None = None,
        **extra: Any,
    ) -> click.Context:
        with _one_line():
            return super().make_context(info_name, args, parent, **extra)

    def invoke(self, ctx: click.Context) -> Any:  # typer's own copy of click
        with _one_line():
            return super().invoke(ctx)


@contextmanager
def _one_line() -> Iterator[None]:
    """Within it, a usage error is one line and exit 2, and a Ctrl-C (one during a compiled
    call too) is "interrupted" and exit 130."""
    try:
        with compiled_interrupts():
            yield
    except click.exceptions.NoArgsIsHelpError:  # the help, shown for no arguments
        raise
    except click.exceptions.UsageError as exc:
        fail(_usage(exc))
    except KeyboardInterrupt:
        err.print("interrupted")
        raise typer.Exit(130) from None


def _usage(exc: click.exceptions.UsageError) -> str:
    """Click's message of a usage error on one line, with the command and where its help is."""
    message = " ".join(exc.format_message().split()).rstrip(".")
    command = exc.ctx.command_path if exc.ctx is not None else "rlv-takeoff"
    return f"{command}: {message[:1].lower()}{message[1:]} (see {command} --help)"


app = typer.Typer(
    cls=_Root,
    add_completion=False,
    no_args_is_help=True,
    rich_markup_mode=None,
    help="Simulate, guide and control the autonomous horizontal takeoff of a "
    "reusable launch vehicle (6-DOF, TLC guidance, MPC/IMPC).",
)


def _version(value: bool) -> None:
    if value:
        out.print(f"rlv-takeoff {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """Simulate, guide and control the autonomous horizontal takeoff of a reusable launch
    vehicle (6-DOF, TLC guidance, MPC/IMPC)."""


def main() -> None:
    """The ``rlv-takeoff`` entry point."""
    app()
