"""Every number the docs quote as a result is what a run (or the configuration) gives now
(issue 20, item 6): each entry of QUOTES names a file, the sentence that quotes the numbers
(its numbers are the regex's groups) and how to measure them. A number rounded in the text
must round to the measurement: within half a unit of its last digit, unless the entry says
otherwise. A sentence that is edited no longer matches and fails here: update its entry.

Wall-clock times and sizes are not here: the docs state them as measured by a named command
on a date, or `tests/studies/test_reproduce.py` checks them (the size of a reproduce folder)."""

from __future__ import annotations

import re
import tempfile
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from rlv_takeoff import simulate
from rlv_takeoff.cli.reproduce import DISPERSION_RUNS, ENVELOPE_POINTS
from rlv_takeoff.config import load_scenario, override
from rlv_takeoff.files.results import nominal_frame
from rlv_takeoff.studies.campaign import load_spec
from rlv_takeoff.studies.campaign.spec import resolve
from rlv_takeoff.studies.envelope import DEFAULT_POINTS, ROWS, TIME_LIMIT_S

pytestmark = pytest.mark.compiled  # each number is measured from a run

ROOT = Path(__file__).parents[2]
NUMBER = re.compile(r"[−-]?[\d,]*\.?\d+")


@cache
def text(doc: str) -> str:
    """The file with its line breaks and indents as single spaces (sentences wrap)."""
    return re.sub(r"\s+", " ", (ROOT / doc).read_text())


@cache
def metrics(name: str = "nominal", **overrides: object) -> dict:
    scenario, vehicle = load_scenario(name, overrides=overrides)
    return simulate(scenario, vehicle).metrics


def m(key: str, name: str = "nominal", **overrides: object) -> float:
    return float(metrics(name, **overrides)[key])


def clock_gap(key: str, overrides: dict[str, float]) -> tuple[float, float, float]:
    """``key`` on the time clock less on the events clock, then on each (events, time)."""
    events, time = m(key, **overrides), m(key, **{**overrides, **CLOCK_TIME})
    return time - events, events, time


@cache
def nominal_trajectory() -> tuple[float, ...]:
    """The designed nominal's lift-off (t, V) and its state at 500 m (t, θ, α, V)."""
    nominal = simulate("nominal").nominal
    assert nominal is not None
    frame = nominal_frame(nominal)
    t = frame["t_s"].to_numpy()
    at_500 = frame.iloc[int(np.argmax(frame["H_m"].to_numpy() >= 500.0))]
    return (
        nominal.t_liftoff,
        float(np.interp(nominal.t_liftoff, t, frame["V_mps"].to_numpy())),
        *(float(at_500[k]) for k in ("t_s", "theta_deg", "alpha_deg", "V_mps")),
    )


@cache
def scenario_example() -> tuple[float, ...]:
    """docs/scenario.md's example file, flown: success, |Y| at lift-off [cm], the lift-off's
    delay behind the undisturbed nominal [s], the safe altitude [m]."""
    block = re.search(r"```toml\n(.*?)```", (ROOT / "docs/scenario.md").read_text(), re.S)
    assert block is not None
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "my-case.toml"
        path.write_text(block.group(1))
        scenario, vehicle = load_scenario(path)
    got = simulate(scenario, vehicle).metrics
    assert got["success"], got["failure_reason"]
    return (
        abs(got["Y_liftoff_m"]) * 100.0,
        got["t_liftoff_s"] - m("t_liftoff_s"),
        scenario.run.stop_at_H_m,
    )


@cache
def with_sensors(seed: int) -> dict:
    """`nominal` with docs/disturbances.md's typical sensor set, drawn with ``seed``."""
    blocks = re.findall(r"```toml\n(.*?)```", (ROOT / "docs/disturbances.md").read_text(), re.S)
    sensors = tomllib.loads(next(b for b in blocks if b.startswith("[sensors]")))["sensors"]
    base, vehicle = load_scenario("nominal")
    got = simulate(override(base, sensors={**sensors, "seed": seed}), vehicle).metrics
    assert got["success"], got["failure_reason"]
    return got


def clock_ratio(name: str) -> float:
    """The height error of ``name`` with the events clock over that with the time clock."""
    events = m("H_rms_error_m", name, **{"guidance.clock": "events"})
    return events / m("H_rms_error_m", name, **{"guidance.clock": "time"})


def steady_crosswind(key: str, sign: float = 1.0) -> list[float]:
    """``key`` of `nominal` in a steady 15 m/s crosswind from brake release, either way."""
    return [
        sign * m(key, **{"wind.crosswind_mps": w, "wind.crosswind_onset_H_m": 0.0})
        for w in (-15.0, 15.0)
    ]


