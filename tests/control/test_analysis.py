"""Loop analysis (docs/analysis.md): the margins against textbook loops, the paper's MPC law
as an LTI system, the closed loops, the registry of laws and the command."""

import json
import math

import control as ct
import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import rlv_takeoff as rt
from rlv_takeoff.analysis import lti as laws
from rlv_takeoff.cli.main import app
from rlv_takeoff.core import layout as lay
from rlv_takeoff.design.gains import mpc_first_row
from rlv_takeoff.design.lti_forms import mpc_gains
from rlv_takeoff.studies.loop_analysis import analyse, at_points, key_times, margins, step_of


@pytest.fixture(scope="module")
def run():
    return rt.simulate("nominal")


@pytest.fixture(scope="module")
def points(run):
    """The rotation (two wheels), lift-off and climb points of the nominal."""
    return key_times(run)


def test_the_margins_of_a_textbook_loop():
    # L = K / (s (s + 1) (s + 2)): the phase is -180 deg at omega = sqrt(2), where |L| = K / 6
    K = 2.0
    m = margins(ct.tf([K], [1.0, 3.0, 2.0, 0.0]))
    assert m["GM_upper"] == pytest.approx(6.0 / K, rel=1e-9)
    assert m["w_pc_upper_rad_s"] == pytest.approx(math.sqrt(2.0), rel=1e-9)
    assert math.isnan(m["GM_lower"])
    # gain crossover: omega^2 (omega^2 + 1) (omega^2 + 4) = K^2
    w = math.sqrt(np.roots([1.0, 5.0, 4.0, -(K**2)]).real.max())
    pm = 90.0 - math.degrees(math.atan(w) + math.atan(w / 2.0))
    assert m["w_gc_rad_s"] == pytest.approx(w, rel=1e-9)
    assert m["PM_deg"] == pytest.approx(pm, rel=1e-9)
    assert m["DM_s"] == pytest.approx(math.radians(pm) / w, rel=1e-9)


def test_a_conditionally_stable_loop_has_a_lower_gain_margin():
    # L = K (s + 1)^2 / s^3: 1 + L = 0 is s^3 + K s^2 + 2 K s + K, stable for K > 1/2 only;
    # at K = 1/2 its roots are +-j: the phase is -180 deg at omega = 1, where |L| = 2 K
    K = 2.0
    m = margins(ct.tf(np.polymul([1.0, 1.0], [1.0, 1.0]) * K, [1.0, 0.0, 0.0, 0.0]))
    assert m["GM_lower"] == pytest.approx(0.5 / K, rel=1e-9)
    assert m["w_pc_lower_rad_s"] == pytest.approx(1.0, rel=1e-9)
    assert math.isnan(m["GM_upper"])


def test_the_paper_mpc_law_and_its_gains(run, points):
    sc = run.scenario
    g = mpc_first_row(sc.mpc.horizon_steps, sc.control.period_s, sc.mpc.Q)
    K = rt.controller_lti(run, points["climb"], name="mpc")
    K_p, K_d = mpc_gains(K.point.p)
    assert K_p == pytest.approx(g.sum(), rel=1e-12)
    assert K_d == pytest.approx(sc.control.period_s * g @ np.arange(1, g.size + 1), rel=1e-12)
    # n = 100, Q = 100: u = 9.46 (alpha_c - alpha) - 4.35 alpha', omega_n 3.07 rad/s, zeta 0.71
    assert (sc.mpc.horizon_steps, sc.mpc.Q) == (100, 100.0)
    assert K_p == pytest.approx(9.46, abs=0.01) and K_d == pytest.approx(4.35, abs=0.01)
    assert math.sqrt(K_p) == pytest.approx(3.07, abs=0.01)
    assert K_d / (2 * math.sqrt(K_p)) == pytest.approx(0.71, abs=0.01)
    # the reference's gain maps through J_z / E (airborne: G = 0), E < 0: a positive elevator
    # pitches down, so an alpha below the command asks for a negative elevator
    assert K.input_labels == ["alpha_cmd", "alpha", "alpha_dot", "omega_z"]
    assert K.D[0, 0] < 0.0
    impc = rt.controller_lti(run, points["climb"], name="impc")
    K_F = K.point.log[lay.Log.K_F_hat]
    assert impc.D[0, 0] == pytest.approx(K.D[0, 0] / K_F, rel=1e-9)


def test_the_closed_loops_follow_their_commands(run, points):
    def dc(name, label):
        loop = at_points(run, np.array([points[label]]), name)[0]
        closed = step_of(loop)[2]
        assert np.all(closed.poles().real < 0.0)
        return closed.dcgain()

    # IMPC's K_F estimate makes the model the truth: no static error, in ground effect too;
    # MPC's model lacks the ground effect, which strengthens the elevator at lift-off
    for label in points:
        assert dc("impc", label) == pytest.approx(1.0, abs=1e-4)
    assert dc("mpc", "climb") == pytest.approx(1.0, abs=1e-4)
    assert dc("mpc", "lift-off") > 1.01
    for label in ("lift-off", "climb"):
        assert dc("lateral-mpc", label) == pytest.approx(1.0, abs=1e-3)


