"""The ``rlv-takeoff`` command line (typer + rich). Every user mistake is one line on stderr
and exit code 2; a run that fails (tail strike, excursion, divergence) is a result, not a
crash, and ``run`` exits 1 for it; Ctrl-C is one line and exit code 130."""

from __future__ import annotations

import json
import tomllib
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, NoReturn

import tomli_w
import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table
from typer.core import TyperGroup
from typer.core import _click as click

from rlv_takeoff import __version__
from rlv_takeoff.cli.reproduce import (
    DISPERSION_RUNS,
    ENVELOPE_POINTS,
    figures_and_report,
    load_folder,
    reproduce_paper,
    reproduce_steps,
)
from rlv_takeoff.config import (
    ConfigError,
    Scenario,
    Vehicle,
    builtin_names,
    load_scenario,
    override,
)
from rlv_takeoff.config.consistency import filled
from rlv_takeoff.core.entry import COMPILE_TIME, interruptible
from rlv_takeoff.design.nominal import DesignError, rotation_speed
from rlv_takeoff.files.results import (
    KINDS,
    OutputPathError,
    ResultsError,
    RunResults,
    check_output,
    load_results,
    write_results,
)
from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies.benchmark import check_output as check_bench_output
from rlv_takeoff.studies.benchmark import run_benchmark, write_json
from rlv_takeoff.studies.comparison import DISPERSION_RUNS as BASELINE_RUNS
from rlv_takeoff.studies.comparison import compare, write_baselines
from rlv_takeoff.studies.comparison import select as select_controllers
from rlv_takeoff.studies.comparison import summary_markdown as baseline_summary
from rlv_takeoff.studies.envelope import (
    DEFAULT_POINTS,
    SUMMARY,
    VERDICT_HEADER,
    check_points,
    findings,
    select,
    sweep,
    verdict_cells,
    verdicts,
    write_envelope,
)
from rlv_takeoff.studies.field_length import (
    CONDITIONS,
    field_length,
    summary_lines,
    write_field_length,
)
from rlv_takeoff.studies.field_length import DEFAULT_POINTS as FIELD_POINTS
from rlv_takeoff.views.figures import FIGURES, draw, overview, required_scenarios
from rlv_takeoff.views.report import SUMMARY_KEYS, format_value, summary_rows


class _Root(TyperGroup):
    """The command group: a mistake in the options or arguments of any command (campaign's
    too, as they are parsed within this group's invocation) is one line and exit 2 like every
    other mistake (click would print three), and a Ctrl-C that escapes a command, or comes while
    the options are read, is one line too (typer would exit 130 silently)."""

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
        with interruptible():
            yield
    except click.exceptions.NoArgsIsHelpError:  # the help, shown for no arguments
        raise
    except click.exceptions.UsageError as exc:
        _fail(_usage(exc))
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
err = Console(stderr=True, highlight=False, markup=False, soft_wrap=True)
# tables stay readable when the output is a file or a pipe (rich would fold them to 80 columns)
out = Console(highlight=False, markup=False, width=None if Console().is_terminal else 160)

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


def _force_help(kind: str) -> str:
    """The help of ``--force`` of the command that writes ``kind`` folders (``KINDS``)."""
    others = ", ".join(f"`{'analyse' if k == 'analysis' else k}`" for k in KINDS if k != kind)
    return (
        f"Also replace a folder that another command wrote ({others}), or a `run` or "
        "`reproduce` folder of an older version (one without manifest.json). A folder that "
        "holds anything this tool did not write is never replaced."
    )


def _fail(message: str) -> NoReturn:
    err.print(f"error: {message}")
    raise typer.Exit(2)


def _version(value: bool) -> None:
    if value:
        out.print(f"rlv-takeoff {__version__}")
        raise typer.Exit()


def parse_overrides(items: list[str] | None) -> list[tuple[str, Any]]:
    """KEY=VALUE strings into (dotted key, value); the value is read as a TOML value, or taken
    as a plain string if it is not one."""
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


def _load(scenario: str, overrides: list[str] | None) -> tuple[Scenario, Vehicle]:
    try:
        return load_scenario(scenario, parse_overrides(overrides), via="--set")
    except ConfigError as exc:
        _fail(str(exc))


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