def performance(pattern: str) -> float:
    found = re.search(pattern, text("docs/performance.md"))
    assert found is not None, pattern
    return float(found.group(1))


def rto(condition: str) -> dict:
    return metrics("wet-runway-rto", **{"runway.condition": condition})


CLOCK_TIME = {"guidance.clock": "time"}
HEAD, TAIL = ({"wind.speed_mps": 10.0, "wind.from_deg": d} for d in (0.0, 180.0))


@dataclass(frozen=True)
class Quote:
    doc: str
    pattern: str  # the quoting sentence as a regex, on single spaces; a group per number
    measure: Callable[[], tuple[float, ...]]
    tol: float | None = None  # None: half a unit of each number's last digit

    def __str__(self) -> str:
        return f"{self.doc}: {self.pattern[:50]}"


QUOTES = (
    # README.md
    Quote("README.md", r"it needs ([\d,]+) m\)", lambda: (m("X_liftoff_m"),)),
    Quote("README.md", r"a (\d+)-case Monte Carlo campaign", lambda: (DISPERSION_RUNS,), tol=0),
    Quote(
        "README.md",
        r"one call of about (\d+) ms on a 2-core machine, a real-time factor ([\d.]+) times",
        lambda: (
            performance(r"\| closed-loop `nominal` takeoff[^|]*\| \*\*([\d.]+) ms\*\*"),
            performance(r"\| ours / JSBSim[^|]*\| \*\*([\d.]+)×\*\*"),
        ),
    ),
    # docs/scenario.md
    Quote("docs/scenario.md", r"\((\d+) cm off at lift-off\)", lambda: scenario_example()[:1]),
    Quote(
        "docs/scenario.md",
        r"lifts off about ([\d.]+) s later than the undisturbed case",
        lambda: scenario_example()[1:2],
    ),
    Quote(
        "docs/scenario.md",
        r"reaches the safe altitude \((\d+) m\)",
        lambda: scenario_example()[2:],
        tol=0,
    ),
    # docs/disturbances.md
    Quote(
        "docs/disturbances.md",
        r"its first lift-off is at ([\d,]+) m instead of ([\d,]+) m, as gusts lift the vehicle "
        r"off early, and it skips \((\d+) soft touchdowns, the metric `recontacts`\) until its "
        r"last lift-off, the takeoff's, at ([\d,]+) m",
        lambda: (
            m("X_first_liftoff_m", "turbulence-moderate"),
            m("X_liftoff_m"),
            m("recontacts", "turbulence-moderate"),
            m("X_liftoff_m", "turbulence-moderate"),
        ),
    ),
    Quote(
        "docs/disturbances.md",
        r"a 10 m/s headwind shortens the closed loop's ground roll from ([\d,]+) m to ([\d,]+) m "
        r"and a 10 m/s tailwind lengthens it to ([\d,]+) m",
        lambda: tuple(m("X_liftoff_m", **wind) for wind in ({}, HEAD, TAIL)),
    ),
    Quote(
        "docs/disturbances.md",
        r"the height error against the reference flown is ([\d.]+), ([\d.]+) and ([\d.]+) m rms "
        r"\(([\d.]+) m with perfect sensors\)",
        lambda: (*(with_sensors(s)["H_rms_error_m"] for s in (1, 2, 3)), m("H_rms_error_m")),
    ),
    Quote(
        "docs/disturbances.md",
        r"the ground roll wanders up to ([\d.]+), ([\d.]+) and ([\d.]+) m off the centreline",
        lambda: tuple(with_sensors(s)["max_abs_Y_ground_m"] for s in (1, 2, 3)),
    ),
    # docs/model.md
    Quote(
        "docs/model.md",
        r"\(([\d.]+) m/s for the default vehicle, so V_R = ([\d.]+) m/s\)",
        lambda: (m("V_nose_lift_authority_mps"), m("V_R_nominal_mps")),
    ),
    Quote(
        "docs/model.md",
        r"The default nominal lifts off at ([\d.]+) s and ([\d.]+) m/s and reaches 500 m at "
        r"([\d.]+) s with θ = ([\d.]+)°, α = ([\d.]+)°, V = ([\d.]+) m/s",
        nominal_trajectory,
    ),
    Quote(
        "docs/model.md",
        r"with −22 % lift the events clock first leaves the runway ([\d,]+) m earlier than the "
        r"time clock \(([\d,]+) m against ([\d,]+) m\)",
        lambda: clock_gap("X_first_liftoff_m", {"uncertainty.lift": 0.78}),
    ),
    Quote(
        "docs/model.md",
        r"its takeoff's lift-off, the last one, is ([\d,]+) m earlier \(([\d,]+) m against "
        r"([\d,]+) m\), and it crosses the 35 ft screen ([\d,]+) m later \(([\d,]+) m against "
        r"([\d,]+) m\)",
        lambda: (
            *clock_gap("X_liftoff_m", {"uncertainty.lift": 0.78}),
            *(-g for g in clock_gap("X_screen_m", {"uncertainty.lift": 0.78})[:1]),
            *clock_gap("X_screen_m", {"uncertainty.lift": 0.78})[1:],
        ),
    ),
    Quote(
        "docs/model.md",
        r"with \+15 % mass (\d+) m earlier first, (\d+) m earlier last and (\d+) m later at the "
        r"screen",
        lambda: (
            clock_gap("X_first_liftoff_m", {"uncertainty.mass": 1.15})[0],
            clock_gap("X_liftoff_m", {"uncertainty.mass": 1.15})[0],
            -clock_gap("X_screen_m", {"uncertainty.mass": 1.15})[0],
        ),
        tol=5.0,  # quoted to the tens
    ),
    Quote(
        "docs/model.md",
        r"the nominal's falls (\d+) %\)",
        lambda: ((1.0 - clock_ratio("nominal")) * 100.0,),
    ),
    Quote(
        "docs/model.md",
        r"`drag\+10` \(([\d.]+) → ([\d.]+) m rms: it lifts off ([\d.]+) s early",
        lambda: (
            m("H_rms_error_m", "drag+10", **CLOCK_TIME),
            m("H_rms_error_m", "drag+10"),
            m("t_liftoff_nominal_s", "drag+10") - m("t_liftoff_s", "drag+10"),
        ),
    ),
    Quote(
        "docs/model.md",
        r"`drag−10` \(([\d.]+) → ([\d.]+) m:",
        lambda: (m("H_rms_error_m", "drag-10", **CLOCK_TIME), m("H_rms_error_m", "drag-10")),
    ),
    Quote(
        "docs/model.md",
        r"`ground-effect-mpc` \(\+(\d+) %\)",
        lambda: ((clock_ratio("ground-effect-mpc") - 1.0) * 100.0,),
    ),
    Quote(
        "docs/model.md",
        r"\|Y\| on the runway at most ([\d.]+) m at ±15 m/s, rudder at most (\d+)°, roll at "
        r"most ([\d.]+)°",
        lambda: (
            max(steady_crosswind("max_abs_Y_ground_m")),
            max(steady_crosswind("max_abs_delta_r_deg")),
            max(steady_crosswind("max_abs_roll_deg")),
        ),
    ),
    Quote(
        "docs/model.md",
        r"in the ±15 m/s runs the least leg load is a tension of ([\d.]+) kN",
        lambda: (max(steady_crosswind("min_main_leg_load_N", -1e-3)),),
    ),
    # docs/field-length.md
    Quote(
        "docs/field-length.md",
        r"V1 defaults to V_R \(([\d.]+) m/s for the default vehicle\)",
        lambda: (m("V_R_nominal_mps"),),
    ),
    Quote(
        "docs/field-length.md",
        r"from the decision at ([\d.]+) m/s the default vehicle stops in (\d+) m dry and "
        r"([\d,]+) m wet \(`wet-runway-rto`: X_stop ([\d,]+) m against ([\d,]+) m dry\)",
        lambda: (
            rto("wet")["V_recognition_mps"],
            rto("dry")["X_stop_m"] - rto("dry")["X_recognition_m"],
            rto("wet")["X_stop_m"] - rto("wet")["X_recognition_m"],
            rto("wet")["X_stop_m"],
            rto("dry")["X_stop_m"],
        ),
    ),
    # docs/envelope.md: counts of the configuration
    Quote("docs/envelope.md", r"sweeps every row at (\d+) points", lambda: (DEFAULT_POINTS,), 0),
    Quote(
        "docs/envelope.md",
        r"the (\d+) runs of the default\)",
        lambda: (len(ROWS) * DEFAULT_POINTS,),
        tol=0,
    ),
    Quote("docs/envelope.md", r"at its time limit \((\d+) s\)", lambda: (TIME_LIMIT_S,), 0),
    Quote(
        "docs/envelope.md",
        r"sweeps the envelope at (\d+) points per row",
        lambda: (ENVELOPE_POINTS,),
        tol=0,
    ),
    Quote(
        "docs/envelope.md",
        r"so its (\d+) runs cost no start-up",
        lambda: (len(ROWS) * ENVELOPE_POINTS,),
        tol=0,
    ),
    # docs/campaigns.md: the built-in specs
    Quote(
        "docs/campaigns.md",
        r"`lift-envelope` is a (\d+)-case grid",
        lambda: (resolve(load_spec("lift-envelope").spec).n_cases,),
        tol=0,
    ),
    Quote(
        "docs/campaigns.md",
        r"`paper-dispersion` is ([\d,]+) dispersed takeoffs",
        lambda: (load_spec("paper-dispersion").spec.runs,),
        tol=0,
    ),
    Quote(
        "docs/campaigns.md",
        r"`joint-dispersion` is ([\d,]+) takeoffs",
        lambda: (load_spec("joint-dispersion").spec.runs,),
        tol=0,
    ),
)


