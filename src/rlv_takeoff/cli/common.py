"""What every command shares: the two consoles, the one-line error, the arguments and options
several commands take, the guard of a results folder and the one progress block. Nothing
here imports a heavy module (not even the configuration's pydantic and numpy) before it is
called, so that ``rlv-takeoff --help`` starts with typer and rich alone (see cli/main.py)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import typer
from rich.console import Console

if TYPE_CHECKING:
    from rlv_takeoff.config import Scenario, Vehicle
    from rlv_takeoff.studies.progress import Tick

err = Console(stderr=True, highlight=False, markup=False, soft_wrap=True)
# tables stay readable when the output is a file or a pipe (rich would fold them to 80 columns)
out = Console(highlight=False, markup=False, width=None if Console().is_terminal else 160)


def group(**settings: Any) -> typer.Typer:
    """The ``commands`` of a module of cli/: its commands, listed by ``rlv-takeoff --help``
    and loaded when one of them runs (cli/main.py)."""
    return typer.Typer(rich_markup_mode=None, add_completion=False, **settings)


def fail(message: str, code: int = 2) -> NoReturn:
    """A user mistake (exit 2), or a result that failed (``code`` 1): one line on stderr."""
    err.print(f"error: {message}")
    raise typer.Exit(code)


@contextmanager
def compiled_interrupts() -> Iterator[None]:
    """``core.entry.interruptible``: a Ctrl-C during a compiled call is a KeyboardInterrupt. The
    core is imported only once such a call raised, so a command that flies nothing starts
    without numba."""
    try:
        yield
    except SystemError:
        from rlv_takeoff.core.entry import interruptible  # loaded: a compiled call raised

        with interruptible():
            raise


ScenarioArg = Annotated[
    str,
    typer.Argument(
        help="A built-in scenario name (see `rlv-takeoff list`) or a scenario TOML file."
    ),
]
SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        "-s",
        metavar="KEY=VALUE",
        help="Override one scenario key, dotted as in the TOML file, e.g. "
        "--set uncertainty.lift=0.9, --set control.pitch=mpc or "
        "--set vehicle.propulsion.T_max_N=2.5e6; validated like the file. Repeatable.",
    ),
]


def force_help(command: str) -> str:
    """The help of ``--force`` of ``command``, which writes a folder of its own: the other
    commands that write one (``listing.replaceable()``, read from the source, so that the
    help of a command imports none of the studies)."""
    from rlv_takeoff.cli.listing import replaceable

    others = ", ".join(f"`{name}`" for name in replaceable() if name != command)
    return (
        f"Also replace a folder that another command wrote ({others}). A folder that holds "
        "anything this tool did not write is never replaced."
    )


def parse_overrides(items: list[str] | None) -> list[tuple[str, Any]]:
    """KEY=VALUE strings into (dotted key, value); the value is read as a TOML value, or taken
    as a plain string if it is not one."""
    import tomllib

    from rlv_takeoff.config import ConfigError

    pairs = []
    for item in items or []:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE, e.g. uncertainty.lift=0.9")
        try:
            value = tomllib.loads(f"v = {text}")["v"]
        except tomllib.TOMLDecodeError:
            value = text
        pairs.append((key.strip(), value))
    return pairs


def load(scenario: str, overrides: list[str] | None) -> tuple[Scenario, Vehicle]:
    """The scenario and vehicle of ``SCENARIO`` and ``--set``; a mistake is one line."""
    from rlv_takeoff.config import ConfigError, load_scenario

    try:
        return load_scenario(scenario, parse_overrides(overrides), via="--set")
    except ConfigError as exc:
        fail(str(exc))


def _identity(path: Path) -> tuple[int, int] | None:
    try:
        stat = path.stat()
    except OSError:
        return None
    return stat.st_dev, stat.st_ino


@contextmanager
def writing(out_dir: Path, kind: str, force: bool) -> Iterator[None]:
    """Check ``out_dir`` (as a ``kind`` folder) before the work starts: a path that must not be
    written is one line and exit 2. Ctrl-C is one line and exit 130 that says whether the
    results were written: a folder swapped into place is a new folder, with a new inode."""
    from rlv_takeoff.files.results import OutputPathError, check_output

    before = _identity(out_dir)
    try:
        check_output(out_dir, kind=kind, force=force)
        with compiled_interrupts():
            yield
    except OutputPathError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        if _identity(out_dir) != before:
            err.print(f"interrupted after the results were written to {out_dir}")
        else:
            err.print(f"interrupted: nothing written; {out_dir} is unchanged")
        raise typer.Exit(130) from None


@contextmanager
def progress(
    label: str,
    total: int | None = None,
    *,
    failures: bool = False,
    bar: bool = True,
    by_step: bool = False,
) -> Iterator[Callable[[Tick], None]]:
    """The progress of a long command on stderr, kept when it ends: ``label`` (``by_step``:
    until the first step, then each step's ``Tick.what``), a bar with done/total (``bar=False``:
    the count of runs alone), the failures so far if ``failures``, the time. Yields the
    ``Progress`` callback (``studies.progress``)."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        ProgressColumn,
        TextColumn,
        TimeElapsedColumn,
    )

    columns: list[ProgressColumn] = [TextColumn("{task.description}")]
    columns += [BarColumn(), MofNCompleteColumn()] if bar else [TextColumn("{task.completed} runs")]
    if failures:
        columns.append(TextColumn("{task.fields[failed]} failed"))
    columns.append(TimeElapsedColumn())
    with Progress(*columns, console=err, transient=False) as shown:
        task = shown.add_task(label, total=total, failed=0)

        def tell(tick: Tick) -> None:
            shown.update(
                task,
                completed=tick.done,
                total=tick.total,
                failed=tick.failed,
                description=tick.what if by_step else label,
            )

        yield tell
