"""A campaign's cases flown from one packed base: the arrays ``pack.Overrides`` writes are
``pack``'s of the case's own scenario, bit for bit, for every key it takes (and it refuses the
values the scenario refuses); a case flown so gives the row ``simulate`` gives it, time series
or not; a key that changes the design flies each case as a scenario of its own; the kept cases
fly on the campaign's warm workers and the report tells its parts."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rlv_takeoff.studies.campaign.runner as runner_module
from rlv_takeoff import load_results, run_campaign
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


def _job(**sections):
    scenario, _ = load_scenario("nominal")
    if sections:
        scenario = override(scenario, **sections)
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


EVERY = {  # a value of each array key, the base's own for none
    "uncertainty.lift": 1.03,
    "uncertainty.drag": 0.98,
    "uncertainty.pitch_moment": 1.05,
    "uncertainty.thrust": 1.01,
    "uncertainty.mass": 1.02,
    "ground_effect.delta": 0.1,
    "ground_effect.H_ge_m": 18.0,
    "wind.speed_mps": 3.0,
    "wind.from_deg": 30.0,
    "wind.shear_z0_m": 0.05,
    "wind.crosswind_mps": 2.0,
    "wind.crosswind_onset_H_m": 15.0,
    "wind.gust.amplitude_mps": 2.0,
    "wind.gust.length_m": 40.0,
    "wind.gust.start_X_m": 800.0,
    "wind.turbulence_seed": 5,
    "initial.X_m": 10.0,
    "initial.Y_m": 0.5,
    "initial.yaw_deg": 0.5,
    "runway.length_m": 4000.0,
    "sensors.seed": 9,
}


def test_every_array_key_at_once_flies_the_row_simulate_gives(monkeypatch):
    assert sorted(EVERY) == sorted(ARRAY_KEYS)
    job = _job(wind={"turbulence": "light"}, sensors={"V": {"noise_mps_per_rtHz": 0.01}})
    expected = run_case(job, base_of(job), 0, EVERY)
    assert expected["status"] not in cases.NOT_SIMULATED
    monkeypatch.setattr(cases, "simulate", lambda scenario: 1 / 0)
    _same_row(case_row(job, 0, EVERY), expected)


def test_a_key_that_changes_the_design_flies_its_own_scenario(monkeypatch):
    job = _job(run={"t_end_s": 3.0})
    inputs = {"runway.mu": 0.03, "uncertainty.lift": 1.02}
    expected = run_case(job, base_of(job), 0, inputs)
    _same_row(case_row(job, 0, inputs), expected)
    monkeypatch.setattr(cases, "simulate", lambda scenario: 1 / 0)
    assert case_row(job, 0, inputs)["status"] == "error"


def test_a_case_that_raises_from_the_packed_base_is_a_row(monkeypatch):
    job = _job(run={"t_end_s": 1.0})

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


def test_the_kept_cases_fly_on_the_warm_workers_and_the_report_tells_its_parts(
    tmp_path, monkeypatch
):
    spec = tmp_path / "tiny.toml"
    spec.write_text(
        'name = "tiny"\nbase = "nominal"\nruns = 3\n[scenario.run]\nt_end_s = 0.05\n'
        '[dispersions]\n"uncertainty.lift" = { dist = "normal", mean = 1.0, std = 0.05 }\n'
        '[keep]\nworst = 2\nby = "max_pitch_deg"\n'
    )

    def no_fresh_process(*args, **kwargs):
        raise AssertionError("kept cases flown in a fresh process")

    monkeypatch.setattr(runner_module, "rerun_cases", no_fresh_process)
    ticks = []
    table = run_campaign(spec, tmp_path / "out", workers=1, progress=ticks.append)
    kept = sorted(p.name for p in (tmp_path / "out" / "cases").iterdir())
    assert len(kept) == 2 and len(table) == 3
    for name in kept:  # each folder's metrics are its row's
        metrics = load_results(tmp_path / "out" / "cases" / name).metrics
        assert metrics["max_pitch_deg"] == table.loc[int(name[5:]), "max_pitch_deg"]
    steps = [(t.what, t.done, t.total) for t in ticks if t.what != "cases"]
    parts = steps[-1][2]
    assert steps[:3] == [("kept cases", 0, 2), ("kept cases", 1, 2), ("kept cases", 2, 2)]
    assert steps[3:] == [("report", done, parts) for done in range(parts + 1)] and parts >= 4


def test_a_base_whose_nominal_cannot_be_designed_is_a_row_of_that_reason():
    job = _job(nominal={"V_R_mps": 10.0})  # below the speed that lifts the nose wheel
    inputs = {"uncertainty.lift": 1.02}
    row = case_row(job, 1, inputs)
    assert row["status"] == "nominal_design_failed" and "nominal design:" in row["failure_reason"]
    _same_row(row, run_case(job, base_of(job), 1, inputs))


def test_a_worker_starts_without_the_parents_libraries():
    """What a worker imports to fly its cases: no tables, figures or statistics (pandas and
    pyarrow come with the kept cases' folders, after its cases)."""
    heavy = ("pandas", "pyarrow", "matplotlib", "SALib", "scipy.stats", "distributed")
    code = (
        "import sys, rlv_takeoff.studies.campaign.execute\n"
        f"print([m for m in {heavy!r} if m in sys.modules])"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