def _identity(path: Path) -> tuple[int, int] | None:
    try:
        stat = path.stat()
    except OSError:
        return None
    return stat.st_dev, stat.st_ino


@contextmanager
def _writing(out_dir: Path, kind: str, force: bool) -> Iterator[None]:
    """Check ``out_dir`` (as a ``kind`` folder) before the work starts: a path that must not be
    written is one line and exit 2. Ctrl-C is one line and exit 130 that says whether the
    results were written: a folder swapped into place is a new folder, with a new inode."""
    before = _identity(out_dir)
    try:
        check_output(out_dir, kind=kind, force=force)
        with interruptible():
            yield
    except OutputPathError as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        if _identity(out_dir) != before:
            err.print(f"interrupted after the results were written to {out_dir}")
        else:
            err.print(f"interrupted: nothing written; {out_dir} is unchanged")
        raise typer.Exit(130) from None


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


@app.command()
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
    force: Annotated[bool, typer.Option("--force", help=_force_help("run"))] = False,
) -> None:
    """Run one scenario and write its results folder. Exits 1 if the takeoff fails."""
    sc, vehicle = _load(scenario, overrides)
    with _writing(out_dir, "run", force):
        try:
            result = simulate(sc, vehicle)
        except ConfigError as exc:  # found only once the nominal is designed (V1 above V_R)
            _fail(str(exc))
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
    return f"closed loop, TLC guidance, pitch {c.pitch}, lateral {c.lateral}{attitude}"


@app.command()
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
    force: Annotated[bool, typer.Option("--force", help=_force_help("reproduce"))] = False,
) -> None:
    """Reproduce the paper: every scenario, figures 7-17, a dispersion campaign, the envelope,
    a report."""
    if envelope_points:
        try:
            check_points(envelope_points)
        except ValueError as exc:
            _fail(str(exc).replace("--points", "--envelope-points"))
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
    )
    with _writing(out_dir, "reproduce", force):
        with Progress(*columns, console=err, transient=False) as bar:
            task = bar.add_task("simulating", total=reproduce_steps())
            runs = reproduce_paper(
                out_dir,
                t_end_s=t_end,
                csv=csv,
                force=force,
                campaign_runs=campaign_runs,
                envelope_points=envelope_points,
                progress=lambda done: bar.update(task, advance=1, description=done),
            )
        _summary(runs)
        out.print(
            f"{len(FIGURES)} figures in {out_dir / 'figures'}; report: {out_dir / 'report.html'}"
        )


@app.command()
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
    force: Annotated[bool, typer.Option("--force", help=_force_help("envelope"))] = False,
) -> None:
    """The flight envelope: each row's key swept alone from the nominal over the range the
    takeoff must succeed over. Exits 1 if a point fails."""
    try:
        chosen = select(rows)
        check_points(points)
    except ValueError as exc:
        _fail(str(exc))
    columns = (
        TextColumn("envelope"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[failed]} failed"),
        TimeElapsedColumn(),
    )
    with _writing(out_dir, "envelope", force):
        with Progress(*columns, console=err, transient=False) as bar:
            task = bar.add_task("envelope", total=None, failed=0)
            table = sweep(
                chosen,
                points,
                workers=workers,
                progress=lambda done, total, failed: bar.update(
                    task, completed=done, total=total, failed=failed
                ),
            )
        write_envelope(table, out_dir, force=force)
        verdict = Table(*VERDICT_HEADER, title="the envelope")
        for cells in verdict_cells(table):
            verdict.add_row(*cells)
        out.print(verdict)
        out.print(findings(table)[0])
        out.print(f"envelope in {out_dir}")
        rows_done = verdicts(table)
        failing = [v.row for v in rows_done if not v.passes]
        if failing:
            err.print(
                f"error: the envelope is not met: {len(failing)} of {len(rows_done)} rows fail "
                f"({', '.join(failing)}); summary in {out_dir / SUMMARY}"
            )
            raise typer.Exit(1)


