"""What the paper claims for each figure, what our runs show (numbers measured from the
results folders), and where our model departs from the paper."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from rlv_takeoff.config import Scenario, load_scenario, override
from rlv_takeoff.core.layout import Phase
from rlv_takeoff.files.results import RunResults, load_results, write_results
from rlv_takeoff.scenarios import PAPER_SCENARIOS
from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies.progress import Progress, Tick, quiet

# The copy of the paper this project was built from carries its title, abstract and index
# terms but no author list, venue or year; those are left out rather than guessed.
PAPER_CITATION = (
    '"Control Design for the Autonomous Horizontal Takeoff Phase of the Reusable '
    'Launch Vehicles" (journal article: TLC guidance, MPC/IMPC attitude control)'
)


CLAIMS = {
    7: "The nominal takeoff rolls on three wheels, rotates, lifts off and climbs at a constant "
    "13 deg pitch to the safe altitude of 500 m.",
    8: "Angle of attack, elevator and pitch of the nominal: the pitch is raised to 13 deg in the "
    "two-wheel phase and held in the climb while alpha falls as the path steepens.",
    9: "With 10 % lift uncertainty TLC keeps high guidance accuracy; lift errors move the flight "
    "path, so a large alpha correction is needed.",
    10: "With 10 % drag uncertainty the acceleration is affected but the adjustable thrust "
    "absorbs it: drag errors are tracked more accurately than lift errors.",
    11: "With the pitching moment 20 % low, TLC guidance and MPC control still reach the safe "
    "altitude with high accuracy.",
    12: "With the pitching moment 20 % high, TLC guidance and MPC control still reach the safe "
    "altitude with high accuracy.",
    13: "From 1 m off the centreline, with guidance from V = 10 m/s, the PID sideslip law "
    "corrects the deviation quickly.",
    14: "With a 2 m offset and a 5 m/s crosswind at H = 20 m, the sideslip disturbance is "
    "eliminated and the attitude stays controlled.",
    15: "The heterogeneous actuators (nose wheel, rudder, ailerons) correct the lateral "
    "deviation jointly; the crosswind's effect is removed.",
    16: "On the runway the left and right main-gear loads share the roll moment so that it "
    "balances.",
    17: "In ground effect IMPC, estimating the ground-effect factor online, achieves the same "
    "control effect as MPC with a smaller elevator deflection.",
}

DEVIATIONS = (
    "Table 1's S = 1.0375 m^2 and c = 1.0186 m cannot lift 188.8 t: the reference geometry "
    "keeps the NASA winged-cone wing loading (S = 464 m^2, b = 21.5 m, c_A = 28.7 m).",
    "The alpha relation printed in (1) repeats the gamma_V one; the standard relations of "
    "this axis convention are used (docs/model.md §2).",
    "dtheta/dt: the thrust term is T(sin a cos gV + cos a sin b sin gV) (the paper prints a "
    "minus); dpsi_V/dt carries an overall minus for psi_V positive to the left and Z to the "
    "right. Both from the direction-cosine derivation, tested against the integrated model.",
    "The integrated state is the earth-frame velocity, an attitude quaternion and body rates: "
    "non-singular at V = 0 and at any attitude.",
    "Ground effect (40) as printed gives k(0) = 2.3 and a jump at 20 m; we use "
    "k(H) = 1 + delta max(0, 1 - H/H_ge) (defaults 0.15 and 20 m) on the elevator moment "
    "(docs/model.md §5).",
    "The cost (27) puts Q on u^2 but its printed minimiser (28) puts Q on the tracking error; "
    "(28) is kept.",
    "IMPC applies its K_F estimate to the elevator's moment in the moment-to-deflection "
    "mapping, not to the whole of b: on the runway the elevator must overcome a gear moment "
    "that ground effect does not scale (airborne the two are the same up to Q -> Q K_F^2).",
    "(33)-(34) mix signs; the lateral prediction is derived from this axis convention's "
    "kinematics, in stability axes, which is the joint minimiser of (36) for equal weights.",
    "On the runway the yaw channel tracks beta_c with the sideslip against the ground track "
    "(what the tyres act on) and holds the runway heading until the lateral guidance starts.",
    "The allocation (32) is made continuous: k_l = (V2 - V)/(V2 - V1) between V1 and V2.",
    "The gear's roll constraint is the exact wings-level condition, not just zero roll moment "
    "(they differ by tan(pitch) times the yaw acceleration); tyre side forces (not in the "
    "paper) are modelled, as are friction smoothing at rest and a slip regularisation.",
)

# How the nominal is indexed, for each value of guidance.clock (docs/model.md §7).
CLOCKS = {
    "events": "the nominal is indexed by the events, not by the paper's time from brake "
    "release: the rotation starts when the airspeed reaches V_R, the height reference restarts "
    "at the actual lift-off and the speed reference carries on from the lift-off speed (indexed "
    "by time, a late lift-off meets a height reference already climbing and an early one is "
    "pulled back down)",
    "time": "the nominal is indexed by time from brake release, as in the paper",
}


def deviations(clocks: dict[str, str]) -> list[str]:
    """Where our model departs from the paper, with how the nominal of the runs was indexed
    (``clocks``: each run's ``guidance.clock``); the default is read from the configuration."""
    default = Scenario().guidance.clock
    groups: dict[str, list[str]] = {}
    for name, clock in clocks.items():
        groups.setdefault(clock, []).append(name)
    lines = list(DEVIATIONS)
    for clock, names in groups.items():
        which = "the default" if clock == default else f'the default is "{default}"'
        runs = "" if len(groups) == 1 else f" ({', '.join(names)})"
        lines.append(f'guidance.clock = "{clock}"{runs}, {which}: {CLOCKS[clock]}.')
    return lines


def _m(run: RunResults, key: str) -> float:
    value = run.metrics.get(key)
    return float("nan") if value is None else float(value)


def _cfg(run: RunResults, section: str, key: str) -> float:
    """A value of the run's resolved scenario (config.json), as flown."""
    return float(run.config["scenario"][section][key])


def _event(run: RunResults, name: str) -> float:
    return next((e["t_s"] for e in run.events if e["event"] == name), float("nan"))


def _nominal_of(run: RunResults) -> pd.DataFrame:
    """The nominal of a closed-loop run (every run a finding about the nominal reads has one)."""
    if run.nominal is None:
        raise ValueError(f"{run.config['scenario']['name']} has no nominal trajectory")
    return run.nominal


def _nominal_at_H(run: RunResults, H: float) -> tuple[float, float]:
    nom = _nominal_of(run)
    i = int(np.argmax(nom["H_m"].to_numpy() >= H))
    return float(nom["t_s"].iloc[i]), float(nom["V_mps"].iloc[i])


def _controller(run: RunResults) -> str:
    sc = run.config["scenario"]
    pitch = "ideal attitude" if sc["control"]["attitude"] == "ideal" else sc["control"]["pitch"]
    delta = sc["ground_effect"]["delta"]
    ge = f"ground effect {delta * 100:+.0f} %" if delta else "no ground effect"
    return f"TLC + {pitch.upper() if pitch != 'ideal attitude' else pitch}, {ge}"


def _more_or_less(ours: float, theirs: float) -> str:
    """ "N % less" or "N % more" of ours against theirs."""
    change = (1.0 - ours / theirs) * 100.0
    return f"{abs(change):.0f} % {'less' if change >= 0 else 'more'}"


def _fig7(r: dict[str, RunResults]) -> str:
    n = r["nominal"]
    H_safe = _cfg(n, "run", "stop_at_H_m")
    t_safe, V_safe = _nominal_at_H(n, H_safe)
    return (
        f"The designed nominal rotates at V_R = {_m(n, 'V_R_nominal_mps'):.1f} m/s, lifts "
        f"off at {_m(n, 't_liftoff_nominal_s'):.1f} s and reaches {H_safe:.0f} m at "
        f"{t_safe:.1f} s and {V_safe:.1f} m/s. The closed loop ({_controller(n)}) lifts off "
        f"at {_m(n, 't_liftoff_s'):.1f} s, {_m(n, 'V_liftoff_mps'):.1f} m/s after "
        f"{_m(n, 'X_liftoff_m'):.0f} m, and tracks the nominal to "
        f"{_m(n, 'H_rms_error_m'):.2f} m rms in H and {_m(n, 'V_rms_error_mps'):.3f} m/s "
        f"rms in V."
    )


def _fig8(r: dict[str, RunResults]) -> str:
    n = r["nominal"]
    nom = _nominal_of(n)
    at_lof = nom[nom["t_s"] >= _m(n, "t_liftoff_nominal_s")]
    return (
        f"The nominal pitch rises at {_cfg(n, 'nominal', 'rotation_rate_deg_s'):g} deg/s to "
        f"{nom['pitch_deg'].max():.1f} deg; alpha goes from "
        f"{at_lof['alpha_deg'].iloc[0]:.1f} deg at lift-off to "
        f"{nom['alpha_deg'].iloc[-1]:.1f} deg at the end of the climb, and the trim "
        f"elevator of the nominal peaks at {nom['delta_e_deg'].abs().max():.1f} deg. The "
        f"closed loop uses up to {_m(n, 'max_abs_delta_e_deg'):.1f} deg, alpha within "
        f"{_m(n, 'alpha_rms_error_deg'):.3f} deg rms of its command."
    )


def _pair(r: dict[str, RunResults], names: tuple[str, str]) -> str:
    parts = []
    for name in names:
        run = r[name]
        parts.append(
            f"{name}: alpha correction up to {_m(run, 'max_abs_alpha_correction_deg'):.2f}"
            f" deg, H error {_m(run, 'H_rms_error_m'):.2f} m rms "
            f"({_m(run, 'max_abs_H_error_m'):.2f} max), V error "
            f"{_m(run, 'V_rms_error_mps'):.3f} m/s rms, lift-off at "
            f"{_m(run, 't_liftoff_s'):.1f} s"
        )
    H = {_cfg(r[n], "run", "stop_at_H_m") for n in names}
    return f"Both reach {'/'.join(f'{h:.0f}' for h in sorted(H))} m. " + "; ".join(parts) + "."


def _clock(run: RunResults) -> str:
    """How the run's nominal was indexed (guidance.clock)."""
    return str(run.config["scenario"]["guidance"]["clock"])


def _fig9(r: dict[str, RunResults]) -> str:
    names = ("lift-10", "lift+10")
    shift = abs(_m(r[names[0]], "t_liftoff_s") - _m(r[names[1]], "t_liftoff_s"))
    clocks = {_clock(r[name]) for name in names}
    if clocks == {"events"}:
        why = (
            "the height reference restarts at each run's own lift-off (guidance.clock = "
            '"events"), so the shift itself makes no height error'
        )
    elif clocks == {"time"}:
        why = (
            'with the nominal indexed by time (guidance.clock = "time") that shift is what '
            "the height error is made of"
        )
    else:
        why = "the two were flown with different guidance.clock"
    return _pair(r, names) + f" The two lift errors move the lift-off {shift:.1f} s apart; {why}."


def _fig10(r: dict[str, RunResults]) -> str:
    lo, hi = r["drag-10"], r["drag+10"]
    dT = (hi.timeseries["thrust_N"].mean() - lo.timeseries["thrust_N"].mean()) / 1e3
    ratio = min(_m(r[n], "H_rms_error_m") for n in ("lift-10", "lift+10")) / max(
        _m(r[n], "H_rms_error_m") for n in ("drag-10", "drag+10")
    )
    verdict = (
        "smaller than in the lift cases, as the paper says"
        if ratio > 1.0
        else "not smaller than in the lift cases, unlike the paper's claim"
    )
    return _pair(r, ("drag-10", "drag+10")) + (
        f" The thrust takes up the drag ({dT:+.0f} kN on average at +10 % against -10 %); "
        f"the height error is {ratio:.1f} times {verdict}."
    )


def _pitch(name: str) -> Callable[[dict[str, RunResults]], str]:
    def text(r: dict[str, RunResults]) -> str:
        run = r[name]
        ts = run.timeseries
        two = ts[ts["phase"] == Phase.TWO_WHEEL]
        K_lof = two["K_F_hat"].iloc[-1] if len(two) else float("nan")
        return (
            f"Reaches {_cfg(run, 'run', 'stop_at_H_m'):.0f} m at "
            f"{_m(run, 't_H_safe_s'):.1f} s; alpha follows its command to "
            f"{_m(run, 'alpha_rms_error_deg'):.3f} deg rms, H error "
            f"{_m(run, 'H_rms_error_m'):.2f} m rms, elevator up to "
            f"{_m(run, 'max_abs_delta_e_deg'):.1f} deg. The feedback of the MPC absorbs the "
            f"error; K_F reads the ground effect, not the moment error (K_F = {K_lof:.3f} "
            f"at lift-off, {ts['K_F_hat'].iloc[-1]:.3f} at the end of the climb): near trim "
            "a factor on the whole pitching moment cancels out of (31), and it does not "
            "move the trim either."
        )

    return text


def _settle(run: RunResults, frac: float) -> tuple[float, float]:
    """(X, t) from which the runway offset stays below ``frac`` of its start, on the ground."""
    ts = run.timeseries
    ts = ts[ts["phase"] != Phase.AIRBORNE]
    Y0 = abs(ts["Y_m"].iloc[0])
    big = np.nonzero(np.abs(ts["Y_m"].to_numpy()) > frac * Y0)[0]
    i = min(int(big[-1]) + 1, len(ts) - 1) if big.size else 0
    return float(ts["X_m"].iloc[i]), float(ts["t_s"].iloc[i])


K_F_SETTLE_S = 1.0  # s of free pitch the K_F estimate is given to converge before Fig. 17 reads it
SETTLED = 0.1  # an offset counts as corrected below this fraction of its start
BETA_SETTLED_DEG = 0.5  # sideslip counts as rejected below this


def _fig13(r: dict[str, RunResults]) -> str:
    run = r["lateral-offset-1m"]
    X, t = _settle(run, SETTLED)
    Y0 = _cfg(run, "initial", "Y_m")
    under = -min(0.0, float(np.sign(Y0) * run.timeseries["Y_m"].min()))
    return (
        f"Y falls below {SETTLED * 100:.0f} % of the {Y0:g} m offset for good after "
        f"{X:.0f} m ({t:.1f} s), with an overshoot of {under:.3f} m; beta_c peaks at "
        f"{run.timeseries['beta_cmd_deg'].abs().max():.2f} deg."
    )


def _after_crosswind_step(run: RunResults) -> tuple[float, float, float]:
    """The largest |beta|, the time until |beta| stays below BETA_SETTLED_DEG and the largest
    |Y|, from the crosswind's onset (a steady step at a height, not a gust) on."""
    ts, onset = run.timeseries, _event(run, "crosswind_onset")
    after = ts[ts["t_s"] > onset]
    big = after[after["beta_deg"].abs() >= BETA_SETTLED_DEG]
    back = float(big["t_s"].iloc[-1] - onset) if len(big) else 0.0
    return float(after["beta_deg"].abs().max()), back, float(after["Y_m"].abs().max())


def _fig14(r: dict[str, RunResults]) -> str:
    run = r["crosswind"]
    peak, back, _ = _after_crosswind_step(run)
    return (
        f"The {_cfg(run, 'wind', 'crosswind_mps'):g} m/s crosswind step at "
        f"{_cfg(run, 'wind', 'crosswind_onset_H_m'):g} m raises beta to {peak:.2f} deg; it "
        f"is back below {BETA_SETTLED_DEG} deg {back:.1f} s later and the nose crabs "
        f"{run.timeseries['yaw_deg'].iloc[-1]:.2f} deg into the wind; roll stays within "
        f"{_m(run, 'max_abs_roll_deg'):.2f} deg."
    )


def _fig15(r: dict[str, RunResults]) -> str:
    run = r["crosswind"]
    X, _ = _settle(run, SETTLED)
    _, _, Ymax = _after_crosswind_step(run)
    ts = run.timeseries
    Y0 = _cfg(run, "initial", "Y_m")
    return (
        f"The {Y0:g} m offset stays below {SETTLED * abs(Y0):g} m from {X:.0f} m down the "
        f"runway on (nose wheel first, the rudder taking over between "
        f"{_cfg(run, 'lateral', 'V1_mps'):g} and {_cfg(run, 'lateral', 'V2_mps'):g} m/s); "
        f"after the crosswind step at {_cfg(run, 'wind', 'crosswind_onset_H_m'):g} m |Y| stays "
        f"below {Ymax:.2f} m, with up to "
        f"{ts['delta_r_deg'].abs().max():.1f} deg of rudder and "
        f"{ts['delta_a_deg'].abs().max():.1f} deg of aileron; Y = "
        f"{_m(run, 'Y_final_m'):.3f} m at {_cfg(run, 'run', 'stop_at_H_m'):.0f} m."
    )


def _fig16(r: dict[str, RunResults]) -> str:
    ts = r["crosswind"].timeseries
    ground = ts[ts["phase"] != Phase.AIRBORNE]
    diff = (ground["P_ml_N"] - ground["P_mr_N"]).abs().max() / 1e3
    roll = ground["roll_deg"].abs().max()
    return (
        f"The main-gear loads fall from {ground['P_ml_N'].iloc[0] / 1e3:.0f} kN each at "
        f"brake release to zero at lift-off as the lift grows; while the offset is corrected "
        f"they differ by up to {diff:.1f} kN, which holds the roll moment (on the runway "
        f"|roll| stays below {roll:.1g} deg)."
    )


def _fig17(r: dict[str, RunResults]) -> str:
    mpc, impc = r["ground-effect-mpc"], r["ground-effect-impc"]
    de_m, de_i = _m(mpc, "max_abs_delta_e_deg"), _m(impc, "max_abs_delta_e_deg")
    ts = impc.timeseries
    H_ge = _cfg(impc, "ground_effect", "H_ge_m")
    free = ts[(ts["phase"] != Phase.THREE_WHEEL) & (ts["H_m"] < H_ge)]
    settled = free[free["t_s"] >= free["t_s"].iloc[0] + K_F_SETTLE_S]
    err = float(((settled["K_F_hat"] / settled["k_ge_true"]) - 1.0).abs().max()) * 100
    return (
        f"IMPC peaks at {de_i:.1f} deg of elevator against {de_m:.1f} deg for MPC "
        f"({_more_or_less(de_i, de_m)}), tracks alpha to "
        f"{_m(impc, 'alpha_rms_error_deg'):.3f} deg rms against "
        f"{_m(mpc, 'alpha_rms_error_deg'):.3f} and H to {_m(impc, 'H_rms_error_m'):.2f} m "
        f"against {_m(mpc, 'H_rms_error_m'):.2f} m rms; its K_F estimate stays within "
        f"{err:.1f} % of the true factor in ground effect (below {H_ge:g} m) after the "
        f"first {K_F_SETTLE_S:g} s of free pitch."
    )


@dataclass(frozen=True)
class Finding:
    """What our runs show for one figure, computed from the runs it ``needs``."""

    needs: tuple[str, ...]
    text: Callable[[dict[str, RunResults]], str]


FINDINGS: dict[int, Finding] = {
    7: Finding(("nominal",), _fig7),
    8: Finding(("nominal",), _fig8),
    9: Finding(("lift-10", "lift+10"), _fig9),
    10: Finding(("drag-10", "drag+10", "lift-10", "lift+10"), _fig10),
    11: Finding(("pitch-moment-20",), _pitch("pitch-moment-20")),
    12: Finding(("pitch-moment+20",), _pitch("pitch-moment+20")),
    13: Finding(("lateral-offset-1m",), _fig13),
    14: Finding(("crosswind",), _fig14),
    15: Finding(("crosswind",), _fig15),
    16: Finding(("crosswind",), _fig16),
    17: Finding(("ground-effect-mpc", "ground-effect-impc"), _fig17),
}


def unsuccessful(runs: dict[str, RunResults]) -> dict[str, str]:
    """The runs that did not succeed, with their reasons."""
    return {
        name: str(run.metrics.get("failure_reason") or run.metrics.get("outcome"))
        for name, run in runs.items()
        if run.metrics.get("outcome") != "success"
    }


def finding(number: int, runs: dict[str, RunResults]) -> str:
    """What our runs show for figure ``number``; withheld, with the reason, when a run it
    needs is missing or did not succeed (a failed run cannot confirm or refute a claim)."""
    spec = FINDINGS[number]
    missing = [name for name in spec.needs if name not in runs]
    if missing:
        return f"Not available: no results of {', '.join(missing)}."
    failed = unsuccessful({name: runs[name] for name in spec.needs})
    if failed:
        return (
            "Not available: "
            + "; ".join(f"{name} did not succeed ({why})" for name, why in failed.items())
            + "."
        )
    return spec.text(runs)


def run_scenarios(
    out: Path,
    names: tuple[str, ...] = PAPER_SCENARIOS,
    t_end_s: float | None = None,
    csv: bool = False,
    progress: Progress = quiet,
) -> dict[str, RunResults]:
    """Simulate each built-in scenario into ``out/NAME`` (with CSV copies if ``csv``) and read
    the folders back, telling ``progress`` "simulated NAME" after each; ``t_end_s`` caps the
    simulated time (a reduced run)."""
    runs = {}
    for k, name in enumerate(names, 1):
        scenario, vehicle = load_scenario(name)
        if t_end_s is not None:
            scenario = override(scenario, run={"t_end_s": min(t_end_s, scenario.run.t_end_s)})
        write_results(simulate(scenario, vehicle), out / name, csv=csv)
        runs[name] = load_results(out / name)
        progress(Tick(f"simulated {name}", k, len(names)))
    return runs
