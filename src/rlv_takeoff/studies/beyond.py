"""Beyond the paper: the built-in scenarios with an engine failure, a rejected takeoff, a wet
runway, a gust and turbulence (``scenarios.BEYOND_SCENARIOS``), each flown into a run folder
of a reproduce output."""

from __future__ import annotations

from pathlib import Path

from rlv_takeoff.scenarios import BEYOND_SCENARIOS
from rlv_takeoff.studies import Entry, Plan
from rlv_takeoff.studies.paper import run_scenarios
from rlv_takeoff.studies.progress import Progress


def _reproduce(out: Path, plan: Plan, progress: Progress) -> None:
    """Each of ``BEYOND_SCENARIOS`` into ``out/NAME``, cut as the plan's runs are."""
    run_scenarios(out, BEYOND_SCENARIOS, t_end_s=plan.t_end_s, csv=plan.csv, progress=progress)


STUDY = Entry("beyond", None, 40, _reproduce, count=len(BEYOND_SCENARIOS))
