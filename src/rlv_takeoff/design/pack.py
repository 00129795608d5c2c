"""Packing validated configuration into the core's flat arrays: units and names are converted
here, once (degrees -> radians, per-degree -> per-radian, booleans -> 1.0/0.0)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from threadpoolctl import threadpool_limits

from rlv_takeoff.config.consistency import check_faults, filled, initial_phase
from rlv_takeoff.config.errors import ConfigError
from rlv_takeoff.config.keys import value_at
from rlv_takeoff.config.scenario import Scenario, sensor_keys
from rlv_takeoff.config.vehicle import Vehicle
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.plant.frames import quat_from_euler
from rlv_takeoff.core.plant.gear import ANTISKID_EFFICIENCY, KT, WET_BRAKING
from rlv_takeoff.design.controllers import flown
from rlv_takeoff.design.flown_laws import NO_USER_LAWS, FlownLaws
from rlv_takeoff.design.gains import (
    constrained_mpc,
    mpc_first_row,
    mpc_preview,
    mpc_preview_bounds,
    second_order,
)

if TYPE_CHECKING:
    from rlv_takeoff.design.trajectory import Nominal, Schedules

RAD = math.pi / 180.0
# W20, the wind at 20 ft that sets the low-altitude turbulence intensity (MIL-HDBK-1797)
TURBULENCE_W20_KT = {"none": 0.0, "light": 15.0, "moderate": 30.0, "severe": 45.0}
MODES = {
    "open-loop": lay.Mode.OPEN_LOOP,
    "closed-loop": lay.Mode.CLOSED_LOOP,
    "nominal-program": lay.Mode.NOMINAL_PROGRAM,
}

# the tables of standard normals drawn from a seed alone (``normals``): the seed's key and the
# table's columns, by the table's name in ``tab`` (its ``Par.<name>_off`` and ``_n``)
NORMALS = {"turb": ("wind.turbulence_seed", lay.N_TURB), "rand": ("sensors.seed", 2 * lay.N_S)}
# the ``Par.sched_*`` offsets of each ``Schedules`` table
SCHEDULE_KEYS = (
    ("pg", "pitch_ground"),
    ("pa", "pitch_air"),
    ("lg", "lateral_ground"),
    ("la", "lateral_air"),
)


@dataclass(frozen=True)
class Packed:
    """Everything one compiled run needs: parameters, tables, initial state and mode."""

    p: np.ndarray
    tab: np.ndarray
    x0: np.ndarray
    d0: np.ndarray


def _config_value(root: dict[str, Any], key: str) -> float:
    """The value of a dotted configuration key (``a.b[i]`` for an array element) in SI and
    radians (``si``)."""
    return si(key, value_at(root, key))


def si(key: str, value: Any) -> float:
    """``value`` of the dotted configuration key ``key`` in SI and radians: keys in degrees
    (``_deg``, ``_deg_s``, ``_deg_per_...``) are converted, per-degree ones (``_per_deg``)
    too, switches become 1.0 / 0.0."""
    name = key.rsplit(".", 1)[-1].split("[")[0]
    if name.endswith("_per_deg"):
        return float(value) / RAD
    if name.endswith(("_deg", "_deg_s")) or "_deg_per_" in name or "_deg_s_per_" in name:
        return float(value) * RAD
    return float(value)


def _tail_geometry(v: Vehicle, tail_margin_m: float) -> dict[str, float]:
    """The CG's height above the runway at H = 0 (the main contact at the ground attitude), the
    tail point's height below the CG that puts it on the runway at the strike pitch, and the
    pitch on the main gear that leaves the tail ``tail_margin_m`` above the runway:
    cg_height - tail_arm sin(pitch) - tail_height cos(pitch) = margin."""
    g = v.gear
    pitch0, strike = g.pitch_ground_deg * RAD, g.pitch_tail_strike_deg * RAD
    cg_height = g.a_m_m * math.sin(pitch0) + g.h_2_m * math.cos(pitch0)
    tail_height = (cg_height - g.tail_arm_m * math.sin(strike)) / math.cos(strike)
    r = math.hypot(g.tail_arm_m, tail_height)
    reach = min(1.0, max(-1.0, (cg_height - tail_margin_m) / r))
    pitch_max = math.asin(reach) - math.atan2(tail_height, g.tail_arm_m)
    return {"cg_height": cg_height, "tail_height": tail_height, "pitch_runway_max": pitch_max}


def engine_positions(v: Vehicle) -> np.ndarray:
    """Lateral positions z_k of the engines [m, positive right]: side by side, evenly spaced
    about the centreline."""
    n, spacing = v.propulsion.engines, v.propulsion.engine_spacing_m
    return (np.arange(n) - 0.5 * (n - 1)) * spacing


def _failures(s: Scenario, v: Vehicle, V_R: float) -> dict[str, float]:
    """The parameters of the faults, the decision and the braking: -1 for a trigger that is
    absent, V1 (V_R when not given), the wet braking coefficients at the tyre pressure."""
    f, z = s.faults, engine_positions(v)
    V1 = V_R if s.decision.V1_mps is None else s.decision.V1_mps
    if V_R > 0.0 and V1 > V_R + 1e-9:
        raise ConfigError(
            f"decision.V1_mps = {V1}: above V_R = {V_R:.2f} m/s; FAR 25.107(a)(2) allows V1 up "
            "to V_R"
        )
    pressures = [p for p, _ in WET_BRAKING]
    wet = [
        np.interp(v.gear.tyre_pressure_psi, pressures, [c[i] for _, c in WET_BRAKING])
        for i in range(4)
    ]
    out = {
        "engine_sum_z": float(z.sum()),
        "fail_z": float(z[f.engine]),
        "fail_V": -1.0 if f.engine_out_V_mps is None else f.engine_out_V_mps,
        "fail_t": -1.0 if f.engine_out_t_s is None else f.engine_out_t_s,
        "V1": V1,
        "wet": float(s.runway.condition == "wet"),
        **{f"wet_c{i}": float(c) for i, c in enumerate(wet)},
        "antiskid": ANTISKID_EFFICIENCY[v.gear.antiskid],
        "brake_l": float(f.brake not in ("left", "both")),
        "brake_r": float(f.brake not in ("right", "both")),
    }
    timed = f.engine_out_t_s is not None
    for mode, start, effectiveness, runaway_to in lay.FAULTS:
        fault = getattr(f, str(effectiveness.key).split(".")[1])  # faults.<actuator>.*
        out[mode.name] = lay.Fault[fault.mode.upper()]
        out[start.name] = -1.0 if fault.t_s is None else fault.t_s
        out[runaway_to.name] = (fault.runaway_to_deg or 0.0) * RAD
        timed = timed or (fault.mode != "none" and fault.t_s is not None)
    out["timed_faults"] = float(timed)
    return out


def _params(
    s: Scenario,
    v: Vehicle,
    tables: dict[str, float],
    nominal: Nominal | None,
) -> np.ndarray:
    """Every ``Par`` member: a keyed one from its configuration key, the others computed
    here (modes, the nominal's timing, the damping of (20), the table offsets)."""
    root = {**s.model_dump(), "vehicle": v.model_dump()}
    V_R = nominal.V_R if nominal is not None else s.nominal.V_R_mps or 0.0
    pitch, lateral = flown(s)
    computed = {
        "elev_by_speed": float(s.control.elevator.by == "V_mps"),
        "mode": MODES[s.control.mode],
        "ideal_attitude": float(s.control.attitude == "ideal"),
        "pitch_ctrl": pitch.code,
        "lat_ctrl": lateral.code,
        "nom_dt": nominal.dt if nominal else s.control.period_s,
        "nom_t_rotation": nominal.t_rotation if nominal else 0.0,
        "nom_t_liftoff": nominal.t_liftoff if nominal else 0.0,
        "clock_events": float(s.guidance.clock == "events"),
        "gust_axis": lay.GustAxis[s.wind.gust.axis.upper()],
        "turb_W20": TURBULENCE_W20_KT[s.wind.turbulence] * KT,
        "V_R": V_R,
        **_failures(s, v, V_R),
        **_tail_geometry(v, s.guidance.tail_margin_m),
        "zeta_V": second_order(1.0, s.guidance.speed.overshoot_pct)[1],
        "zeta_H": second_order(1.0, s.guidance.height.overshoot_pct)[1],
        "user_lat_surfaces": float(s.control.user.lateral_outputs == "surfaces"),
        "user_seed": float(s.control.user.seed),
        **tables,
    }
    missing = [m.name for m in lay.Par if m.key is None and m.name not in computed]
    if missing:  # a layout name without a value is a programming error, not a user one
        raise RuntimeError(f"parameters not packed: {missing}")
    return np.array(
        [_config_value(root, m.key) if m.key else float(computed[m.name]) for m in lay.Par]
    )


def _sensor_coefficients(s: Scenario) -> np.ndarray:
    """A ``layout.SensCoef`` row per ``layout.Sens`` channel, SI and radians, at the sample
    period T_s = control.period_s: the noise density N gives a sample N / sqrt(T_s) (N^2 the
    two-sided PSD), the Gauss-Markov bias its exact discrete decay and driving noise, the
    latency a whole number of ticks (rounded to the nearest)."""
    T = s.control.period_s
    root = s.model_dump()
    coef = np.zeros((lay.N_S, lay.N_SC))
    for channel in lay.Sens:
        keys = sensor_keys(channel.unit)
        noise, bias, tau, latency = (
            _config_value(root, f"sensors.{channel.name}.{key}") for key in keys
        )
        row = coef[channel]
        row[lay.SensCoef.noise_sd] = noise / math.sqrt(T)
        row[lay.SensCoef.bias_sd] = bias
        row[lay.SensCoef.bias_phi] = math.exp(-T / tau)
        row[lay.SensCoef.bias_drive] = bias * math.sqrt(-math.expm1(-2.0 * T / tau))
        row[lay.SensCoef.lag] = math.floor(latency / T + 0.5)
    return coef


def _tables(
    s: Scenario, nominal: Nominal | None, schedules: Schedules | None, laws: FlownLaws
) -> tuple[np.ndarray, dict[str, float]]:
    """One flat table array: the schedules (breakpoints, then values), the turbulence normals,
    the MPC first row, the nominal columns, the constrained MPC's tables (``cmpc`` only), the
    baseline laws' gain tables, the sensors' coefficients and standard normals and the user
    laws' parameters and initial memory; the parameters hold their offsets and lengths (and
    whether the sensors are on, their longest latency)."""
    parts: list[np.ndarray] = []
    offsets: dict[str, float] = {}
    n = 0

    def put(key: str, block: np.ndarray, count: int) -> None:
        nonlocal n
        offsets[f"{key}_off"] = float(n)
        if count >= 0:
            offsets[f"{key}_n"] = float(count)
        parts.append(np.asarray(block, float).ravel())
        n += parts[-1].size

    thr, elev, sp, ht = s.control.throttle, s.control.elevator, s.guidance.speed, s.guidance.height
    put("thr", np.concatenate([thr.x, thr.y]), len(thr.x))
    put("elev", np.concatenate([elev.x, np.radians(elev.y)]), len(elev.x))
    for key, ch in (("wnV", sp), ("wnH", ht)):
        wn = [second_order(tr, ch.overshoot_pct)[0] for tr in ch.rise_time_s]
        put(key, np.concatenate([ch.V_mps, wn]), len(ch.V_mps))
    # one row of standard normals per integration step (as many as the loop takes), drawn
    # here from the seed alone: the same turbulence in any process and for any worker count
    steps = int(s.run.t_end_s / s.run.dt_s + 0.5) if s.wind.turbulence != "none" else 0
    put("turb", normals(s, "turb", steps), steps)
    for key, Q in (("mpc", s.mpc.Q), ("latmpc", s.lateral.Q)):
        g = mpc_first_row(s.mpc.horizon_steps, s.control.period_s, Q)
        offsets[f"{key}_sum_g"] = float(g.sum())
        offsets[f"{key}_sum_gk"] = float(g @ np.arange(1, g.size + 1))
        if key == "mpc":
            g_pitch = g
    table = nominal.table if nominal is not None else np.zeros((lay.N_NOM, 2))
    put("nom", table, table.shape[1])
    put("mpc_preview", mpc_preview(table[lay.Nom.alpha], g_pitch), -1)
    if s.control.pitch == "cmpc":  # the constant QP, and the proof that the closed form is in
        design = s.mpc.horizon_steps, s.control.period_s, s.mpc.Q
        put("mpc_qp", constrained_mpc(*design), -1)
        put("mpc_bounds", mpc_preview_bounds(table[lay.Nom.alpha], *design), -1)
    else:
        offsets["mpc_qp_off"] = offsets["mpc_bounds_off"] = 0.0
    for key, name in SCHEDULE_KEYS:
        gains = np.zeros((1, 0)) if schedules is None else getattr(schedules, name)
        put(f"sched_{key}", gains, gains.shape[1])
    coef = _sensor_coefficients(s)
    C = lay.SensCoef
    sensing = bool(np.any(coef[:, [C.noise_sd, C.bias_sd, C.lag]] != 0.0))
    offsets["sens_on"] = float(sensing)
    offsets["sens_lag_max"] = float(coef[:, C.lag].max())
    put("sens", coef, -1)
    # a row of standard normals per control tick up to t_end (a tick at t = k T_s, k from 0):
    # the noise of each channel, then its bias's driving noise; none for perfect sensors.
    # The rows fill in order, so a longer run draws the same first rows.
    rows = int(s.run.t_end_s / s.control.period_s) + 2 if sensing else 0
    put("rand", normals(s, "rand", rows), rows)
    for plane, prm, mem in zip(("pitch", "lat"), laws.prm, laws.mem, strict=True):
        put(f"user_{plane}_prm", prm, prm.size)
        put(f"user_{plane}_mem", mem, mem.size)
    return np.concatenate(parts), offsets


def baseline_laws(s: Scenario) -> bool:
    """Whether ``s`` flies a law whose gain tables are designed on the nominal (a registered
    design: the baseline laws, ``schedules``)."""
    return any(c.design is not None for c in flown(s))


def sets_user_laws(s: Scenario) -> bool:
    """Whether ``s`` sets a channel to a user law (``control.user``)."""
    return "user" in (s.control.pitch, s.control.lateral)


def standard_normals(seed: int, rows: int, width: int) -> np.ndarray:
    """A (rows, width) table of standard normals drawn from ``seed`` alone (the turbulence's,
    the sensors'): the same in any process and for any worker count."""
    return np.random.default_rng(seed).standard_normal((rows, width))


def normals(s: Scenario, table: str, rows: int) -> np.ndarray:
    """``rows`` rows of the table of standard normals ``table`` (of ``NORMALS``), drawn from
    its seed in ``s``."""
    key, width = NORMALS[table]
    return standard_normals(value_at(s, key), rows, width)


def initial_state(s: Scenario, v: Vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(x0, d0) of a scenario ``filled`` with its defaults."""
    ini, g = s.initial, v.gear
    assert ini.psi_V_deg is not None and ini.pitch_deg is not None and s.mass.m_kg is not None
    phase = initial_phase(s, v)
    x0 = np.zeros(lay.N_X)
    psi_V = ini.psi_V_deg * RAD
    th = ini.theta_deg * RAD
    x0[lay.State.X], x0[lay.State.H], x0[lay.State.Y] = ini.X_m, ini.H_m, ini.Y_m
    x0[lay.State.v_xg] = ini.V_mps * math.cos(th) * math.cos(psi_V)
    x0[lay.State.v_yg] = ini.V_mps * math.sin(th)
    x0[lay.State.v_zg] = -ini.V_mps * math.cos(th) * math.sin(psi_V)
    x0[lay.State.q0 : lay.State.q3 + 1] = quat_from_euler(
        ini.yaw_deg * RAD, ini.pitch_deg * RAD, ini.roll_deg * RAD
    )
    x0[lay.State.omega_x : lay.State.omega_z + 1] = np.asarray(ini.omega_deg_s) * RAD
    x0[lay.State.m] = s.mass.m_kg * s.uncertainty.mass  # the truth's mass; the design's is m_kg
    x0[lay.State.throttle] = ini.throttle
    elev = s.control.elevator
    e0 = np.interp(ini.V_mps if elev.by == "V_mps" else 0.0, elev.x, elev.y)
    lim = v.actuators.elevator.max_deg
    x0[lay.State.delta_e] = min(lim, max(-lim, e0)) * RAD
    d0 = np.zeros(lay.N_D, dtype=np.int64)
    d0[lay.Disc.phase] = phase
    d0[lay.Disc.gear_down] = ini.H_m <= g.H_retract_m
    d0[lay.Disc.wind_on] = s.wind.crosswind_mps == 0.0 or s.wind.crosswind_onset_H_m <= ini.H_m
    return x0, d0


def pack(
    scenario: Scenario,
    vehicle: Vehicle,
    nominal: Nominal | None = None,
    schedules: Schedules | None = None,
    laws: FlownLaws = NO_USER_LAWS,
) -> Packed:
    """The arrays of one run.

    Parameters
    ----------
    scenario, vehicle : Scenario, Vehicle
        Validated configuration (degrees, units in the key names).
    nominal : Nominal, optional
        The nominal trajectory; the closed loop needs it (``nominal.design_nominal``).
    schedules : Schedules, optional
        The gain tables of the baseline laws (``schedules.cached_schedules``); a closed loop
        that flies one needs them.
    laws : FlownLaws, optional
        The user laws (``flown_laws.flown_laws``); a closed loop that flies one needs them.

    Returns
    -------
    Packed
        ``p`` (``layout.Par``, SI and radians), ``tab`` (schedules, MPC rows, the nominal),
        ``x0`` (``layout.State``) and ``d0`` (``layout.Disc``, integers).
    """
    scenario = filled(scenario, vehicle)
    check_faults(scenario, vehicle)
    if scenario.control.mode == "closed-loop" and nominal is None:
        raise ValueError("the closed loop needs a nominal trajectory (nominal.design_nominal)")
    if scenario.control.mode == "closed-loop" and schedules is None and baseline_laws(scenario):
        raise ValueError("a baseline law needs its gain tables (schedules.cached_schedules)")
    if scenario.control.mode == "closed-loop" and sets_user_laws(scenario) and not laws.flying:
        raise ValueError("a user law needs its laws (flown_laws.flown_laws)")
    # one BLAS thread: the last bits of a multithreaded solve or product depend on the thread
    # count, and a run must give the same bits in any process (a campaign's rerun, the CLI)
    with threadpool_limits(limits=1, user_api="blas"):
        tab, offsets = _tables(scenario, nominal, schedules, laws)
    p = _params(scenario, vehicle, offsets, nominal)
    x0, d0 = initial_state(scenario, vehicle)
    return Packed(p=p, tab=tab, x0=x0, d0=d0)


# ------------------------------------------------------------------ array overrides ----
# The keys whose value reaches a run only as numbers in its arrays: not through the nominal's
# design (flown without uncertainty, wind, ground effect or sensors, from rest on the centreline
# of a runway of its own: ``nominal.design_scenario``) nor the gain tables designed on it, and
# changing the size of no array. Each lands where ``pack`` puts it: the ``Par`` members
# declared with the key (through ``si``), the initial state (``initial_state``: the mass
# multiplier, the start, the crosswind's blowing at the start) or the table of normals drawn
# from the seed (``NORMALS``). ``Overrides`` writes them into a packed base.
ARRAY_KEYS = (
    "uncertainty.lift",
    "uncertainty.drag",
    "uncertainty.pitch_moment",
    "uncertainty.thrust",
    "uncertainty.mass",
    "ground_effect.delta",
    "ground_effect.H_ge_m",
    "wind.speed_mps",
    "wind.from_deg",
    "wind.shear_z0_m",
    "wind.crosswind_mps",
    "wind.crosswind_onset_H_m",
    "wind.gust.amplitude_mps",
    "wind.gust.length_m",
    "wind.gust.start_X_m",
    "wind.turbulence_seed",
    "initial.X_m",
    "initial.Y_m",
    "initial.yaw_deg",
    "runway.length_m",
    "sensors.seed",
)


def _field_check(key: str) -> Any:
    """A validator of one value of ``key`` alone, as the scenario's model checks it (its type
    and bounds, strictly)."""
    from pydantic import ConfigDict, TypeAdapter  # the shell's, on first use

    model: Any = Scenario
    *path, name = key.split(".")
    for part in path:
        model = model.model_fields[part].annotation
    info = model.model_fields[name]
    config = ConfigDict(strict=True, allow_inf_nan=False)
    return TypeAdapter(info.rebuild_annotation(), config=config)


def replaced(model: Any, key: str, value: Any) -> Any:
    """``model`` with the dotted ``key`` set to ``value``: copies along its path, unvalidated
    (the caller checks the value: ``Overrides``, the environments' dispersions)."""
    head, _, rest = key.partition(".")
    inner = value if not rest else replaced(getattr(model, head), rest, value)
    return model.model_copy(update={head: inner})


class Overrides:
    """The arrays of ``scenario`` with other values of some of its ``ARRAY_KEYS``, written into
    copies of its packed arrays (``packed``, ``pack``'s of the validated ``scenario``) where
    ``pack`` puts them, with no scenario validated or packed: ``pack``'s arrays of the scenario
    with those values, bit for bit.

    Parameters
    ----------
    scenario, vehicle : Scenario, Vehicle
        Validated (``load.validate_scenario``); ``packed`` is theirs.
    packed : Packed
        ``pack``'s arrays of them (with the nominal and gain tables they fly).
    keys : sequence of str
        The keys ``arrays`` is given values of, each in ``ARRAY_KEYS`` (else ``ValueError``).
    """

    def __init__(
        self, scenario: Scenario, vehicle: Vehicle, packed: Packed, keys: tuple[str, ...]
    ) -> None:
        unknown = [key for key in keys if key not in ARRAY_KEYS]
        if unknown:
            raise ValueError(f"not array keys: {unknown} (pack.ARRAY_KEYS)")
        self.keys = tuple(keys)
        self._scenario, self._vehicle, self._packed = scenario, vehicle, packed
        self._checks = {key: _field_check(key) for key in keys}
        self._par = {key: [m for m in lay.Par if m.key == key] for key in keys}
        p = packed.p
        self._normals = {  # the tables drawn from a seed given: (key, table, rows, offset)
            key: (table, int(p[lay.Par[f"{table}_n"]]), int(p[lay.Par[f"{table}_off"]]))
            for table, (key, _) in NORMALS.items()
            if key in keys
        }

    def arrays(self, values: dict[str, Any]) -> Packed:
        """The arrays with ``values`` (a value of every key); ``ConfigError`` for a value the
        scenario does not allow (its type or bounds; a start the gear cannot hold)."""
        from pydantic import ValidationError

        from rlv_takeoff.config.errors import describe

        s, base = self._scenario, self._packed
        p, tab = base.p.copy(), base.tab
        for key in self.keys:
            value = values[key]
            try:
                self._checks[key].validate_python(value)
            except ValidationError as exc:  # in the words of ``load.override``'s
                origin = f"scenario '{s.name}' with overrides"
                raise ConfigError(describe(exc.errors(), origin, tuple(key.split(".")))) from None
            for member in self._par[key]:
                p[member] = si(key, value)
            s = replaced(s, key, value)
        for table, rows, off in self._normals.values():
            if rows:
                width = NORMALS[table][1]
                tab = tab.copy() if tab is base.tab else tab
                tab[off : off + rows * width] = normals(s, table, rows).ravel()
        try:  # the start checks, in the words of ``load.validate_scenario``'s
            x0, d0 = initial_state(filled(s, self._vehicle), self._vehicle)
        except ConfigError as exc:
            raise ConfigError(f"scenario '{s.name}': {exc}") from None
        return Packed(p=p, tab=tab, x0=x0, d0=d0)
