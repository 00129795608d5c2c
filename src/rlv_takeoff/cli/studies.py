"""The commands of the studies over many runs, each into its own folder: ``envelope``,
``field-length``, ``baselines`` (the controllers side by side) and ``analyse`` (loop
analysis)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from rlv_takeoff.cli.common import (
    ScenarioArg,
    SetOption,
    err,
    fail,
    force_help,
    group,
    load,
    out,
    progress,
    writing,
)
from rlv_takeoff.studies.comparison import DISPERSION_RUNS as BASELINE_RUNS
from rlv_takeoff.studies.envelope import DEFAULT_POINTS
from rlv_takeoff.studies.field_length import DEFAULT_POINTS as FIELD_POINTS

commands = group()
ORDER = 20  # its place in `rlv-takeoff --help`


@commands.command()
def envelope(
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="The envelope folder to write: envelope.parquet (one row per run), "
            "figures/*.png, summary.md, manifest.json. An existing folder is replaced "
            "only if this tool wrote it and it holds nothing else.",
        ),
    ],
    points: Annotated[
        int,
        typer.Option(
            "--points", help="Points per row, odd: both ends of its range and the middle."
        ),
    ] = DEFAULT_POINTS,
    rows: Annotated[
        str | None,
        typer.Option(
            "--rows",
            metavar="ROW,ROW",
            help="Sweep only these rows (docs/envelope.md), e.g. "
            "uncertainty.lift,crosswind-steady; default: every row.",
        ),
    ] = None,
    workers: Annotated[
        int,
        typer.Option(
            min=0,
            help="Worker processes (0: in this process, the fastest for a few hundred runs; "
            "N: each run is stopped at the time limit).",
        ),
    ] = 0,
    force: Annotated[bool, typer.Option("--force", help=force_help("envelope"))] = False,
) -> None:
    """The flight envelope: each row's key swept alone from the nominal over the range the
    takeoff must succeed over. Exits 1 if a point fails."""
    from rlv_takeoff.studies import envelope as study

    try:
        chosen = study.select(rows)
        study.check_points(points)
    except ValueError as exc:
        fail(str(exc))
    with writing(out_dir, "envelope", force):
        with progress("envelope", failures=True) as tell:
            table = study.sweep(chosen, points, workers=workers, progress=tell)
        study.write_envelope(table, out_dir, force=force)
        verdict = Table(*study.VERDICT_HEADER, title="the envelope")
        for cells in study.verdict_cells(table):
            verdict.add_row(*cells)
        out.print(verdict)
        out.print(study.findings(table)[0])
        out.print(f"envelope in {out_dir}")
        rows_done = study.verdicts(table)
        failing = [v.row for v in rows_done if not v.passes]
        if failing:
            err.print(
                f"error: the envelope is not met: {len(failing)} of {len(rows_done)} rows fail "
                f"({', '.join(failing)}); summary in {out_dir / study.SUMMARY}"
            )
            raise typer.Exit(1)


@commands.command(name="field-length")
def field_length_command(
    scenario: ScenarioArg,
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="The folder to write: field-length.parquet (one row per V_EF and runway), "
            "field-length.json (the balanced V1, field lengths, V_MCG), field-length.png, "
            "manifest.json. An existing folder is replaced only if this tool wrote it and "
            "it holds nothing else.",
        ),
    ],
    overrides: SetOption = None,
    runway: Annotated[
        str,
        typer.Option("--runway", metavar="dry|wet|both", help="The runway conditions to compute."),
    ] = "both",
    points: Annotated[
        int,
        typer.Option("--points", min=3, max=41, help="V_EF values swept per runway condition."),
    ] = FIELD_POINTS,
    force: Annotated[bool, typer.Option("--force", help=force_help("field-length"))] = False,
) -> None:
    """Takeoff field length (FAR 25.109, 25.113, 25.149(e)): accelerate-stop and accelerate-go
    distances against V1 for an engine failing at V_EF, the all-engines distance x 1.15, the
    balanced V1 and field length, V_MCG; dry and wet runway (docs/field-length.md)."""
    from rlv_takeoff.studies import field_length as study

    conditions = {"dry": ("dry",), "wet": ("wet",), "both": study.CONDITIONS}.get(runway)
    if conditions is None:
        fail(f"--runway {runway}: expected dry, wet or both")
    sc, vehicle = load(scenario, overrides)
    with writing(out_dir, "field-length", force):
        with progress("field length", bar=False) as tell:
            try:
                result = study.field_length(
                    sc, vehicle, conditions=conditions, points=points, progress=tell
                )
            except ValueError as exc:
                fail(str(exc))
        study.write_field_length(result, out_dir, force=force)
        for line in study.summary_lines(result):
            out.print(line)
        out.print(f"field length in {out_dir}")


@commands.command()
def baselines(
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="The folder to write: baselines.parquet (one row per run), summary.md, "
            "baselines.png, manifest.json. An existing folder is replaced only if this tool "
            "wrote it and it holds nothing else.",
        ),
    ],
    names: Annotated[
        str | None,
        typer.Option(
            "--controllers",
            metavar="PITCH/LATERAL,...",
            help="Compare only these, e.g. impc/mpc,mpc/mpc; default: every controller.",
        ),
    ] = None,
    dispersion_runs: Annotated[
        int,
        typer.Option(
            "--dispersion-runs",
            min=0,
            help="Cases of the paper-dispersion campaign per controller.",
        ),
    ] = BASELINE_RUNS,
    force: Annotated[bool, typer.Option("--force", help=force_help("baselines"))] = False,
) -> None:
    """The controllers side by side: every pitch and lateral law on the paper's cases, the
    ends of the envelope's rows and the first cases of paper-dispersion (docs/controllers.md)."""
    from rlv_takeoff.studies import comparison as study

    try:
        chosen = study.select(names)
    except ValueError as exc:
        fail(str(exc))
    with writing(out_dir, "baselines", force):
        with progress("baselines") as tell:
            table = study.compare(chosen, dispersion_runs=dispersion_runs, progress=tell)
        study.write_baselines(table, out_dir, force=force)
        out.print(study.summary_markdown(table))
        out.print(f"baselines in {out_dir}")


