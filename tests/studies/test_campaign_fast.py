"""A campaign's cases flown from one packed base: the arrays ``pack.Overrides`` writes are
``pack``'s of the case's own scenario, bit for bit, for every key it takes (and it refuses the
values the scenario refuses); a case flown so gives the row ``simulate`` gives it, time series
or not; a key that changes the design flies each case as a scenario of its own."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from rlv_takeoff.config import ConfigError, load_scenario, override, validate_scenario
from rlv_takeoff.config.keys import nest, value_at
from rlv_takeoff.core._jit import core_digest
from rlv_takeoff.design.pack import ARRAY_KEYS, Overrides
from rlv_takeoff.simulation.flight import prepare
from rlv_takeoff.studies.campaign import cases
from rlv_takeoff.studies.campaign.cases import Job, base_of, case_row, job_scenario, run_case

ARRAYS = ("p", "tab", "x0", "d0")


@pytest.fixture(scope="module")
def base():
    """The nominal with every table an array key reaches: turbulence and a noisy sensor (their
    normals drawn from their seeds), a crosswind that starts above the runway."""
    scenario, _ = load_scenario("nominal")
    scenario = override(
        scenario,
        wind={"turbulence": "light", "crosswind_mps": 3.0},
        sensors={"V": {"noise_mps_per_rtHz": 0.01}},
        run={"t_end_s": 2.0},
    )
    scenario, vehicle = validate_scenario(scenario)
    return scenario, vehicle, prepare(scenario, vehicle)[0]


def _values(scenario, key):
    """Values of ``key`` to write: its own, others inside its bounds, zero (a crosswind that
    blows from the start, a seed), and ones the scenario refuses."""
    own = value_at(scenario, key)
    if isinstance(own, int):
        return [own, own + 7, 2**40, -1, 1.5]
    return [own, 0.0, own * 1.07 + 0.3, -own - 0.2, 0.5, 25.0, -1.0, 1e9, True]


def _packed(scenario, key, value):
    """``pack``'s arrays of the scenario with ``key`` at ``value`` (validated, designed)."""
    return prepare(*validate_scenario(override(scenario, **nest({key: value}))))[0]


@pytest.mark.parametrize("key", ARRAY_KEYS)
def test_the_overrides_are_packs_arrays_bit_for_bit(base, key):
    scenario, vehicle, packed = base
    overrides = Overrides(scenario, vehicle, packed, (key,))
    flown = 0
    for value in _values(scenario, key):
        try:
            expected = _packed(scenario, key, value)
        except ConfigError as exc:  # the overrides refuse it, in the same words
            with pytest.raises(ConfigError) as refused:
                overrides.arrays({key: value})
            assert str(refused.value) == str(exc), key
            continue
        arrays = overrides.arrays({key: value})
        for name in ARRAYS:
            a, b = getattr(arrays, name), getattr(expected, name)
            assert a.dtype == b.dtype and np.array_equal(a, b), (key, value, name)
        flown += 1
    assert flown >= 2  # the key was written, not only refused


def test_several_keys_at_once_and_the_base_left_as_it_was(base):
    scenario, vehicle, packed = base
    values = {"uncertainty.lift": 1.05, "initial.Y_m": -1.5, "wind.crosswind_mps": 0.0}
    values |= {"wind.turbulence_seed": 11, "sensors.seed": 12, "uncertainty.mass": 0.97}
    before = [getattr(packed, name).copy() for name in ARRAYS]
    arrays = Overrides(scenario, vehicle, packed, tuple(values)).arrays(values)
    expected = prepare(*validate_scenario(override(scenario, **nest(values))))[0]
    for name, was in zip(ARRAYS, before, strict=True):
        assert np.array_equal(getattr(arrays, name), getattr(expected, name)), name
        assert np.array_equal(getattr(packed, name), was), name
    with pytest.raises(ValueError, match=r"runway\.mu"):  # it changes the nominal's design
        Overrides(scenario, vehicle, packed, ("runway.mu",))


def _job(**run):
    scenario, _ = load_scenario("nominal")
    if run:
        scenario = override(scenario, run=run)
    return Job(job_scenario(validate_scenario(scenario)[0]), "fast", 7, 60.0, core_digest())


def _same_row(a, b):
    assert set(a) == set(b)
    for key, value in a.items():
        if key == "wall_s":
            continue
        other = b[key]
        if isinstance(value, float) and math.isnan(value):
            assert isinstance(other, float) and math.isnan(other), key
        else:
            assert value == other and type(value) is type(other), (key, value, other)


CASES = [  # dispersed takeoffs, a start beyond the runway's edge, a value out of bounds
    {"uncertainty.lift": 0.93, "wind.crosswind_mps": -4.0, "initial.Y_m": 2.0},
    {"uncertainty.lift": 1.08, "wind.crosswind_mps": 0.0, "initial.Y_m": -1.0},
    {"uncertainty.lift": 1.0, "wind.crosswind_mps": 2.5, "initial.Y_m": 40.0},
    {"uncertainty.lift": -0.1, "wind.crosswind_mps": 1.0, "initial.Y_m": 0.0},
]


def test_a_case_from_the_packed_base_is_the_row_simulate_gives(monkeypatch):
    job = _job()
    full = base_of(job)  # logged at every step: the metrics are the same at any log rate
    slow = [run_case(job, full, case, inputs) for case, inputs in enumerate(CASES)]
    assert [r["status"] for r in slow[2:]] == ["invalid", "invalid"]
    assert slow[0]["success"] and slow[1]["success"]

    def no_simulate(scenario):
        raise AssertionError("simulated")

    monkeypatch.setattr(cases, "simulate", no_simulate)  # the takeoffs fly from the base
    for case, inputs in enumerate(CASES[:2]):
        _same_row(case_row(job, case, inputs), slow[case])
    monkeypatch.undo()
    for case, inputs in enumerate(CASES[2:], 2):  # the case's own scenario says why
        _same_row(case_row(job, case, inputs), slow[case])


def test_a_key_that_changes_the_design_flies_its_own_scenario(monkeypatch):
    job = _job(t_end_s=3.0)
    inputs = {"runway.mu": 0.03, "uncertainty.lift": 1.02}
    expected = run_case(job, base_of(job), 0, inputs)
    _same_row(case_row(job, 0, inputs), expected)
    monkeypatch.setattr(cases, "simulate", lambda scenario: 1 / 0)
    assert case_row(job, 0, inputs)["status"] == "error"


def test_a_case_that_raises_from_the_packed_base_is_a_row(monkeypatch):
    job = _job(t_end_s=1.0)

    def boom(packed):
        raise FloatingPointError("in the kernel")

    monkeypatch.setattr(cases, "run_packed", boom)
    row = case_row(job, 3, {"uncertainty.drag": 1.0})
    assert row["status"] == "error" and row["failure_reason"] == "FloatingPointError: in the kernel"
    assert row["case"] == 3 and row["success"] is False and row["uncertainty.drag"] == 1.0


def test_the_docs_list_the_array_keys():
    text = (Path(__file__).parents[2] / "docs" / "campaigns.md").read_text()
    bullet = text[text.index("- **A case.**") : text.index("- **Chunks.**")]
    listed = bullet[bullet.index("ARRAY_KEYS`:") : bullet.index(") flies the packed base")]
    assert re.findall(r"`([\w.]+)`", listed) == list(ARRAY_KEYS)
