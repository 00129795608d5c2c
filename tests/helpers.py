"""Test helpers: scenarios from plain dicts, one derivative evaluation at a packed state."""

from __future__ import annotations

from typing import Any

import numpy as np

from rlv_takeoff.config import Scenario, load_vehicle, override
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.eom import derivatives
from rlv_takeoff.design.pack import pack


def scenario(base: Scenario | None = None, **sections: Any) -> Scenario:
    """A scenario: ``base`` (or the defaults) with ``sections`` laid over it."""
    return override(base if base is not None else Scenario(), **sections)


def evaluate(
    sc: Scenario,
    x: np.ndarray | None = None,
    u: np.ndarray | None = None,
    d: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, Any]:
    """(xdot, aux, packed) of ``sc`` at its initial state, or at ``x``/``u``/``d`` if given."""
    packed = pack(sc, load_vehicle(sc.vehicle))
    x = packed.x0 if x is None else x
    d = packed.d0 if d is None else d
    u = np.zeros(lay.N_U) if u is None else u
    xdot, aux = np.empty(lay.N_X), np.empty(lay.N_A)
    derivatives(x, u, d, packed.p, xdot, aux)
    return xdot, aux, packed
