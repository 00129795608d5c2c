"""The main job: run every paper scenario, write the results folders, draw figures 7-17 from
those folders, and write report.html."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from .config import load_scenario, override
from .paper import PAPER_SCENARIOS
from .plots import draw_all
from .report import write_report
from .results import RunResults, load_results, write_results
from .simulate import simulate


def run_scenarios(out: Path, names: tuple[str, ...] = PAPER_SCENARIOS,
                  t_end_s: float | None = None,
                  progress: Callable[[str], None] | None = None) -> dict[str, RunResults]:
    """Simulate each built-in scenario into ``out/NAME`` and read the folders back;
    ``t_end_s`` caps the simulated time (a reduced run)."""
    runs = {}
    for name in names:
        scenario, vehicle = load_scenario(name)
        if t_end_s is not None:
            scenario = override(scenario, run={"t_end_s": min(t_end_s, scenario.run.t_end_s)})
        write_results(simulate(scenario, vehicle), out / name)
        runs[name] = load_results(out / name)
        if progress is not None:
            progress(name)
    return runs


def load_folder(out: Path) -> dict[str, RunResults]:
    """The results folders of a reproduce output, by scenario name."""
    return {name: load_results(out / name) for name in PAPER_SCENARIOS if (out / name).is_dir()}


def figures_and_report(runs: dict[str, RunResults], out: Path) -> tuple[list[Path], Path]:
    """Draw every figure into out/figures and write out/report.html."""
    paths = draw_all(runs, out / "figures")
    figures = {int(p.stem[3:]): p for p in paths}
    return paths, write_report(runs, figures, out)