@app.command(name="field-length")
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
    force: Annotated[bool, typer.Option("--force", help=_force_help("field-length"))] = False,
) -> None:
    """Takeoff field length (FAR 25.109, 25.113, 25.149(e)): accelerate-stop and accelerate-go
    distances against V1 for an engine failing at V_EF, the all-engines distance x 1.15, the
    balanced V1 and field length, V_MCG; dry and wet runway (docs/field-length.md)."""
    conditions = {"dry": ("dry",), "wet": ("wet",), "both": CONDITIONS}.get(runway)
    if conditions is None:
        _fail(f"--runway {runway}: expected dry, wet or both")
    sc, vehicle = _load(scenario, overrides)
    columns = (TextColumn("field length"), TextColumn("{task.completed} runs"), TimeElapsedColumn())
    with _writing(out_dir, "field-length", force):
        with Progress(*columns, console=err, transient=False) as bar:
            task = bar.add_task("field length", total=None)
            try:
                result = field_length(
                    sc,
                    vehicle,
                    conditions=conditions,
                    points=points,
                    progress=lambda n: bar.update(task, completed=n),
                )
            except ValueError as exc:
                _fail(str(exc))
        write_field_length(result, out_dir, force=force)
        for line in summary_lines(result):
            out.print(line)
        out.print(f"field length in {out_dir}")


