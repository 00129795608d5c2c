"""Monte Carlo campaigns: thousands of dispersed takeoffs, reproducible case by case, resumable, on
every core of this machine or a dask.distributed cluster (docs/campaigns.md).

The names below are imported on first use, so that a worker process, which needs only
``execute``, starts without scipy, SALib or matplotlib."""

from __future__ import annotations

from importlib import import_module
from typing import Any

CASES = "cases"  # the step of the cases in a campaign's ``Tick``s (then "kept cases", "report")
DISPERSION = "paper-dispersion"  # the built-in campaign a reproduce output runs, in its folder

_API = {
    "run_campaign": "runner",
    "rerun_case": "runner",
    "stored_campaign": "spec",
    "load_spec": "spec",
    "builtin_specs": "builtin",
    "read_table": "store",
    "CampaignError": "execute",
    "STUDY": "study",  # the campaign in the studies' registry (studies.studies())
}
__all__ = sorted(_API)


def __getattr__(name: str) -> Any:
    if name not in _API:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_API[name]}", __name__), name)
