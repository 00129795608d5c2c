"""The commands that simulate nothing: ``list`` (the built-in scenarios and campaigns),
``show-config`` (a scenario as the TOML it runs) and ``plot`` (figures from saved results)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import tomli_w
import typer
from rich.table import Table

from rlv_takeoff.cli.common import ScenarioArg, SetOption, fail, group, load, out
from rlv_takeoff.config import builtin_names, load_scenario, override

commands = group()
ORDER = 30  # its place in `rlv-takeoff --help`


@commands.command(name="list")
def list_scenarios() -> None:
    """List the built-in scenarios and campaigns with their descriptions."""
    from rlv_takeoff.studies.campaign.builtin import builtin_specs, description

    table = Table("scenario", "description")
    for name in builtin_names():
        sc, _ = load_scenario(name)
        table.add_row(name, sc.description)
    out.print(table)
    campaigns = Table("campaign (rlv-takeoff campaign run NAME)", "description")
    for name in builtin_specs():
        campaigns.add_row(name, description(name))
    out.print(campaigns)


@commands.command(name="show-config")
def show_config(
    scenario: ScenarioArg,
    overrides: SetOption = None,
    vehicle: Annotated[
        bool, typer.Option("--vehicle", help="Print the resolved vehicle instead of the scenario.")
    ] = False,
) -> None:
    """Print the configuration as TOML: every input with its default filled in and the vehicle
    embedded, so that the output runs the same from any folder. What the run derives from the
    inputs (the initial pitch and throttle, the mass, V_R) is shown as comments, so that an
    edited input is never overridden by a stale copy."""
    sc, veh = load(scenario, overrides)
    if vehicle:
        typer.echo(tomli_w.dumps(veh.model_dump(mode="json")), nl=False)
        return
    from rlv_takeoff.design.derived import derived_values
    from rlv_takeoff.design.nominal import DesignError

    try:
        derived = derived_values(sc, veh)
    except DesignError as exc:
        fail(f"{scenario}: nominal design: {exc}")
    sc = override(sc, vehicle={"base": "default", **veh.model_dump()})
    data = sc.model_dump(mode="json", exclude_none=True)
    data["vehicle"] = data.pop("vehicle")  # the scenario first, the long vehicle last
    typer.echo(with_comments(tomli_w.dumps(data), derived), nl=False)


def with_comments(text: str, derived: dict[str, tuple[Any, str]]) -> str:
    """``text`` (TOML) with a comment line per derived value at the end of its table: what the
    value is and where it comes from; set the key to fix it instead."""
    lines = text.splitlines()
    for key, (value, why) in derived.items():
        table, name = key.rsplit(".", 1)
        shown = json.dumps(value)  # a number, or a list of them, reads the same in TOML
        comment = f"# {name} = {shown}  (derived: {why}; set {name} to fix it)"
        header = f"[{table}]"
        if header not in lines:
            lines += ["", header]
        at = lines.index(header) + 1
        while at < len(lines) and lines[at] and not lines[at].startswith("["):
            at += 1
        lines.insert(at, comment)
    head = (
        "# rlv-takeoff show-config: the inputs of the scenario, its vehicle embedded; values the "
        "run derives from them are comments"
    )
    return "\n".join([head, *lines]) + "\n"


@commands.command()
def plot(
    folders: Annotated[
        list[Path],
        typer.Argument(
            help="Results folders: one output of `reproduce` (redraws Fig. 7-17 and the "
            "report), or one or more of `run` (one: draws overview.png in it; several: overlaid "
            "in one overview written to --out). Nothing is simulated."
        ),
    ],
    out_file: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Where to write the overview of the `run` folders (.png, .pdf or "
            ".svg); needed for several folders.",
        ),
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Replace an existing --out file.")] = False,
) -> None:
    """Redraw figures from saved results, without simulating."""
    from rlv_takeoff.files.results import ResultsError, load_results
    from rlv_takeoff.views.figures import draw, overview

    for folder in folders:
        if not folder.is_dir():
            fail(f"{folder}: {'not a folder' if folder.exists() else 'no such folder'}")
    if len(folders) == 1 and not (folders[0] / "metrics.json").is_file():
        if out_file is not None:
            fail("--out is for the overview of `run` folders only")
        _redraw_paper(folders[0])
        return
    if out_file is None and len(folders) > 1:
        fail(f"{len(folders)} folders are overlaid in one figure: give --out FILE.png")
    target = out_file or folders[0] / "overview.png"
    if out_file is not None:
        _check_image(out_file, force)
    labels = [f.resolve().name for f in folders]
    if len(set(labels)) < len(labels):
        labels = [str(f) for f in folders]
    try:
        runs = {label: load_results(f) for label, f in zip(labels, folders, strict=True)}
        draw(overview(runs), runs).savefig(target, dpi=100)
    except ResultsError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{target}: cannot write it: {exc.strerror}")
    out.print(f"drew {target}")


def _check_image(path: Path, force: bool) -> None:
    if path.suffix.lower() not in (".png", ".pdf", ".svg"):
        fail(f"{path}: give a .png, .pdf or .svg file")
    if not path.parent.is_dir():
        fail(f"{path.parent}: no such folder")
    if path.is_dir() or (path.exists() and not force):
        fail(
            f"{path}: exists; choose another --out"
            + ("" if path.is_dir() else " or add --force to replace it")
        )


def _redraw_paper(folder: Path) -> None:
    from rlv_takeoff.cli.reproduce import figures_and_report, load_folder
    from rlv_takeoff.files.results import ResultsError
    from rlv_takeoff.views.figures import required_scenarios

    try:
        runs = load_folder(folder)
    except ResultsError as exc:
        fail(str(exc))
    missing = sorted(set(required_scenarios()) - set(runs))
    if missing:
        fail(
            f"{folder}: not a results folder of `run` or `reproduce` (missing {', '.join(missing)})"
        )
    paths, report = figures_and_report(runs, folder)
    out.print(f"redrew {len(paths)} figures in {folder / 'figures'}; report: {report}")