def test_the_registry_takes_new_laws_and_names_the_close_ones(run, points):
    @laws.register("test-pitch-p", "pitch")
    def proportional(op):
        """A proportional pitch law."""
        signals = {"inputs": ["alpha_cmd", "alpha"], "outputs": ["delta_e_cmd"]}
        return ct.ss([], [], [], [[-1.0, 1.0]], **signals)

    try:
        K = rt.controller_lti(run, points["climb"], name="test-pitch-p")
        assert K.D.tolist() == [[-1.0, 1.0]] and laws.LAWS["test-pitch-p"].doc.startswith("A p")
        table = analyse(run, ["test-pitch-p"], every_s=20.0).table
        assert set(table["controller"]) == {"test-pitch-p"}
    finally:
        del laws.LAWS["test-pitch-p"]
    with pytest.raises(ValueError, match="did you mean mpc"):
        rt.controller_lti(run, 60.0, name="mcp")


def test_analyse_writes_its_folder_and_refuses_an_unknown_controller(tmp_path):
    runner = CliRunner()
    out = tmp_path / "an"
    res = runner.invoke(app, ["analyse", "nominal", "--out", str(out)])
    assert res.exit_code == 0, res.output
    names = {"margins.parquet", "summary.json", "bode.png", "step.png", "margins.png"}
    assert names | {"manifest.json"} == {p.name for p in out.iterdir()}
    table = pd.read_parquet(out / "margins.parquet")
    assert set(table["loop"]) == {"delta_e_cmd", "delta_r_cmd", "delta_a_cmd"}
    assert {1, 2} == set(table["phase"])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["controllers"] == ["impc", "lateral-mpc"]
    assert json.loads((out / "manifest.json").read_text())["kind"] == "analysis"
    bad = runner.invoke(app, ["analyse", "nominal", "--out", str(tmp_path / "x"), "-c", "mcp"])
    assert bad.exit_code == 2 and "did you mean mpc" in bad.output
    assert len(bad.output.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_a_weaker_pitching_moment_brings_the_runway_loop_near_its_lower_limit(run, points):
    # docs/analysis.md: on two wheels GM_lower 0.06-0.07 (IMPC); at 0.35 of the model's
    # pitching moment 0.55-0.68, with the phase margin falling from 55 deg to 20-25 deg
    t = np.array([points["rotation"]])
    nominal = margins(at_points(run, t, "impc")[0].gains["delta_e_cmd"])
    weak = at_points(run, t, "impc", {"uncertainty.pitch_moment": 0.35})[0]
    weak_margins = margins(weak.gains["delta_e_cmd"])
    assert nominal["GM_lower"] < 0.1 < 0.5 < weak_margins["GM_lower"] < 1.0
    assert 50.0 < nominal["PM_deg"] and 15.0 < weak_margins["PM_deg"] < 30.0


@pytest.mark.parametrize("name", ["lqr", "pid"])
def test_the_baseline_pitch_laws_are_registered_and_close_their_loops(name):
    """Their LTI form at a point, closed on the linearised pitch plane, leaves no unstable
    pole faster than the guidance's slow modes (|s| > 0.5 rad/s), on two wheels and airborne;
    a run flown by another law has no such gains to export."""
    sc, vehicle = rt.load_scenario("nominal", {"control.pitch": name})
    run = rt.simulate(sc, vehicle)
    lof = next(e for e in run.events if e["event"] == "liftoff")["t_s"]
    for t in (lof - 5.0, lof + 10.0):
        K, G = rt.controller_lti(run, t, name=name), rt.linearize(run, t)
        measured = [s for s in K.input_labels if s != "alpha_cmd"]
        closed = ct.feedback(G[measured, "delta_e_cmd"], K[:, measured], sign=1)
        fast = [s for s in closed.poles() if abs(s) > 0.5]
        assert fast and max(s.real for s in fast) < 0.0, (t, fast)
    with pytest.raises(ValueError, match="no lqr gains"):
        rt.controller_lti(rt.simulate("nominal"), lof, name="lqr")


@pytest.mark.parametrize("name", ["pid", "lqr"])
def test_the_baseline_lateral_laws_are_registered_and_close_their_loops(name):
    """As the pitch laws: the lateral PID and LQR at a point on the runway and airborne,
    closed on the lateral plane, leave no unstable pole faster than 0.5 rad/s."""
    sc, vehicle = rt.load_scenario("nominal", {"control.lateral": name})
    run = rt.simulate(sc, vehicle)
    lof = next(e for e in run.events if e["event"] == "liftoff")["t_s"]
    for t in (lof - 5.0, lof + 10.0):
        K = rt.controller_lti(run, t, name=f"lateral-{name}")
        G = rt.linearize(run, t, plane="lateral")
        measured = [s for s in K.input_labels if s != "beta_cmd"]
        commands = list(K.output_labels)
        closed = ct.feedback(G[measured, commands], K[:, measured], sign=1)
        fast = [s for s in closed.poles() if abs(s) > 0.5]
        assert fast and max(s.real for s in fast) < 0.0, (t, fast)
    with pytest.raises(ValueError, match=f"no lateral-{name} gains"):
        rt.controller_lti(rt.simulate("nominal"), lof, name=f"lateral-{name}")
