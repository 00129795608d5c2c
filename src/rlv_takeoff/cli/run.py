"""``rlv-takeoff run`` (one scenario into a results folder) and ``rlv-takeoff reproduce`` (every
paper scenario, the studies, the figures and the report)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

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
from rlv_takeoff.cli.reproduce import DISPERSION_RUNS, ENVELOPE_POINTS

if TYPE_CHECKING:
    from rlv_takeoff.config import Scenario
    from rlv_takeoff.files.results import RunResults

commands = group()
ORDER = 10  # its place in `rlv-takeoff --help`

# the metrics in the table of `run`: the lift-off's always ("–" if it did not happen), the
# others where they were measured (the stop's after a rejected takeoff, say)
RUN_ROWS_ALWAYS = ("V_rotation_mps", "t_liftoff_s", "V_liftoff_mps", "X_liftoff_m")
RUN_ROWS = (
    *RUN_ROWS_ALWAYS,
    "X_stop_m",
    "t_H_safe_s",
    "max_pitch_deg",
    "max_abs_Y_ground_m",
    "H_rms_error_m",
    "fuel_used_kg",
)


@commands.command()
def run(
    scenario: ScenarioArg,
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="Results folder to write: timeseries.parquet (and .csv), "
            "events.json, metrics.json, config.json, manifest.json, and "
            "nominal.parquet (and .csv) for the closed loop. An existing folder "
            "is replaced only if this tool wrote it and it holds nothing "
            "else.",
        ),
    ],
    overrides: SetOption = None,
    csv: Annotated[
        bool, typer.Option("--csv/--no-csv", help="Also write the tables as CSV.")
    ] = True,
    force: Annotated[bool, typer.Option("--force", help=force_help("run"))] = False,
) -> None:
    """Run one scenario and write its results folder. Exits 1 if the takeoff fails."""
    from rlv_takeoff.config import ConfigError
    from rlv_takeoff.files.results import write_results
    from rlv_takeoff.simulation import flight
    from rlv_takeoff.studies.text import format_value

    sc, vehicle = load(scenario, overrides)
    with writing(out_dir, "run", force):
        try:
            result = flight.simulate(sc, vehicle)
        except ConfigError as exc:  # found only once the nominal is designed (V1 above V_R)
            fail(str(exc))
        out.print(f"{sc.name}: {flown_by(sc)}")  # the first line: what flew it
        write_results(result, out_dir, force=force, csv=csv)
        m = result.metrics
        outcome = m.get("outcome") or ("success" if m["success"] else "failure")
        table = Table(title=f"{sc.name}: {outcome}", show_header=False)
        if m.get("failure_reason"):
            table.add_row("failure_reason", m["failure_reason"])
        for key in RUN_ROWS:
            if m.get(key) is not None or (key in m and key in RUN_ROWS_ALWAYS):
                table.add_row(key, format_value(m[key]))
        out.print(table)
        out.print(f"results in {out_dir}")
        if outcome not in ("success", "completed", "stopped"):
            err.print(
                f"error: takeoff failed: {m.get('failure_reason') or outcome} "
                f"(results in {out_dir})"
            )
            raise typer.Exit(1)


def flown_by(sc: Scenario) -> str:
    """What flies ``sc``, in words: the first line of ``run``."""
    c = sc.control
    if c.mode == "open-loop":
        return (
            'open loop (control.mode = "open-loop", the default): the throttle and elevator '
            'schedules fly it, not the guidance and control; base = "nominal" in a scenario '
            "file starts from the paper's closed loop"
        )
    if c.mode == "nominal-program":
        return 'the nominal program (control.mode = "nominal-program")'
    attitude = ", ideal attitude" if c.attitude == "ideal" else ""
    pitch, lateral = (
        f"user {getattr(c.user, plane)}" if getattr(c, plane) == "user" else getattr(c, plane)
        for plane in ("pitch", "lateral")
    )
    return f"closed loop, TLC guidance, pitch {pitch}, lateral {lateral}{attitude}"


@commands.command()
def reproduce(
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="Folder for the per-scenario results, figures/fig07.png ... "
            "fig17.png and report.html; built beside it and swapped in at the "
            "end. An existing folder is replaced only if this tool wrote "
            "it and it holds nothing else.",
        ),
    ] = Path("results"),
    t_end: Annotated[
        float | None,
        typer.Option(
            "--t-end",
            min=0.1,
            help="Cap the simulated time of every scenario [s] (a quick, "
            "reduced run; the runs then end early).",
        ),
    ] = None,
    csv: Annotated[
        bool,
        typer.Option(
            "--csv",
            help="Also write every table as CSV (about 85 MB more); Parquet is always written.",
        ),
    ] = False,
    campaign_runs: Annotated[
        int,
        typer.Option(
            "--campaign-runs",
            min=0,
            help="Cases of the paper-dispersion campaign run into "
            "OUT/paper-dispersion for the report's last section "
            "(0: none; none with --t-end).",
        ),
    ] = DISPERSION_RUNS,
    envelope_points: Annotated[
        int,
        typer.Option(
            "--envelope-points",
            help="Points per row of the envelope swept into OUT/envelope for the report's "
            "section on it: odd, at least 3 (0: none; none with --t-end).",
        ),
    ] = ENVELOPE_POINTS,
    force: Annotated[bool, typer.Option("--force", help=force_help("reproduce"))] = False,
) -> None:
    """Reproduce the paper: every scenario, figures 7-17, a dispersion campaign, the envelope,
    a report."""
    from rlv_takeoff.cli import reproduce as job
    from rlv_takeoff.studies.envelope import check_points
    from rlv_takeoff.views.figures import FIGURES

    if envelope_points:
        try:
            check_points(envelope_points)
        except ValueError as exc:
            fail(str(exc).replace("--points", "--envelope-points"))
    with writing(out_dir, "reproduce", force):
        with progress("simulating", job.reproduce_steps(), by_step=True) as tell:
            runs = job.reproduce_paper(
                out_dir,
                t_end_s=t_end,
                csv=csv,
                force=force,
                campaign_runs=campaign_runs,
                envelope_points=envelope_points,
                progress=tell,
            )
        summary(runs)
        out.print(
            f"{len(FIGURES)} figures in {out_dir / 'figures'}; report: {out_dir / 'report.html'}"
        )


def summary(runs: dict[str, RunResults]) -> None:
    """The table of metrics of ``reproduce``: a row per scenario."""
    from rlv_takeoff.views.report import SUMMARY_KEYS, summary_rows

    table = Table(title="metrics")
    table.add_column("scenario", no_wrap=True)
    for _, label in SUMMARY_KEYS:
        table.add_column(label, justify="right")
    for row in summary_rows(runs):
        table.add_row(*row)
    out.print(table)