@app.command()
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
    force: Annotated[bool, typer.Option("--force", help=_force_help("baselines"))] = False,
) -> None:
    """The controllers side by side: every pitch and lateral law on the paper's cases, the
    ends of the envelope's rows and the first cases of paper-dispersion (docs/controllers.md)."""
    try:
        chosen = select_controllers(names)
    except ValueError as exc:
        _fail(str(exc))
    columns = (TextColumn("baselines"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with _writing(out_dir, "baselines", force):
        with Progress(*columns, console=err, transient=False) as bar:
            task = bar.add_task("baselines", total=None)
            table = compare(
                chosen,
                dispersion_runs=dispersion_runs,
                progress=lambda done, total: bar.update(task, completed=done, total=total),
            )
        write_baselines(table, out_dir, force=force)
        out.print(baseline_summary(table))
        out.print(f"baselines in {out_dir}")


@app.command()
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
    force: Annotated[bool, typer.Option("--force", help=_force_help("analysis"))] = False,
) -> None:
    """Loop analysis of the paper's laws along the run: gain, phase and delay margins at every
    crossing, Bode plots at the rotation, lift-off and climb, step responses
    (docs/analysis.md)."""
    from rlv_takeoff.analysis.lti import law
    from rlv_takeoff.studies.loop_analysis import analyse as analyse_run
    from rlv_takeoff.studies.loop_analysis import write_analysis

    sc, vehicle = _load(scenario, overrides)
    chosen = controllers or [sc.control.pitch, "lateral-mpc"]
    try:
        for name in chosen:
            law(name)
    except ValueError as exc:
        _fail(f"--controller: {exc}")
    columns = (TextColumn("analysis"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with _writing(out_dir, "analysis", force):
        result = simulate(sc, vehicle)
        with Progress(*columns, console=err, transient=False) as bar:
            task = bar.add_task("analysis", total=len(chosen))
            try:
                found = analyse_run(
                    result, chosen, progress=lambda done, _: bar.update(task, completed=done)
                )
            except ValueError as exc:
                _fail(f"{scenario}: {exc}")
        write_analysis(found, out_dir, force=force)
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


@app.command(name="list")
def list_scenarios() -> None:
    """List the built-in scenarios and campaigns with their descriptions."""
    from rlv_takeoff.studies.campaign.spec import builtin_specs, load_spec

    table = Table("scenario", "description")
    for name in builtin_names():
        sc, _ = load_scenario(name)
        table.add_row(name, sc.description)
    out.print(table)
    campaigns = Table("campaign (rlv-takeoff campaign run NAME)", "description")
    for name in builtin_specs():
        campaigns.add_row(name, load_spec(name).spec.description)
    out.print(campaigns)


@app.command(name="show-config")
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
    sc, veh = _load(scenario, overrides)
    if vehicle:
        typer.echo(tomli_w.dumps(veh.model_dump(mode="json")), nl=False)
        return
    try:
        derived = derived_values(sc, veh)
    except DesignError as exc:
        _fail(f"{scenario}: nominal design: {exc}")
    sc = override(sc, vehicle={"base": "default", **veh.model_dump()})
    data = sc.model_dump(mode="json", exclude_none=True)
    data["vehicle"] = data.pop("vehicle")  # the scenario first, the long vehicle last
    typer.echo(with_comments(tomli_w.dumps(data), derived), nl=False)


def derived_values(sc: Scenario, veh: Vehicle) -> dict[str, tuple[Any, str]]:
    """The values a run derives from the inputs where a key is not given: dotted key ->
    (value, where it comes from)."""
    full = filled(sc, veh)
    given = {
        "initial.pitch_deg": (
            sc.initial.pitch_deg,
            full.initial.pitch_deg,
            "the three-wheel attitude, vehicle.gear.pitch_ground_deg",
        ),
        "initial.psi_V_deg": (sc.initial.psi_V_deg, full.initial.psi_V_deg, "initial.yaw_deg"),
        "initial.throttle": (
            sc.initial.throttle,
            full.initial.throttle,
            "control.throttle.y[0]" if sc.control.mode == "open-loop" else "nominal.throttle",
        ),
        "mass.m_kg": (sc.mass.m_kg, full.mass.m_kg, "vehicle.mass.m_kg"),
        "mass.J_kgm2": (sc.mass.J_kgm2, full.mass.J_kgm2, "vehicle.mass.J_kgm2"),
    }
    if sc.control.mode == "closed-loop" and sc.nominal.V_R_mps is None:
        V_R = rotation_speed(sc, veh)
        given["nominal.V_R_mps"] = (
            None,
            V_R,
            f"nominal.V_R_margin = {sc.nominal.V_R_margin} x the nose-lift authority speed",
        )
        if sc.decision.V1_mps is None:
            given["decision.V1_mps"] = (None, V_R, "V_R")
    return {key: (value, why) for key, (own, value, why) in given.items() if own is None}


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


@app.command()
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
    for folder in folders:
        if not folder.is_dir():
            _fail(f"{folder}: {'not a folder' if folder.exists() else 'no such folder'}")
    if len(folders) == 1 and not (folders[0] / "metrics.json").is_file():
        if out_file is not None:
            _fail("--out is for the overview of `run` folders only")
        _redraw_paper(folders[0])
        return
    if out_file is None and len(folders) > 1:
        _fail(f"{len(folders)} folders are overlaid in one figure: give --out FILE.png")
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
        _fail(str(exc))
    except OSError as exc:
        _fail(f"{target}: cannot write it: {exc.strerror}")
    out.print(f"drew {target}")


def _check_image(path: Path, force: bool) -> None:
    if path.suffix.lower() not in (".png", ".pdf", ".svg"):
        _fail(f"{path}: give a .png, .pdf or .svg file")
    if not path.parent.is_dir():
        _fail(f"{path.parent}: no such folder")
    if path.is_dir() or (path.exists() and not force):
        _fail(
            f"{path}: exists; choose another --out"
            + ("" if path.is_dir() else " or add --force to replace it")
        )


def _redraw_paper(folder: Path) -> None:
    try:
        runs = load_folder(folder)
    except ResultsError as exc:
        _fail(str(exc))
    missing = sorted(set(required_scenarios()) - set(runs))
    if missing:
        _fail(
            f"{folder}: not a results folder of `run` or `reproduce` (missing {', '.join(missing)})"
        )
    paths, report = figures_and_report(runs, folder)
    out.print(f"redrew {len(paths)} figures in {folder / 'figures'}; report: {report}")


@app.command()
def bench(
    out_file: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Also write the measurements as JSON to this file: a new one, or one "
            "that `bench` wrote before (`make bench`: benchmarks/results.json). Without it "
            "nothing is written.",
        ),
    ] = None,
    runs: Annotated[
        int,
        typer.Option(
            min=5, help="Timed runs of each case (after a warm-up); medians are reported."
        ),
    ] = 20,
    cold: Annotated[
        bool,
        typer.Option(
            "--cold/--no-cold",
            help=f"Also time a first compilation with an empty cache ({COMPILE_TIME}).",
        ),
    ] = True,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an --out file that `bench` did not write.")
    ] = False,
) -> None:
    """Measure the speed of the closed loop, side by side with JSBSim (install the `bench`
    extra for it), and print one table."""
    if out_file is None and force:
        _fail("--force replaces an --out file: give --out FILE.json")
    try:
        if out_file is not None:
            check_bench_output(out_file, force=force)
    except OutputPathError as exc:
        _fail(str(exc))
    with err.status("benchmarking") as status:
        results = run_benchmark(
            runs, cold=cold, progress=lambda what: status.update(f"benchmarking: {what}")
        )
    out.print(benchmark_table(results))
    if out_file is None:
        return
    try:
        write_json(results, out_file)
    except OSError as exc:
        _fail(f"{out_file}: cannot write it: {exc.strerror}")
    out.print(f"measurements in {out_file}")


