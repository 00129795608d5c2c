"""The controller registry (design.controllers, docs/controllers.md "Adding a controller"): every
core law code is registered once, accepted by name by the scenario and nothing else is, packed
as its code, dispatched by the compiled core (flown), and has an LTI form where it has gains;
a code the core does not wire ends the run with status ``unknown_law``."""

import subprocess
import sys
import typing
from pathlib import Path

import numpy as np
import pytest

import rlv_takeoff as rt
from rlv_takeoff.analysis.lti import LAWS
from rlv_takeoff.config import ConfigError, load_scenario, override, validate_scenario
from rlv_takeoff.config.scenario import Control
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.core.layout.state import FAILURES
from rlv_takeoff.design.controllers import PLANES, REGISTRY, flown, registered, spec
from rlv_takeoff.design.pack import baseline_laws, pack
from rlv_takeoff.simulation.flight import prepare
from rlv_takeoff.simulation.metrics import takeoff_metrics
from rlv_takeoff.studies.comparison import controllers

CODES = {"pitch": lay.Pitch, "lateral": lay.Lateral}
PAPER = {"pitch": "impc", "lateral": "mpc"}
FIELD = {"pitch": lay.Par.pitch_ctrl, "lateral": lay.Par.lat_ctrl}
IDS = [f"{c.plane}-{c.name}" for c in REGISTRY]
EXAMPLES = Path(__file__).parents[2] / "examples"
# the laws of the ``USER`` codes: the examples' (docs/open-loop.md); the lateral one is the
# built-in PID's twin, so it flies here with another K_beta to leave a trace of its own
USER = {
    "pitch": f"{EXAMPLES / 'own_pitch_law.py'}:pd",
    "lateral": f"{EXAMPLES / 'laws' / 'lateral_pid.py'}:lateral_pid",
}
USER_PARAMS = {"pitch": {}, "lateral": {"K_beta": 0.6}}


def _flying(c):
    """The crosswind case (the lateral laws have work to do) flown by ``c`` with the paper's
    law in the other plane (a user code by the example's law)."""
    sc, vehicle = load_scenario("crosswind")
    user = {**USER, "params": USER_PARAMS[c.plane] if not c.builtin else {}}
    laws = {**PAPER, c.plane: c.name, "user": user}
    return validate_scenario(override(sc, control=laws), vehicle)


@pytest.fixture(scope="module")
def runs():
    """Every registered law flown once: spec -> Result."""
    return {c: rt.simulate(*_flying(c)) for c in REGISTRY}


def test_every_core_code_is_registered_once():
    codes = [(type(c.code), c.code) for c in REGISTRY]  # Pitch.MPC == Lateral.MPC == 0
    assert len(codes) == len(set(codes))
    assert set(codes) == {(type(m), m) for m in (*lay.Pitch, *lay.Lateral)}
    for plane in PLANES:
        assert [c.code for c in registered(plane)] == sorted(CODES[plane])
        for c in registered(plane):
            assert spec(plane, c.name) is c and c.code.name.lower() == c.name


def test_the_scenario_accepts_exactly_the_registered_names():
    sc, vehicle = load_scenario("nominal")
    for plane in PLANES:
        names = tuple(c.name for c in registered(plane))
        accepted = typing.get_args(Control.model_fields[plane].annotation)
        assert sorted(accepted) == sorted(names) and len(accepted) == len(names)
        assert accepted[0] == Control.model_fields[plane].default  # an error lists it first
        for name in names:
            assert (
                getattr(
                    validate_scenario(override(sc, control={plane: name, "user": USER}), vehicle)[
                        0
                    ].control,
                    plane,
                )
                == name
            )
        with pytest.raises(ConfigError, match=plane):
            validate_scenario(override(sc, control={plane: "bang-bang"}), vehicle)


def test_each_law_names_a_scenario_table_that_exists():
    tables = set(rt.Scenario.model_fields)
    assert all(c.section is None or c.section in tables for c in REGISTRY)


