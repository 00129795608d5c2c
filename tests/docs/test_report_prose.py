"""The report's words hold for the runs it describes: a default it states is read from the
configuration, a mechanism it names is the one the runs flew, a disturbance is called what it
is (issue 20, items 6 and 18)."""

from __future__ import annotations

import copy
import html
import typing

import pytest

from rlv_takeoff.config import Scenario, load_scenario
from rlv_takeoff.config.scenario import Guidance
from rlv_takeoff.studies.paper import CLOCKS, deviations, finding, run_scenarios
from rlv_takeoff.views.figures import FIGURES
from rlv_takeoff.views.report import write_report


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("prose")
    return out, run_scenarios(out, names=("nominal", "lift-10", "lift+10", "crosswind"))


def _as(run, clock):
    """The run as if flown with ``guidance.clock = clock`` (its config.json edited)."""
    edited = copy.deepcopy(run)
    edited.config["scenario"]["guidance"]["clock"] = clock
    return edited


def test_every_clock_has_its_words():
    assert set(CLOCKS) == set(typing.get_args(Guidance.model_fields["clock"].annotation))


def test_the_report_states_the_clock_the_runs_flew_and_the_default_from_the_models(runs):
    out, flown = runs
    default = Scenario().guidance.clock
    for number in FIGURES:
        (out / f"fig{number}.png").write_bytes(b"")
    figures = {number: out / f"fig{number}.png" for number in FIGURES}
    text = html.unescape(write_report(flown, figures, out).read_text())
    deviation = text.split("Deviations from the paper")[1].split("</ul>")[0]
    assert f'guidance.clock = "{default}", the default: {CLOCKS[default]}.' in deviation
    assert "off by default" not in deviation and "indexed by time;" not in deviation
    other = next(clock for clock in CLOCKS if clock != default)
    lines = deviations({"nominal": default, "lift-10": other})
    assert f'guidance.clock = "{other}" (lift-10), the default is "{default}": ' in lines[-1]
    assert f'guidance.clock = "{default}" (nominal), the default: ' in lines[-2]


def test_fig9_explains_the_lift_off_shift_by_the_clock_flown(runs):
    _, flown = runs
    assert {flown[n].config["scenario"]["guidance"]["clock"] for n in flown} == {"events"}
    events = finding(9, flown)
    assert "restarts at each run's own lift-off" in events and "time-indexed" not in events
    timed = finding(9, {n: _as(flown[n], "time") for n in ("lift-10", "lift+10")})
    assert 'indexed by time (guidance.clock = "time") that shift is what the height' in timed
    mixed = finding(9, {"lift-10": flown["lift-10"], "lift+10": _as(flown["lift+10"], "time")})
    assert "different guidance.clock" in mixed


def test_the_crosswind_step_is_no_gust(runs):
    _, flown = runs
    sc, _ = load_scenario("crosswind")
    assert sc.wind.gust.amplitude_mps == 0.0  # a steady step at a height, not wind.gust
    title = FIGURES[14].title
    assert "gust" not in title.lower()
    step = f"{sc.wind.crosswind_mps:g} m/s crosswind step at {sc.wind.crosswind_onset_H_m:g} m"
    assert step in title and f"{sc.initial.Y_m:g} m offset" in title
    for number in (14, 15):
        text = finding(number, flown)
        assert "gust" not in text.lower() and "crosswind step at" in text, number