def baseline(key: str, name: str, **laws: str) -> float:
    return m(key, name, **{f"control.{k}": v for k, v in laws.items()})


PITCH_LAWS = ("impc", "lqr", "pid")


def pitch_laws(key: str, name: str = "nominal") -> tuple[float, ...]:
    return tuple(baseline(key, name, pitch=law) for law in PITCH_LAWS)


# the baseline laws' gain tables take seconds to design: docs/controllers.md, marked slow
SLOW_QUOTES = (
    Quote(
        "docs/controllers.md",
        r"\| lift-off \[s\] \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|",
        lambda: pitch_laws("t_liftoff_s"),
    ),
    Quote(
        "docs/controllers.md",
        r"\| largest pitch \[°\] \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|",
        lambda: pitch_laws("max_pitch_deg"),
    ),
    Quote(
        "docs/controllers.md",
        r"\| least tail clearance \[m\] \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|",
        lambda: pitch_laws("min_tail_clearance_m"),
    ),
    Quote(
        "docs/controllers.md",
        r"\| largest elevator \[°\] \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|",
        lambda: pitch_laws("max_abs_delta_e_deg"),
    ),
    Quote(
        "docs/controllers.md",
        r"the pitch LQR needs ([\d.]+)° of elevator, the PID ([\d.]+)° and IMPC ([\d.]+)°; the "
        r"PID's pitch reaches ([\d.]+)° \(tail clearance ([\d.]+) m\)",
        lambda: (
            baseline("max_abs_delta_e_deg", "pitch-moment-20", pitch="lqr"),
            baseline("max_abs_delta_e_deg", "pitch-moment-20", pitch="pid"),
            baseline("max_abs_delta_e_deg", "pitch-moment-20", pitch="impc"),
            baseline("max_pitch_deg", "pitch-moment-20", pitch="pid"),
            baseline("min_tail_clearance_m", "pitch-moment-20", pitch="pid"),
        ),
    ),
    Quote(
        "docs/controllers.md",
        r"the largest sideslip is ([\d.]+)° with the lateral MPC, ([\d.]+)° with the PID, "
        r"([\d.]+)° with the LQR",
        lambda: tuple(
            baseline("max_abs_beta_deg", "lateral-offset-2m", lateral=law)
            for law in ("mpc", "pid", "lqr")
        ),
    ),
)


