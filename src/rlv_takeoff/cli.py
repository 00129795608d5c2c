"""The ``rlv-takeoff`` command line (typer): run a scenario, list the built-in ones."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

from . import __version__
from .config import ConfigError, builtin_names, load_scenario
from .config.load import builtin_text
from .results import write_results
from .simulate import simulate

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Simulate the autonomous horizontal takeoff of a reusable launch vehicle.")
err = Console(stderr=True)
out = Console()


def _fail(message: str) -> None:
    err.print(f"[bold red]error:[/] {message}", highlight=False, soft_wrap=True)
    raise typer.Exit(2)


def _version(value: bool) -> None:
    if value:
        out.print(f"rlv-takeoff {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
) -> None:
    """Simulate the autonomous horizontal takeoff of a reusable launch vehicle."""


@app.command()
def run(
    scenario: Annotated[str, typer.Argument(
        help="A built-in scenario name (see `rlv-takeoff list`) or a scenario TOML file.")],
    out_dir: Annotated[Path, typer.Option(
        "--out", "-o", help="Results folder: timeseries.csv, events.json, metrics.json, "
                            "config.json (replaced if it exists).")],
) -> None:
    """Run one scenario and write its results folder."""
    try:
        sc, vehicle = load_scenario(scenario)
    except ConfigError as exc:
        _fail(str(exc))
    result = simulate(sc, vehicle)
    write_results(result, out_dir)
    m = result.metrics
    table = Table(title=f"{sc.name}: {'success' if m['success'] else 'FAILED'}",
                  show_header=False)
    for key in ("failure_reason", "t_liftoff_s", "V_rotation_mps", "V_liftoff_mps",
                "X_liftoff_m", "t_H_safe_s", "max_pitch_deg", "max_abs_Y_ground_m",
                "fuel_used_kg"):
        value = m[key]
        table.add_row(key, "-" if value is None else
                      (f"{value:.3f}" if isinstance(value, float) else str(value)))
    out.print(table)
    out.print(f"results in {out_dir}")


@app.command(name="list")
def list_scenarios() -> None:
    """List the built-in scenarios with their descriptions."""
    table = Table("scenario", "description")
    for name in builtin_names():
        sc, _ = load_scenario(name)
        table.add_row(name, sc.description)
    out.print(table)


@app.command(name="show-scenario", hidden=True)
def show_scenario(name: str) -> None:
    """Print a built-in scenario file."""
    if name not in builtin_names():
        _fail(f"unknown scenario '{name}'")
    sys.stdout.write(builtin_text(name))


def main() -> None:
    app()
