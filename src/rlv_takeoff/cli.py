"""The ``rlv-takeoff`` command line (typer + rich). Every user mistake is one line on stderr
and exit code 2; a run that fails (tail strike, excursion, divergence) is a result, not a
crash, and ``run`` exits 1 for it."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Annotated, Any

import tomli_w
import typer
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from . import __version__
from .benchmark import run_benchmark, write_json
from .config import ConfigError, Scenario, Vehicle, builtin_names, load_scenario
from .paper import PAPER_SCENARIOS
from .plots import FigureSpec, Panel, Series, draw, required_scenarios
from .report import SUMMARY_KEYS, format_value, summary_rows
from .reproduce import figures_and_report, load_folder, run_scenarios
from .results import ResultsError, RunResults, load_results, write_results
from .simulate import simulate

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Simulate, guide and control the autonomous horizontal takeoff of a "
                       "reusable launch vehicle (6-DOF, TLC guidance, MPC/IMPC).")
err = Console(stderr=True, highlight=False, markup=False, soft_wrap=True)
# tables stay readable when the output is a file or a pipe (rich would fold them to 80 columns)
out = Console(highlight=False, markup=False, width=None if Console().is_terminal else 160)

ScenarioArg = Annotated[str, typer.Argument(
    help="A built-in scenario name (see `rlv-takeoff list`) or a scenario TOML file.")]
SetOption = Annotated[list[str] | None, typer.Option(
    "--set", "-s", metavar="KEY=VALUE",
    help="Override one scenario key, dotted as in the TOML file, e.g. --set uncertainty.lift=0.9 "
         "or --set control.pitch=mpc; validated like the file. Repeatable.")]


def _fail(message: str) -> None:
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
        return load_scenario(scenario, parse_overrides(overrides))
    except ConfigError as exc:
        _fail(str(exc))


@app.callback()
def _root(
    version: Annotated[bool, typer.Option("--version", callback=_version, is_eager=True,
                                          help="Print the version and exit.")] = False,
) -> None:
    """Simulate, guide and control the autonomous horizontal takeoff of a reusable launch
    vehicle (6-DOF, TLC guidance, MPC/IMPC)."""


@app.command()
def run(
    scenario: ScenarioArg,
    out_dir: Annotated[Path, typer.Option(
        "--out", "-o", help="Results folder to write: timeseries.csv and .parquet, events.json, "
                            "metrics.json, config.json, and nominal.csv for the closed loop. "
                            "Replaced if it exists.")],
    overrides: SetOption = None,
) -> None:
    """Run one scenario and write its results folder. Exits 1 if the takeoff fails."""
    sc, vehicle = _load(scenario, overrides)
    result = simulate(sc, vehicle)
    write_results(result, out_dir)
    m = result.metrics
    table = Table(title=f"{sc.name}: {'success' if m['success'] else 'FAILED'}",
                  show_header=False)
    for key in ("failure_reason", "V_rotation_mps", "t_liftoff_s", "V_liftoff_mps",
                "X_liftoff_m", "t_H_safe_s", "max_pitch_deg", "max_abs_Y_ground_m",
                "H_rms_error_m", "fuel_used_kg"):
        if key in m:
            table.add_row(key, format_value(m[key]))
    out.print(table)
    out.print(f"results in {out_dir}")
    if not m["success"]:
        raise typer.Exit(1)


@app.command()
def reproduce(
    out_dir: Annotated[Path, typer.Option(
        "--out", "-o", help="Folder for the per-scenario results, figures/fig07.png ... "
                            "fig17.png and report.html.")] = Path("results"),
    t_end: Annotated[float | None, typer.Option(
        "--t-end", min=0.1, help="Cap the simulated time of every scenario [s] (a quick, "
                                 "reduced run; the runs then end early).")] = None,
) -> None:
    """Reproduce the paper: run every paper scenario, draw Fig. 7-17, write report.html."""
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TimeElapsedColumn())
    with Progress(*columns, console=err, transient=False) as bar:
        task = bar.add_task("simulating", total=len(PAPER_SCENARIOS))
        runs = run_scenarios(out_dir, t_end_s=t_end,
                             progress=lambda name: bar.update(task, advance=1,
                                                              description=f"simulated {name}"))
        fig_task = bar.add_task("drawing figures and the report", total=1)
        paths, report = figures_and_report(runs, out_dir)
        bar.update(fig_task, advance=1)
    _summary(runs)
    out.print(f"{len(paths)} figures in {out_dir / 'figures'}; report: {report}")


@app.command(name="list")
def list_scenarios() -> None:
    """List the built-in scenarios with their descriptions."""
    table = Table("scenario", "description")
    for name in builtin_names():
        sc, _ = load_scenario(name)
        table.add_row(name, sc.description)
    out.print(table)


@app.command(name="show-config")
def show_config(
    scenario: ScenarioArg,
    overrides: SetOption = None,
    vehicle: Annotated[bool, typer.Option(
        "--vehicle", help="Print the resolved vehicle instead of the scenario.")] = False,
) -> None:
    """Print the effective, fully resolved configuration as TOML (every default filled in)."""
    sc, veh = _load(scenario, overrides)
    data = (veh if vehicle else sc).model_dump(mode="json", exclude_none=True)
    typer.echo(tomli_w.dumps(data), nl=False)


@app.command()
def plot(
    folder: Annotated[Path, typer.Argument(
        help="A results folder: the output of `reproduce` (redraws Fig. 7-17 and the report) "
             "or of `run` (draws overview.png). Nothing is simulated.")],
) -> None:
    """Redraw figures from saved results, without simulating."""
    try:
        if (folder / "metrics.json").is_file():
            run_ = load_results(folder)
            fig = draw(_overview(run_), {"run": run_})
            fig.savefig(folder / "overview.png", dpi=100)
            out.print(f"drew {folder / 'overview.png'}")
            return
        runs = load_folder(folder)
    except ResultsError as exc:
        _fail(str(exc))
    missing = sorted(set(required_scenarios()) - set(runs))
    if not folder.is_dir() or missing:
        _fail(f"{folder}: not a results folder of `run` or `reproduce`"
              + (f" (missing {', '.join(missing)})" if folder.is_dir() else ""))
    paths, report = figures_and_report(runs, folder)
    out.print(f"redrew {len(paths)} figures in {folder / 'figures'}; report: {report}")


@app.command()
def bench(
    out_file: Annotated[Path, typer.Option(
        "--out", "-o", help="Where to write the measurements as JSON.")] = Path(
        "benchmarks/results.json"),
    runs: Annotated[int, typer.Option(min=5, help="Timed runs of each case (after a "
                                                  "warm-up); medians are reported.")] = 20,
    cold: Annotated[bool, typer.Option(
        "--cold/--no-cold", help="Also time a first compilation with an empty cache "
                                 "(about a minute).")] = True,
) -> None:
    """Measure the speed of the closed loop, side by side with JSBSim (install the `bench`
    extra for it), and print one table."""
    with err.status("benchmarking") as status:
        results = run_benchmark(runs, cold=cold,
                                progress=lambda what: status.update(f"benchmarking: {what}"))
    write_json(results, out_file)
    out.print(benchmark_table(results))
    out.print(f"measurements in {out_file}")


def benchmark_table(r: dict[str, Any]) -> Table:
    """The one table of `bench`."""
    table = Table("measurement", "value", title="rlv-takeoff speed (nominal: brake release to "
                                                "500 m, TLC + IMPC + lateral MPC, logging on)")
    ms = 1e3
    rows = [
        ("closed-loop run, median [ms]", f"{r['nominal_wall_s_median'] * ms:.2f} "
         f"(min {r['nominal_wall_s_min'] * ms:.2f}, max {r['nominal_wall_s_max'] * ms:.2f}, "
         f"{r['nominal_runs']} runs)"),
        ("simulated time [s] / steps", f"{r['nominal_sim_time_s']:.1f} / {r['nominal_steps']}"),
        ("real-time factor", f"{r['nominal_real_time_factor']:.0f}"),
        ("integration steps per second", f"{r['nominal_steps_per_s']:.3g}"),
        ("simulate() incl. nominal design [ms]", f"{r['simulate_wall_s_median'] * ms:.1f}"),
        ("logging at every step vs off", f"+{r['logging_overhead'] * 100:.0f} %"),
        ("new process to first result, warm cache [s]", f"{r['startup_s']:.2f}"),
        ("peak memory of that process [MiB]", f"{r['peak_memory_MiB']:.0f}"),
    ]
    if "first_compilation_s" in r:
        rows.append(("first result with an empty cache [s]", f"{r['first_compilation_s']:.1f}"))
    if r.get("jsbsim"):
        for name, j in r["jsbsim"].items():
            rows.append((f"JSBSim {name}: real-time factor",
                         f"{j['real_time_factor']:.0f} ({j['sim_time_s']:.0f} s in "
                         f"{j['wall_s_median'] * ms:.0f} ms)"))
        rows.append(("ours / JSBSim real-time factor", f"{r['ratio_vs_jsbsim']:.1f}"))
    else:
        rows.append(("JSBSim", "not installed (pip install -e '.[bench]')"))
    for name, value in rows:
        table.add_row(name, value)
    return table


def _overview(run_: RunResults) -> FigureSpec:
    def s(column: str, label: str) -> Series:
        return Series("run", column, label)

    name = run_.config["scenario"]["name"]
    return FigureSpec(0, f"{name}: overview", (
        Panel("H [m]", (s("H_m", "H"),)), Panel("V [m/s]", (s("V_mps", "V"),)),
        Panel("angles [deg]", (s("alpha_deg", "alpha"), s("pitch_deg", "pitch"),
                               s("theta_deg", "theta"))),
        Panel("Y [m]", (s("Y_m", "Y"),)),
        Panel("deflection [deg]", (s("delta_e_deg", "elevator"), s("delta_r_deg", "rudder"),
                                   s("delta_a_deg", "aileron"),
                                   s("delta_nw_deg", "nose wheel"))),
        Panel("gear load [kN]", (s("P_n_N", "P_n"), s("P_ml_N", "P_ml"),
                                 s("P_mr_N", "P_mr")))))


def _summary(runs: dict[str, RunResults]) -> None:
    table = Table(title="metrics")
    table.add_column("scenario", no_wrap=True)
    for _, label in SUMMARY_KEYS:
        table.add_column(label, justify="right")
    for row in summary_rows(runs):
        table.add_row(*row)
    out.print(table)


def main() -> None:
    app()
