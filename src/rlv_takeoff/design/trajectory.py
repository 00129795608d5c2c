"""The nominal trajectory as plain data: what the design produces and the loop's tables are
packed from (it imports nothing of the shell, so data flows one way)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rlv_takeoff.core import layout as lay


@dataclass(frozen=True)
class Nominal:
    """Uniformly sampled nominal histories, SI.

    Attributes
    ----------
    dt : float
        Sampling period [s], the control period.
    table : ndarray, shape (len(layout.Nom), n)
        One row per ``layout.Nom`` member, sampled every ``dt`` from t = 0; read-only.
    t_rotation, t_liftoff : float
        Nose-wheel lift-off and lift-off times of the nominal [s].
    V_R : float
        Rotation speed it was flown with [m/s].
    V_authority : float
        Lowest speed at which full nose-up elevator unloads the nose wheel [m/s].
    """

    dt: float
    table: np.ndarray
    t_rotation: float
    t_liftoff: float
    V_R: float
    V_authority: float

    @property
    def t(self) -> np.ndarray:
        """The sample times [s]."""
        return self.dt * np.arange(self.table.shape[1])

    def column(self, name: str) -> np.ndarray:
        """One row of the table by its ``layout.Nom`` name (e.g. ``"alpha"``)."""
        return self.table[lay.Nom[name]]


@dataclass(frozen=True)
class Schedules:
    """Gain tables of the baseline laws (``baseline``, docs/controllers.md), each an array
    (1 + m, n): row 0 the airspeed breakpoints [m/s], increasing, then a row per gain; the
    loop interpolates them linearly in the airspeed and holds them beyond the ends. A law not
    flown has an empty table (no breakpoints).

    Attributes
    ----------
    pitch_ground, pitch_air : ndarray
        The pitch law on two wheels and airborne, rows [k_1, k_2, k_3] of u = -K z.
    lateral_ground, lateral_air : ndarray
        The lateral law on the runway and airborne.
    """

    pitch_ground: np.ndarray
    pitch_air: np.ndarray
    lateral_ground: np.ndarray
    lateral_air: np.ndarray
