"""Monte Carlo campaigns: thousands of dispersed takeoffs, reproducible case by case, resumable, on
every core of this machine or a dask.distributed cluster (docs/campaigns.md).

The names below are imported on first use, so that a worker process, which needs only
``execute``, starts without scipy, SALib or matplotlib."""

from __future__ import annotations

from importlib import import_module
from pathlib import Path
from typing import Any

from rlv_takeoff.studies import Entry, Plan
from rlv_takeoff.studies.progress import Progress, Tick

CASES = "cases"  # the step of the cases in a campaign's ``Tick``s (then "kept cases", "report")
DISPERSION = "paper-dispersion"  # the built-in campaign a reproduce output runs, in its folder

_API = {
    "run_campaign": "runner",
    "rerun_case": "runner",
    "stored_campaign": "spec",
    "load_spec": "spec",
    "builtin_specs": "spec",
    "read_table": "store",
    "CampaignError": "execute",
}
__all__ = sorted(_API)


def __getattr__(name: str) -> Any:
    if name not in _API:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_API[name]}", __name__), name)


def _reproduce(out: Path, plan: Plan, progress: Progress) -> None:
    """``plan.campaign_runs`` cases of ``DISPERSION`` into ``out/DISPERSION`` (none for a
    reduced run), its report drawn by ``plan.views``."""
    from rlv_takeoff.studies.campaign.runner import run_campaign
    from rlv_takeoff.studies.campaign.spec import load_spec, resolve

    runs = 0 if plan.reduced else plan.campaign_runs
    if runs > 0:
        spec = load_spec(DISPERSION).spec.model_copy(update={"runs": runs})
        run_campaign(resolve(spec), out / DISPERSION, report=lambda f: plan.views(STUDY.name, f))
    progress(Tick(f"ran {runs} dispersed takeoffs", 1, 1))


STUDY = Entry("campaign", None, 20, _reproduce)