def benchmark_table(r: dict[str, Any]) -> Table:
    """The one table of `bench`."""
    table = Table(
        "measurement",
        "value",
        title="rlv-takeoff speed (nominal: brake release to "
        "500 m, TLC + IMPC + lateral MPC, logging on)",
    )
    ms = 1e3
    rows = [
        (
            "closed-loop run, median [ms]",
            f"{r['nominal_wall_s_median'] * ms:.2f} "
            f"(min {r['nominal_wall_s_min'] * ms:.2f}, max {r['nominal_wall_s_max'] * ms:.2f}, "
            f"{r['nominal_runs']} runs)",
        ),
        ("simulated time [s] / steps", f"{r['nominal_sim_time_s']:.1f} / {r['nominal_steps']}"),
        ("real-time factor", f"{r['nominal_real_time_factor']:.0f}"),
        ("integration steps per second", f"{r['nominal_steps_per_s']:.3g}"),
        ("simulate() incl. nominal design [ms]", f"{r['simulate_wall_s_median'] * ms:.1f}"),
        ("logging at every step vs off", f"+{r['logging_overhead'] * 100:.0f} %"),
        ("new process to first result, warm cache [s]", f"{r['startup_s']:.2f}"),
        ("peak memory of that process [MiB]", f"{r['peak_memory_MiB']:.0f}"),
    ]
    for case, c in r.get("cmpc", {}).items():
        rows.append(
            (
                f"cmpc / impc, {case}",
                f"{c['ratio']:.2f}, minima {c['ratio_of_minima']:.2f} "
                f"({c['cmpc_wall_s_median'] * ms:.1f} / "
                f"{c['impc_wall_s_median'] * ms:.1f} ms; {c['ticks_solved']} ticks solved, "
                f"{c['extra_s_per_tick_solved'] * 1e6:.1f} us more each)",
            )
        )
    if "first_compilation_s" in r:
        rows.append(("first result with an empty cache [s]", f"{r['first_compilation_s']:.1f}"))
    if r.get("jsbsim"):
        for name, j in r["jsbsim"].items():
            rows.append(
                (
                    f"JSBSim {name}: real-time factor",
                    f"{j['real_time_factor']:.0f} ({j['sim_time_s']:.0f} s in "
                    f"{j['wall_s_median'] * ms:.0f} ms)",
                )
            )
        rows.append(("ours / JSBSim real-time factor", f"{r['ratio_vs_jsbsim']:.1f}"))
    else:
        rows.append(("JSBSim", "not installed (pip install -e '.[bench]')"))
    for name, value in rows:
        table.add_row(name, value)
    return table


def _summary(runs: dict[str, RunResults]) -> None:
    table = Table(title="metrics")
    table.add_column("scenario", no_wrap=True)
    for _, label in SUMMARY_KEYS:
        table.add_column(label, justify="right")
    for row in summary_rows(runs):
        table.add_row(*row)
    out.print(table)


from rlv_takeoff.cli.campaign import campaign_app  # noqa: E402 - the sub-app, registered last

app.add_typer(campaign_app, name="campaign")


def main() -> None:
    """The ``rlv-takeoff`` entry point."""
    app()
