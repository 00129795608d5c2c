"""What a reset draws (docs/open-loop.md, A Gymnasium environment): the scenario keys an episode
may disperse, each uniform on its bounds from the environment's ``np_random``, and the seeds of
the random streams; and how the values reach a run's arrays: through ``design.pack``'s own
conversions, tables of normals and initial state, written into a copy's arrays rather than
packed anew (~4 ms, more than a thousand steps of a copy: the nominal's design and the gain
tables do not depend on them). ``tests/envs/test_dispersion.py`` holds the two equal bit for
bit."""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle
from rlv_takeoff.config.consistency import filled
from rlv_takeoff.config.keys import value_at
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.pack import Packed, initial_state, replaced, si, standard_normals

# keys packed into the parameters p as they are (a ``Par`` member declared with the key; an
# angle in radians); the crosswind sets whether the wind blows at the start too
PAR_KEYS = (
    "uncertainty.lift",
    "uncertainty.drag",
    "uncertainty.pitch_moment",
    "uncertainty.thrust",
    "ground_effect.delta",
    "wind.speed_mps",
    "wind.from_deg",
    "wind.crosswind_mps",
)
STATE_KEYS = ("uncertainty.mass", "initial.Y_m", "initial.yaw_deg")  # the initial state x0
# the seeds of the random streams: the turbulence's and the sensors' tables of standard normals,
# the user laws' generator
SEEDS = ("wind.turbulence_seed", "sensors.seed", "control.user.seed")
KEYS = PAR_KEYS + STATE_KEYS + SEEDS
_PAR = {str(m.key): m for m in lay.Par if m.key in PAR_KEYS}
SEED_HIGH = 2**31  # a reset's seeds are drawn from [0, SEED_HIGH)


@dataclass(frozen=True)
class Spread:
    """One scenario key dispersed: uniform on [``low``, ``high``] (its unit the key's) at each
    reset; ``low == high`` fixes it."""

    key: str
    low: float
    high: float

    def __post_init__(self) -> None:
        if self.key not in PAR_KEYS + STATE_KEYS:
            raise ValueError(_unknown(self.key, "Spread", PAR_KEYS + STATE_KEYS))
        if not self.low <= self.high:
            raise ValueError(f"dispersion {self.key}: low = {self.low} above high = {self.high}")


# the default dispersions of both tasks: the truth's multipliers, the ground effect, a steady
# wind from anywhere, the crosswind above its onset height, and the start on the runway
SPREADS = (
    Spread("uncertainty.lift", 0.9, 1.1),
    Spread("uncertainty.drag", 0.9, 1.1),
    Spread("uncertainty.pitch_moment", 0.8, 1.2),
    Spread("uncertainty.thrust", 0.95, 1.05),
    Spread("uncertainty.mass", 0.95, 1.05),
    Spread("ground_effect.delta", 0.05, 0.25),
    Spread("wind.speed_mps", 0.0, 5.0),
    Spread("wind.from_deg", -180.0, 180.0),
    Spread("wind.crosswind_mps", -5.0, 5.0),
    Spread("initial.Y_m", -2.0, 2.0),
    Spread("initial.yaw_deg", -1.0, 1.0),
)


def _unknown(key: str, where: str, known: Sequence[str] = KEYS) -> str:
    close = difflib.get_close_matches(key, known, n=3, cutoff=0.5)
    hint = f"did you mean {', '.join(close)}?" if close else f"known: {', '.join(known)}"
    return f"{where}: no dispersible key {key!r}; {hint}"


class Dispersal:
    """The dispersions of one scenario's episodes: ``draw`` the values of a reset, ``write``
    them into a copy's arrays (those of ``packed``, the scenario's own).

    Parameters
    ----------
    scenario, vehicle : Scenario, Vehicle
        Validated; the values of ``KEYS`` it holds are the undispersed ones (``nominal``).
    packed : Packed
        The scenario's arrays (``design.pack``).
    spreads : sequence of Spread
        What a reset disperses; the others keep the scenario's values.
    """

    def __init__(
        self, scenario: Scenario, vehicle: Vehicle, packed: Packed, spreads: Sequence[Spread]
    ) -> None:
        self.spreads = tuple(spreads)
        self.nominal = {key: float(value_at(scenario, key)) for key in KEYS}
        self._low = np.array([s.low for s in self.spreads])
        self._width = np.array([s.high - s.low for s in self.spreads])
        self._scenario, self._vehicle = scenario, vehicle
        p = packed.p
        self._tables = (  # (offset, rows, columns) of each seed's table, in the order of SEEDS
            (int(p[lay.Par.turb_off]), int(p[lay.Par.turb_n]), lay.N_TURB),
            (int(p[lay.Par.rand_off]), int(p[lay.Par.rand_n]), 2 * lay.N_S),
        )

    def draw(self, rng: np.random.Generator, options: Mapping[str, Any] | None) -> dict[str, float]:
        """The values of a reset, every key of ``KEYS``: the spreads drawn from ``rng`` (one
        uniform each, then each seed, always, so that the options do not move the stream),
        unless ``options["dispersions"]`` is false; then ``options["set"]`` ({key: value})
        laid over them."""
        options = options or {}
        uniform = rng.random(len(self.spreads))
        seeds = rng.integers(0, SEED_HIGH, size=len(SEEDS))
        values = dict(self.nominal)
        if options.get("dispersions", True):
            drawn = self._low + self._width * uniform
            values.update((s.key, float(v)) for s, v in zip(self.spreads, drawn, strict=True))
            values.update((key, float(v)) for key, v in zip(SEEDS, seeds, strict=True))
        for key, value in options.get("set", {}).items():
            if key not in values:
                raise ValueError(_unknown(key, "reset option 'set'"))
            values[key] = float(value)
        return values

    def write(
        self, values: Mapping[str, float], p: np.ndarray, tab: np.ndarray, seeds: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """``values`` (``draw``) into a copy's parameters ``p`` and tables ``tab`` (rows of the
        scenario's own) as ``design.pack`` packs them; ``seeds`` the seeds its tables were
        last drawn from (updated: a table is drawn again only for a new seed). Returns the
        initial state (x0, d0)."""
        for key, member in _PAR.items():
            p[member] = si(key, values[key])
        for j, (off, rows, width) in enumerate(self._tables):
            seed = int(values[SEEDS[j]])
            if rows and seed != seeds[j]:
                tab[off : off + rows * width] = standard_normals(seed, rows, width).ravel()
                seeds[j] = seed
        p[lay.Par.user_seed] = values["control.user.seed"]
        # the initial state of the scenario with the values: the crosswind says whether the
        # wind blows at the start
        s = self._scenario
        for key in (*STATE_KEYS, "wind.crosswind_mps"):
            s = replaced(s, key, values[key])  # within its bounds: ``Spread``
        return initial_state(filled(s, self._vehicle), self._vehicle)


def markdown(spreads: Sequence[Spread] = SPREADS) -> str:
    """The dispersions ``spreads`` as a Markdown table (docs/open-loop.md)."""
    rows = [f"| `{s.key}` | {s.low:g} | {s.high:g} |" for s in spreads]
    return "\n".join(["| key | low | high |", "|---|---|---|", *rows])
