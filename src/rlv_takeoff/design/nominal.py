"""The nominal trajectory (docs/model.md §6, the paper's Fig. 7-8): designed once per vehicle and
scenario with the controllers' model (no uncertainty, wind or ground effect): three-wheel roll
from rest, rotation at V_R at a constant pitch rate, then a constant-pitch climb."""

from __future__ import annotations

import hashlib
import json
from collections import OrderedDict
from collections.abc import Callable
from typing import TypeVar

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle, override
from rlv_takeoff.config.scenario import (
    Faults,
    Forces,
    GroundEffect,
    Initial,
    Sensors,
    Uncertainty,
    Wind,
)
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.core.layout.state import FAILURES
from rlv_takeoff.core.plant.eom import derivatives
from rlv_takeoff.design.pack import pack
from rlv_takeoff.design.trajectory import Nominal


class DesignError(ValueError):
    """The nominal trajectory cannot be designed for this vehicle and program; the message is
    the reason in the words of ``layout.state.FAILURES`` (e.g. "runway overrun")."""


DESIGN_RUNWAY_M = 100_000.0  # the design never runs out of runway: that is the run's to find


def design_scenario(scenario: Scenario, V_R: float | None = None) -> Scenario:
    """The controllers' view of ``scenario``, flying the nominal program (ideal attitude,
    rotation at ``V_R``): the same vehicle, friction and settings, from rest on the centreline
    of a runway long enough, without uncertainty, wind, ground effect or faults, flown a while past
    the safe altitude and logged at every step (the nominal table is resampled from it). The
    nominal is a property of the vehicle and its program, not of a disturbed start: the
    start and the runway's length are the closed loop's to cope with."""
    run = scenario.run
    return override(
        scenario,
        initial=Initial().model_dump(),
        runway={"length_m": DESIGN_RUNWAY_M},
        uncertainty=Uncertainty().model_dump(),
        wind=Wind(crosswind_mps=0.0).model_dump(),
        ground_effect=GroundEffect(delta=0.0).model_dump(),
        forces=Forces().model_dump(),
        faults=Faults().model_dump(),
        sensors=Sensors().model_dump(),
        run={
            "stop_at_H_m": 1.5 * run.stop_at_H_m,
            "log_every_steps": 1,
            "t_end_s": max(run.t_end_s, 400.0),
        },
        control={"mode": "nominal-program", "attitude": "ideal"},
        nominal={} if V_R is None else {"V_R_mps": V_R},
    )


def nose_lift_authority_speed(scenario: Scenario, vehicle: Vehicle) -> float:
    """The lowest speed at which full nose-up elevator unloads the nose wheel at the ground
    attitude and nominal throttle (bisection on P_n = 0 of the three-wheel solve)."""
    packed = pack(design_scenario(scenario), vehicle)
    x, u = packed.x0.copy(), np.zeros(lay.N_U)
    # the design flies the ideal attitude, whose elevator is its command
    x[lay.State.delta_e] = u[lay.Cmd.delta_e_cmd] = -packed.p[lay.Par.de_max]
    x[lay.State.throttle] = scenario.nominal.throttle
    xdot, aux = np.empty(lay.N_X), np.empty(lay.N_A)
    d = packed.d0.copy()
    d[lay.Disc.phase] = lay.Phase.THREE_WHEEL

    def P_n(V: float) -> float:
        x[lay.State.v_xg] = V
        derivatives(x, u, d, packed.p, xdot, aux)
        return aux[lay.Aux.P_n]

    lo, hi = 1.0, 400.0
    if P_n(hi) > 0.0:
        raise DesignError("full elevator cannot lift the nose wheel below 400 m/s")
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if P_n(mid) > 0.0 else (lo, mid)
    return hi


def rotation_speed(scenario: Scenario, vehicle: Vehicle, V_auth: float | None = None) -> float:
    """V_R of the nominal program: ``nominal.V_R_mps``, or by default the nose-lift authority
    speed (``V_auth`` if it is known) times ``nominal.V_R_margin``."""
    if scenario.nominal.V_R_mps is not None:
        return scenario.nominal.V_R_mps
    if V_auth is None:
        V_auth = nose_lift_authority_speed(scenario, vehicle)
    return V_auth * scenario.nominal.V_R_margin


