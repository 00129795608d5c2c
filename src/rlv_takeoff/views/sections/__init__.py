"""The report's sections of the studies: every module of this package declares ``SECTION``, a
``Section`` named like its study (``studies.studies()``); the report (views/report.py) shows
each study's in the studies' order, and ``reproduce`` lets each draw into its folder."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from rlv_takeoff.studies import declared


@dataclass(frozen=True)
class Section:
    """The report's section of the study ``study``: ``title`` heads it and ``render(out)``
    makes its HTML fragment from the files of the reproduce output ``out`` (None: the study
    wrote nothing there); ``draw(folder)``, if any, writes what the views add to the study's
    own folder once it is written (a campaign's report.html)."""

    study: str
    title: str
    render: Callable[[Path], str | None]
    draw: Callable[[Path], object] | None = None


@cache
def sections() -> dict[str, Section]:
    """Every section of this package, by the name of its study."""
    return {section.study: section for section in declared(__name__, "SECTION")}


def draw(study: str, folder: Path) -> None:
    """What the views add to the folder of ``study`` (nothing for most)."""
    section = sections().get(study)
    if section is not None and section.draw is not None:
        section.draw(folder)