@commands.command()
def analyse(
    scenario: ScenarioArg,
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="The analysis folder to write: margins.parquet (one row per point and loop), "
            "summary.json, bode.png, step.png, margins.png, manifest.json. An existing folder "
            "is replaced only if this tool wrote it and it holds nothing else.",
        ),
    ],
    controllers: Annotated[
        list[str] | None,
        typer.Option(
            "--controller",
            "-c",
            metavar="NAME",
            help="A registered law to analyse (docs/analysis.md), e.g. mpc, impc, "
            "lateral-mpc; repeatable. Default: the scenario's pitch law and lateral-mpc.",
        ),
    ] = None,
    overrides: SetOption = None,
    force: Annotated[bool, typer.Option("--force", help=force_help("analyse"))] = False,
) -> None:
    """Loop analysis of the paper's laws along the run: gain, phase and delay margins at every
    crossing, Bode plots at the rotation, lift-off and climb, step responses
    (docs/analysis.md)."""
    from rlv_takeoff.analysis.lti import law
    from rlv_takeoff.simulation import flight
    from rlv_takeoff.studies import loop_analysis as study
    from rlv_takeoff.views.report import format_value

    sc, vehicle = load(scenario, overrides)
    chosen = controllers or [sc.control.pitch, "lateral-mpc"]
    try:
        for name in chosen:
            law(name)
    except ValueError as exc:
        fail(f"--controller: {exc}")
    with writing(out_dir, "analysis", force):
        result = flight.simulate(sc, vehicle)
        with progress("analysis", len(chosen)) as tell:
            try:
                found = study.analyse(result, chosen, progress=tell)
            except ValueError as exc:
                fail(f"{scenario}: {exc}")
        study.write_analysis(found, out_dir, force=force)
        table = Table("loop", "GM lower", "GM upper", "PM nearest 0 [deg]", "DM least [s]")
        for loop, worst in found.summary["worst"].items():
            table.add_row(
                loop,
                *(
                    format_value(worst[key])
                    for key in ("GM_lower_max", "GM_upper_min", "PM_deg_min", "DM_s_min")
                ),
            )
        out.print(table)
        out.print(f"analysis in {out_dir}")
