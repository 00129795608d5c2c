"""The campaign in the studies' registry: what ``reproduce`` runs of it."""

from __future__ import annotations

from pathlib import Path

from rlv_takeoff.studies import Entry, Plan
from rlv_takeoff.studies.campaign import DISPERSION
from rlv_takeoff.studies.campaign.runner import run_campaign
from rlv_takeoff.studies.campaign.spec import load_spec, resolve
from rlv_takeoff.studies.progress import Progress, Tick


def _reproduce(out: Path, plan: Plan, progress: Progress) -> None:
    """``plan.campaign_runs`` cases of ``DISPERSION`` into ``out/DISPERSION`` (none for a
    reduced run), its report drawn by ``plan.views``."""
    runs = 0 if plan.reduced else plan.campaign_runs
    if runs > 0:
        spec = load_spec(DISPERSION).spec.model_copy(update={"runs": runs})
        run_campaign(resolve(spec), out / DISPERSION, report=lambda f, _: plan.views(STUDY.name, f))
    progress(Tick(f"ran {runs} dispersed takeoffs", 1, 1))


STUDY = Entry("campaign", None, 20, _reproduce)
