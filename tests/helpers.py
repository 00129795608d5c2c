"""Test helpers: scenarios from plain dicts, one derivative evaluation at a packed state, the
bytes a run is packed into, the paper's longitudinal cases and a reference QP (quadprog)."""

from __future__ import annotations

from typing import Any

import numpy as np

from rlv_takeoff.config import Scenario, load_vehicle, override
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.eom import derivatives
from rlv_takeoff.design.nominal import design_nominal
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


# the paper's longitudinal cases (Fig. 11-12, 14-16): the nominal and its model errors
LONGITUDINAL_CASES = [
    "nominal",
    "lift-10",
    "lift+10",
    "drag-10",
    "drag+10",
    "pitch-moment-20",
    "pitch-moment+20",
    "ground-effect-mpc",
    "ground-effect-impc",
]


def packed_bytes(sc: Scenario, vehicle: Any) -> list[bytes]:
    """The bytes of every array the run of ``sc`` gets (with its nominal if closed loop)."""
    nominal = design_nominal(sc, vehicle) if sc.control.mode == "closed-loop" else None
    packed = pack(sc, vehicle, nominal=nominal)
    return [a.tobytes() for a in (packed.p, packed.tab, packed.x0, packed.d0)]


def box_and_rate_rows(n: int) -> np.ndarray:
    """A of the box-and-rate rows of the constrained MPC's QP: d_k, then d_k - d_(k-1)."""
    eye = np.eye(n)
    return np.vstack([eye, eye[1:] - eye[:-1]])


def quadprog_solution(P: np.ndarray, q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> Any:
    """min 1/2 d'P d + q'd with lo <= A d <= hi (``box_and_rate_rows``), by quadprog."""
    import quadprog

    A = box_and_rate_rows(P.shape[0])
    C = np.vstack([A, -A]).T  # quadprog: C' x >= b
    return quadprog.solve_qp(P, -q, C, np.concatenate([lo, -hi]))[0]


def as_a_shell_starts_it() -> None:
    """For ``subprocess.Popen(preexec_fn=...)``: the child gets Ctrl-C as a shell starts a
    command, handled by default and not blocked, whatever the test process's own state (a
    signal ignored or blocked there would be inherited and the test would not test Ctrl-C)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, [signal.SIGINT])
