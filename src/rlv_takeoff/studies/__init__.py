"""Studies over many runs (campaign, envelope, field length, controller comparison, loop analysis,
the paper's scenarios and those beyond them): each writes a folder of files, drawn by ``views``.

The registry: every module (or subpackage) of this package that declares ``STUDY``, a
``Study``, is one; ``studies()`` finds them all, in their ``order``. ``rlv-takeoff reproduce``
(cli/reproduce.py) runs each, the report (views/report.py) shows each by the section of the
same name (views/sections/), and the kinds of results folders (``kinds()``) are theirs."""

from __future__ import annotations

import pkgutil
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache
from importlib import import_module
from pathlib import Path
from typing import Any, Protocol

from rlv_takeoff.studies.progress import Progress


def _no_views(study: str, folder: Path) -> None:
    """No views are drawn into a study's folder."""


@dataclass(frozen=True)
class Plan:
    """What ``reproduce`` asks of every study: the simulated time cap (``t_end_s``, a reduced
    run: the studies over many runs are left out), CSV copies, the sizes of the campaign and
    the envelope (0: none), and ``views(study, folder)``, which writes what the views add to
    a study's folder once it is written (a campaign's report.html; the caller, above the
    views, gives it)."""

    t_end_s: float | None = None
    csv: bool = False
    campaign_runs: int = 0
    envelope_points: int = 0
    views: Callable[[str, Path], None] = field(default=_no_views)

    @property
    def reduced(self) -> bool:
        """A run cut short (``--t-end``): no reproduction, so no study over many runs."""
        return self.t_end_s is not None


class Study(Protocol):
    """A study: ``name`` is the section of the report that shows it (views/sections/) and
    ``kind`` the kind of the folder its command writes (``files.results.staged``; None: it
    writes none of its own); ``order`` places it in reproduce and the report."""

    @property
    def name(self) -> str: ...

    @property
    def kind(self) -> str | None: ...

    @property
    def order(self) -> int: ...

    def steps(self) -> int:
        """How many ``Tick``s ``reproduce`` tells (0: it is not part of reproduce)."""
        ...

    def reproduce(self, out: Path, plan: Plan, progress: Progress) -> None:
        """Write this study's part of a reproduce output into the folder ``out`` (being
        built), telling ``progress`` of each of its ``steps()``."""
        ...


Reproduce = Callable[[Path, Plan, Progress], None]


@dataclass(frozen=True)
class Entry:
    """A ``Study`` from its parts: ``run`` writes its part of a reproduce output and tells
    ``count`` ticks (None: it is not part of reproduce)."""

    name: str
    kind: str | None
    order: int
    run: Reproduce | None = None
    count: int = 1

    def steps(self) -> int:
        """How many ``Tick``s ``reproduce`` tells: ``count``, none without ``run``."""
        return self.count if self.run is not None else 0

    def reproduce(self, out: Path, plan: Plan, progress: Progress) -> None:
        """``run`` (nothing without one)."""
        if self.run is not None:
            self.run(out, plan, progress)


def declared(package: str, name: str) -> list[Any]:
    """What the modules (and subpackages) of ``package`` declare as ``name``, each imported;
    those that declare none are left out. The registries of the studies and of their report
    sections (``views.sections``) are found this way."""
    path = import_module(package).__path__
    found = (
        getattr(import_module(f"{package}.{m.name}"), name, None)
        for m in pkgutil.iter_modules(path)
    )
    return [value for value in found if value is not None]


@cache
def studies() -> tuple[Study, ...]:
    """Every study of this package, in ``order``: each module or subpackage's ``STUDY``."""
    return tuple(sorted(declared(__name__, "STUDY"), key=lambda s: s.order))


def kinds() -> tuple[str, ...]:
    """The kinds of results folders the commands write: ``run``, ``reproduce`` and each
    study's own."""
    return ("run", "reproduce", *(s.kind for s in studies() if s.kind is not None))
