"""Test helpers: scenarios from plain dicts, one derivative evaluation at a packed state."""

from __future__ import annotations

from typing import Any

import numpy as np

from rlv_takeoff.config import Scenario, load_vehicle, pack
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.eom import derivatives


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def scenario(base: Scenario | None = None, **sections: Any) -> Scenario:
    """A scenario: ``base`` (or the defaults) with ``sections`` laid over it."""
    data = base.model_dump() if base is not None else {}
    return Scenario.model_validate(_merge(data, sections))


def evaluate(sc: Scenario, x: np.ndarray | None = None, u: np.ndarray | None = None,
             d: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, Any]:
    """(xdot, aux, packed) of ``sc`` at its initial state, or at ``x``/``u``/``d`` if given."""
    packed = pack(sc, load_vehicle(sc.vehicle))
    x = packed.x0 if x is None else x
    d = packed.d0 if d is None else d
    u = np.zeros(lay.N_U) if u is None else u
    xdot, aux = np.empty(lay.N_X), np.empty(lay.N_A)
    derivatives(x, u, d, packed.p, xdot, aux)
    return xdot, aux, packed