def quoted(quote: Quote) -> list[str]:
    """The numbers as the text writes them; the sentence must be there exactly once."""
    found = re.findall(quote.pattern, text(quote.doc))
    assert len(found) == 1, f"{quote}: found {len(found)} times; update QUOTES"
    groups = found[0] if isinstance(found[0], tuple) else (found[0],)
    assert all(NUMBER.fullmatch(g) for g in groups), groups
    return list(groups)


def agrees(number: str, value: float, tol: float | None = None) -> bool:
    """Whether ``number`` as written (thousands commas, a typographic minus) is ``value``
    within ``tol``, by default half a unit of its last digit."""
    plain = number.replace(",", "").replace("−", "-")
    if tol is None:
        tol = 0.5 * 10.0 ** -len(plain.partition(".")[2])
    return abs(float(plain) - value) <= tol + 1e-9


def check(quote: Quote) -> None:
    written = quoted(quote)
    measured = quote.measure()
    assert len(measured) == len(written), quote
    for number, value in zip(written, measured, strict=True):
        assert agrees(number, value, quote.tol), (
            f"{quote.doc} quotes {number} where a run gives {value:.6g}: {quote.pattern}"
        )


@pytest.mark.parametrize("quote", QUOTES, ids=str)
def test_the_docs_quote_what_a_run_gives(quote):
    check(quote)


@pytest.mark.slow
@pytest.mark.parametrize("quote", SLOW_QUOTES, ids=str)
def test_the_controllers_numbers_are_what_a_run_gives(quote):
    check(quote)


def test_a_number_agrees_only_to_its_last_digit():
    """The old numbers of the docs fail: 2.5 s for 1.43 s, 0.46° for 0.466°, 1.44 m for 1.38."""
    assert agrees("1.4", 1.43) and not agrees("2.5", 1.43)
    assert agrees("0.47", 0.466) and not agrees("0.46", 0.466)
    assert agrees("2,707", 2707.42) and not agrees("2,707", 2708.0)
    assert agrees("−0.5", -0.54) and not agrees("1.44", 1.38)
    assert agrees("680", 676.8, tol=5.0) and not agrees("60", 60.5, tol=0)