@pytest.mark.parametrize("c", REGISTRY, ids=IDS)
def test_each_law_is_packed_as_its_code_with_its_designed_gains(c):
    scenario, vehicle = _flying(c)
    packed, _, schedules = prepare(scenario, vehicle)
    assert flown(scenario)[PLANES.index(c.plane)] is c
    assert packed.p[FIELD[c.plane]] == c.code
    assert baseline_laws(scenario) == (c.design is not None)
    table = (
        (schedules.pitch_air if c.plane == "pitch" else schedules.lateral_air)
        if schedules
        else None
    )
    # a designed law flies its gain tables: breakpoints and a row per gain
    assert (table is not None and table.shape[1] > 0 and table.shape[0] > 1) == (
        c.design is not None
    )


@pytest.mark.parametrize("c", REGISTRY, ids=IDS)
def test_the_core_flies_each_registered_law(runs, c):
    result = runs[c]
    assert result.status == "safe_altitude" and result.metrics["success"], result.metrics
    assert np.abs(result.column("Y_m")).max() < 5.0


def test_each_code_flies_its_own_law(runs):
    """No code falls through to another law: the laws of a plane leave different traces (the
    elevator for the pitch laws, the rudder for the lateral ones)."""
    for plane, column in (("pitch", "delta_e_deg"), ("lateral", "delta_r_deg")):
        traces = {c.name: runs[c].column(column) for c in registered(plane)}
        for a in traces:
            for b in traces:
                if a < b:
                    assert not np.array_equal(traces[a], traces[b]), (a, b)


@pytest.mark.parametrize("plane", PLANES)
def test_a_code_the_core_does_not_wire_ends_the_run_unknown_law(plane):
    scenario, vehicle = _flying(spec(plane, PAPER[plane]))
    packed = prepare(scenario, vehicle)[0]
    packed.p[FIELD[plane]] = max(CODES[plane]) + 1
    log, _, status, stats = run_packed(packed)
    assert lay.Status(status) == lay.Status.unknown_law and log.shape[0] == 1
    metrics = takeoff_metrics(stats, [], "unknown_law", closed_loop=True)
    assert not metrics["success"] and metrics["failure_reason"] == FAILURES["unknown_law"]


@pytest.mark.parametrize("c", REGISTRY, ids=IDS)
def test_each_law_with_gains_has_an_lti_form_in_the_analysis(runs, c):
    assert c.design is None or c.lti is not None
    if c.lti is None:
        return
    assert LAWS[c.analysis_name].plane == c.plane
    result = runs[c]
    t = result.metrics["t_liftoff_s"] + 3.0
    K = rt.controller_lti(result, t, name=c.analysis_name)
    assert K.point.phase == lay.Phase.AIRBORNE and K.noutputs >= 1
    assert np.all(np.isfinite(K.D)) and np.any(K.D != 0.0)


def test_the_comparison_pairs_every_registered_law_with_the_paper():
    pairs = {(pair.pitch, pair.lateral) for pair in controllers()}
    expected = {(PAPER["pitch"], PAPER["lateral"])}
    expected |= {(c.name, PAPER["lateral"]) for c in registered("pitch") if c.builtin}
    expected |= {(PAPER["pitch"], c.name) for c in registered("lateral") if c.builtin}
    assert {c.name for c in REGISTRY if not c.builtin} == {"user"}
    assert pairs == expected and len(controllers()) == len(expected)


def test_the_nominal_design_names_an_unwired_code(monkeypatch):
    """The nominal program packs the scenario's law codes too: an unwired one fails the design
    with the status's words, not as a program that never lifted off."""
    from rlv_takeoff.design import nominal

    def unwired(*args, **kwargs):
        packed = pack(*args, **kwargs)
        packed.p[lay.Par.pitch_ctrl] = max(lay.Pitch) + 1
        return packed

    monkeypatch.setattr(nominal, "pack", unwired)
    scenario, vehicle = load_scenario("nominal")
    with pytest.raises(nominal.DesignError, match=FAILURES["unknown_law"].split(" (")[0]):
        nominal.design_nominal(*validate_scenario(scenario, vehicle))


def test_packing_a_run_imports_python_control_only_to_design_gains():
    code = (
        "import sys\n"
        "from rlv_takeoff.design import controllers, pack\n"
        "assert 'control' not in sys.modules, 'imported with the registry'\n"
        "controllers.forms.mpc  # the forms are there, python-control is not yet\n"
        "assert 'control' not in sys.modules\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
