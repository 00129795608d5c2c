"""The report's section of the Monte Carlo campaign of a reproduce output (its own report's
body, views/campaign.py), and that report written into the campaign's folder."""

from __future__ import annotations

from pathlib import Path

from rlv_takeoff.studies.campaign import DISPERSION
from rlv_takeoff.views.sections import Section


def _render(out: Path) -> str | None:
    if not (out / DISPERSION).is_dir():
        return None
    from rlv_takeoff.views.campaign import report_section  # scipy and the campaign figures

    return report_section(out / DISPERSION)


def _draw(folder: Path) -> None:
    from rlv_takeoff.views.campaign import write_report

    write_report(folder)


SECTION = Section("campaign", "Beyond the paper: a Monte Carlo campaign", _render, _draw)
