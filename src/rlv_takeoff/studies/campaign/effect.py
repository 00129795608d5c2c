"""Whether a varied key changes what is flown. A run is its packed arrays (parameters, tables
with the nominal and the gains, initial state and mode): a key whose values all pack the same
changes nothing in the runs while the table lists its values, e.g. a vehicle key that the
scenario's own value overrides (``vehicle.mass.m_kg`` under ``[mass] m_kg``) or a setting of a
feature that is off. A campaign or an envelope row varying such a key is refused before it
flies."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from rlv_takeoff.config import ConfigError, Scenario, override, validate_scenario
from rlv_takeoff.config.keys import nest
from rlv_takeoff.design.nominal import DesignError
from rlv_takeoff.design.pack import Packed
from rlv_takeoff.simulation.flight import prepare


def packed(scenario: Scenario) -> Packed:
    """The arrays ``simulate`` flies for ``scenario`` (``simulate.prepare``). ``ConfigError``
    for an invalid scenario, ``DesignError`` if no nominal can be designed."""
    return prepare(*validate_scenario(scenario))[0]


def _same(a: Packed, b: Packed) -> bool:
    return all(
        np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True)
        for name in ("p", "tab", "x0", "d0")
    )


def changes_run(context: Scenario, key: str, values: Sequence[Any]) -> bool | None:
    """Whether ``key`` at ``values`` packs different arrays in ``context``; None if fewer than
    two of the values give a run (invalid, or no nominal)."""
    runs = []
    for value in values:
        try:
            runs.append(packed(override(context, **nest({key: value}))))
        except (ConfigError, DesignError):
            continue
    if len(runs) < 2:
        return None
    return any(not _same(runs[0], other) for other in runs[1:])


def check_effect(base: Scenario, probes: Mapping[str, Sequence[Any]], origin: str) -> None:
    """A one-line ``ConfigError`` naming the first key of ``probes`` (key: two or three of its
    distinct values) whose values pack the same arrays, with the other keys at their first
    probe values and again at their second (a key may matter only with another's value: the
    gains of a pitch law that a grid also chooses). A key that cannot be told (its values give
    no run) passes."""
    for key, values in probes.items():
        contexts = []
        for j in (0, 1):
            others = {k: v[min(j, len(v) - 1)] for k, v in probes.items() if k != key}
            if others not in contexts:
                contexts.append(others)
        verdicts = []
        for others in contexts:
            try:
                context = override(base, **nest(others))
            except ConfigError:
                continue
            verdicts.append(changes_run(context, key, values))
        if verdicts and all(v is False for v in verdicts):
            raise ConfigError(
                f"{origin}: {key}: does not change the run: {_why(base, key, values)}"
            )


def _why(base: Scenario, key: str, values: Sequence[Any]) -> str:
    """Why the values of ``key`` pack the same: the scenario's own value of a vehicle key, or
    a setting the scenario does not use."""
    own = key.removeprefix("vehicle.")
    value: Any = base
    for part in own.split("."):
        value = getattr(value, part, None)
    if key != own and isinstance(value, bool | int | float | str):
        return f"the scenario's own {own} = {_g(value)} overrides it (vary {own} instead)"
    shown = ", ".join(_g(v) for v in values)
    return f"this scenario does not use it ({key} = {shown} all fly the same)"


def _g(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else repr(value)
