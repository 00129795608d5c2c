"""The main job: run every paper scenario, write the results folders, draw figures 7-17 from
those folders, and write report.html; all of it built beside the output folder and swapped
into its place at the end."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from rlv_takeoff.config import load_scenario, override
from rlv_takeoff.files.results import RunResults, load_results, staged, write_results
from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies.comparison import compare, write_baselines
from rlv_takeoff.studies.envelope import sweep, write_envelope
from rlv_takeoff.studies.field_length import field_length, write_field_length
from rlv_takeoff.studies.paper import PAPER_SCENARIOS
from rlv_takeoff.views.figures import draw_all
from rlv_takeoff.views.report import (
    BASELINES,
    BEYOND_SCENARIOS,
    DISPERSION,
    ENVELOPE,
    FIELD_LENGTH,
    write_report,
)


def run_scenarios(
    out: Path,
    names: tuple[str, ...] = PAPER_SCENARIOS,
    t_end_s: float | None = None,
    csv: bool = False,
    progress: Callable[[str], None] | None = None,
) -> dict[str, RunResults]:
    """Simulate each built-in scenario into ``out/NAME`` (with CSV copies if ``csv``) and read
    the folders back, calling ``progress("simulated NAME")`` after each; ``t_end_s`` caps the
    simulated time (a reduced run)."""
    runs = {}
    for name in names:
        scenario, vehicle = load_scenario(name)
        if t_end_s is not None:
            scenario = override(scenario, run={"t_end_s": min(t_end_s, scenario.run.t_end_s)})
        write_results(simulate(scenario, vehicle), out / name, csv=csv)
        runs[name] = load_results(out / name)
        if progress is not None:
            progress(f"simulated {name}")
    return runs


DISPERSION_RUNS = 500  # cases of the built-in campaign report.DISPERSION that make demo runs
ENVELOPE_POINTS = 5  # points per row of the envelope (report.ENVELOPE) that make demo sweeps
BASELINE_RUNS = 20  # paper-dispersion cases per controller in the baselines (report.BASELINES)


def reproduce_paper(
    out: Path,
    t_end_s: float | None = None,
    csv: bool = False,
    force: bool = False,
    campaign_runs: int = DISPERSION_RUNS,
    envelope_points: int = ENVELOPE_POINTS,
    progress: Callable[[str], None] | None = None,
) -> dict[str, RunResults]:
    """Every paper scenario, ``campaign_runs`` cases of the paper-dispersion campaign and the
    envelope at ``envelope_points`` per row (neither for a reduced run, ``t_end_s``; 0: none),
    the scenarios beyond the paper (failures and disturbances), the field length of the
    nominal and the controllers side by side (neither for a reduced run), the figures and
    the report as the folder ``out`` (replaced only as ``results.check_output`` allows);
    ``progress`` is told of each of the ``reproduce_steps()`` steps when it is done."""
    with staged(out, "reproduce", force=force) as stage:
        runs = run_scenarios(stage, t_end_s=t_end_s, csv=csv, progress=progress)
        run_scenarios(stage, BEYOND_SCENARIOS, t_end_s=t_end_s, csv=csv, progress=progress)
        if campaign_runs > 0 and t_end_s is None:
            from rlv_takeoff.studies.campaign import (  # scipy, SALib: only when needed
                load_spec,
                run_campaign,
            )
            from rlv_takeoff.studies.campaign.spec import resolve

            spec = load_spec(DISPERSION).spec.model_copy(update={"runs": campaign_runs})
            run_campaign(resolve(spec), stage / DISPERSION)
        if progress is not None:
            progress(f"ran {campaign_runs if t_end_s is None else 0} dispersed takeoffs")
        swept = envelope_points > 0 and t_end_s is None
        if swept:  # in this process: its core is loaded and its nominal designed
            write_envelope(sweep(points=envelope_points), stage / ENVELOPE)
        if progress is not None:
            progress(f"swept the envelope at {envelope_points if swept else 0} points per row")
        if t_end_s is None:
            nominal, vehicle = load_scenario("nominal")
            write_field_length(field_length(nominal, vehicle), stage / FIELD_LENGTH)
        if progress is not None:
            progress("computed the field length" if t_end_s is None else "no field length")
        if t_end_s is None:
            write_baselines(compare(dispersion_runs=BASELINE_RUNS), stage / BASELINES)
        if progress is not None:
            progress("compared the controllers" if t_end_s is None else "no baselines")
        figures_and_report(runs, stage)
        if progress is not None:
            progress("drew the figures and the report")
    return runs


def reproduce_steps() -> int:
    """How many steps ``reproduce_paper`` reports: each scenario, the campaign, the envelope,
    the field length, the baselines and the figures."""
    return len(PAPER_SCENARIOS) + len(BEYOND_SCENARIOS) + 5


def load_folder(out: Path) -> dict[str, RunResults]:
    """The results folders of a reproduce output, by scenario name."""
    return {name: load_results(out / name) for name in PAPER_SCENARIOS if (out / name).is_dir()}


def figures_and_report(runs: dict[str, RunResults], out: Path) -> tuple[list[Path], Path]:
    """Draw every figure into out/figures and write out/report.html."""
    paths = draw_all(runs, out / "figures")
    figures = {int(p.stem[3:]): p for p in paths}
    return paths, write_report(runs, figures, out)
