"""The one shape of progress every long job tells: a ``Tick`` to a ``Progress`` callback."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Tick:
    """News of a long job: ``done`` of ``total`` (None: not known ahead) of the step ``what``
    (in words: "cases", "kept cases", "simulated nominal"), ``failed`` of them so far."""

    what: str
    done: int
    total: int | None = None
    failed: int = 0


Progress = Callable[[Tick], None]


def quiet(tick: Tick) -> None:
    """News told to no one."""
