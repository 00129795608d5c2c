"""The main job: run every paper scenario, then every study (``studies.studies()``: the
campaign, the envelope, the scenarios beyond the paper, the field length, the controllers side
by side), draw figures 7-17 from those folders, and write report.html; all of it built beside
the output folder and swapped into its place at the end. The studies, the views and the
files are imported by the functions: ``run`` reads the sizes below for the options of
``reproduce`` and starts without them."""

from __future__ import annotations

from itertools import count
from pathlib import Path
from typing import TYPE_CHECKING

from rlv_takeoff.studies.progress import Progress, Tick, quiet

if TYPE_CHECKING:
    from rlv_takeoff.files.results import RunResults

DISPERSION_RUNS = 500  # cases of the built-in campaign that make demo runs
ENVELOPE_POINTS = 5  # points per row of the envelope that make demo sweeps


def reproduce_paper(
    out: Path,
    t_end_s: float | None = None,
    csv: bool = False,
    force: bool = False,
    campaign_runs: int = DISPERSION_RUNS,
    envelope_points: int = ENVELOPE_POINTS,
    progress: Progress = quiet,
) -> dict[str, RunResults]:
    """Every paper scenario, then every study as ``Plan`` asks it (``campaign_runs`` cases of
    the paper-dispersion campaign and the envelope at ``envelope_points`` per row, 0: none;
    no study over many runs for a reduced run, ``t_end_s``), the figures and the report as
    the folder ``out`` (replaced only as ``results.check_output`` allows); ``progress`` is
    told of each of the ``reproduce_steps()`` steps when it is done (``Tick.done`` of them)."""
    from rlv_takeoff.files.results import staged
    from rlv_takeoff.studies import Plan, studies
    from rlv_takeoff.studies.paper import run_scenarios
    from rlv_takeoff.views.sections import draw

    plan = Plan(t_end_s, csv, campaign_runs, envelope_points, views=draw)
    done, total = count(1), reproduce_steps()

    def step(tick: Tick) -> None:
        progress(Tick(tick.what, next(done), total))

    with staged(out, "reproduce", force=force) as stage:
        runs = run_scenarios(stage, t_end_s=t_end_s, csv=csv, progress=step)
        for study in studies():
            if study.steps():
                study.reproduce(stage, plan, step)
        figures_and_report(runs, stage)
        step(Tick("drew the figures and the report", 1, 1))
    return runs


def reproduce_steps() -> int:
    """How many steps ``reproduce_paper`` reports: each paper scenario, each study's steps
    and the figures with the report."""
    from rlv_takeoff.scenarios import PAPER_SCENARIOS
    from rlv_takeoff.studies import studies

    return len(PAPER_SCENARIOS) + sum(study.steps() for study in studies()) + 1


def load_folder(out: Path) -> dict[str, RunResults]:
    """The results folders of a reproduce output, by scenario name."""
    from rlv_takeoff.files.results import load_results
    from rlv_takeoff.scenarios import PAPER_SCENARIOS

    return {name: load_results(out / name) for name in PAPER_SCENARIOS if (out / name).is_dir()}


def figures_and_report(runs: dict[str, RunResults], out: Path) -> tuple[list[Path], Path]:
    """Draw every figure into out/figures and write out/report.html."""
    from rlv_takeoff.views.figures import draw_all
    from rlv_takeoff.views.report import write_report

    paths = draw_all(runs, out / "figures")
    figures = {int(p.stem[3:]): p for p in paths}
    return paths, write_report(runs, figures, out)