def design_key(scenario: Scenario, vehicle: Vehicle) -> str:
    """A hash of exactly what the nominal design depends on: the design scenario (the
    controllers' view, its name and description left out) and the vehicle."""
    design = design_scenario(scenario).model_dump(mode="json", exclude={"name", "description"})
    digest = hashlib.sha256(json.dumps(design, sort_keys=True).encode())
    digest.update(vehicle.model_dump_json().encode())
    return digest.hexdigest()


_DESIGNS: OrderedDict[str, Nominal | DesignError] = OrderedDict()
DESIGN_CACHE_SIZE = 32
T = TypeVar("T")


def kept(store: OrderedDict[str, T], key: str, make: Callable[[], T]) -> T:
    """``store[key]``, made by ``make`` the first time it is asked for: the designs of a process
    (``store`` keeps the ``DESIGN_CACHE_SIZE`` used last)."""
    if key not in store:
        store[key] = make()
        if len(store) > DESIGN_CACHE_SIZE:
            store.popitem(last=False)
    store.move_to_end(key)
    return store[key]


def _design_or_error(scenario: Scenario, vehicle: Vehicle) -> Nominal | DesignError:
    """``design_nominal``, or the ``DesignError`` it raised (a failed design is kept too)."""
    try:
        return design_nominal(scenario, vehicle)
    except DesignError as exc:
        return exc


def cached_design(scenario: Scenario, vehicle: Vehicle) -> Nominal:
    """``design_nominal``, made once per design-relevant configuration in this process and
    reused: a study that disperses only what the controllers do not know (uncertainty, wind,
    ground effect) pays for one design. A design that failed fails again from the cache."""
    design = kept(
        _DESIGNS, design_key(scenario, vehicle), lambda: _design_or_error(scenario, vehicle)
    )
    if isinstance(design, DesignError):
        raise DesignError(str(design))
    return design


def design_nominal(scenario: Scenario, vehicle: Vehicle) -> Nominal:
    """Fly the nominal program in the ideal-attitude mode and sample it every control period;
    ``DesignError`` if a given ``nominal.V_R_mps`` is below the nose-lift authority speed or
    that flight does not reach the safe altitude."""
    V_auth = nose_lift_authority_speed(scenario, vehicle)
    V_R = rotation_speed(scenario, vehicle, V_auth)
    if V_R < V_auth:
        raise DesignError(
            f"nominal.V_R_mps = {V_R:g} m/s is below the speed at which full "
            f"elevator lifts the nose wheel ({V_auth:.1f} m/s)"
        )
    packed = pack(design_scenario(scenario, V_R), vehicle)
    log, events, status, _ = run_packed(packed)
    status_name = lay.Status(status).name
    times = {lay.Ev(int(e[lay.EvCol.code])).name: e[lay.EvCol.t] for e in events}
    flew = status_name != lay.Status.unknown_law.name  # no law code to fly: it never started
    if status_name != "safe_altitude" and "liftoff" not in times and flew:
        end = log[-1]
        raise DesignError(
            f"no lift-off: still on the runway after {end[lay.Log.t_s]:.0f} s "
            f"and {end[lay.Log.X_m] / 1e3:.1f} km, at {end[lay.Log.V_mps]:.0f} m/s"
        )
    if status_name != "safe_altitude":
        raise DesignError(FAILURES.get(status_name, status_name))
    dt = scenario.control.period_s
    t = log[:, lay.Log.t_s]
    keep = np.concatenate([np.diff(t) > 0.0, [True]])  # event rows repeat a time
    grid = dt * np.arange(int(t[-1] / dt) + 1)
    table = np.array(
        [np.interp(grid, t[keep], log[keep, column]) for column in lay.NOMINAL_LOG_COLUMNS]
    )
    table.setflags(write=False)  # designs are shared between runs (cached_design)
    return Nominal(
        dt=dt,
        table=table,
        t_rotation=float(times["nose_wheel_liftoff"]),
        t_liftoff=float(times["liftoff"]),
        V_R=float(V_R),
        V_authority=float(V_auth),
    )
