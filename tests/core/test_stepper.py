"""The step-wise simulator (``rt.Simulator``, docs/open-loop.md): a run flown tick by tick, in
ticks of any size, or saved, restored and flown on, is ``simulate``'s run bit for bit; commands
given replace the laws' own for those ticks alone; a seed draws the random streams; a mistake
is a clear error."""

import math
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from helpers import scenario
from rlv_takeoff import Simulator, load_scenario, simulate
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import UserLawError
from rlv_takeoff.design.nominal import DesignError
from rlv_takeoff.laws import Out, Ref, Sig, law, names, uniform
from rlv_takeoff.simulation.stepper import COMMANDS, commands_markdown, stream_seeds

ROOT = Path(__file__).parents[2]
FOUR = ["nominal", "crosswind", "turbulence-moderate", "engine-out-before-v1"]
P, M = names(t_raise=1e9), names(draw=0.0)


@law(params=P, memory=M)
def noisy_pd(t, sig, ref, prm, mem, rng, out):
    """A PD law on the alpha error, dithered by its generator; it raises after ``t_raise``."""
    if t > prm[P.t_raise]:
        raise ValueError("the law gave up")
    mem[M.draw] = uniform(rng)
    e = sig[Sig.alpha] - ref[Ref.alpha_cmd]
    e_dot = sig[Sig.omega_z] - sig[Sig.theta_dot] - ref[Ref.alpha_nom_rate]
    dither = 1e-4 * (mem[M.draw] - 0.5)
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] + 2.0 * e + 0.4 * e_dot + dither
    return 0


@law(params=P, memory=M, python=True)
def python_pd(t, sig, ref, prm, mem, rng, out):
    """``noisy_pd`` without its dither, in Python (the slow path)."""
    if t > prm[P.t_raise]:
        raise ValueError("the law gave up")
    e = sig[Sig.alpha] - ref[Ref.alpha_cmd]
    e_dot = sig[Sig.omega_z] - sig[Sig.theta_dot] - ref[Ref.alpha_nom_rate]
    out[Out.delta_e_cmd] = ref[Ref.delta_e_nom] + 2.0 * e + 0.4 * e_dot
    return 0


@pytest.fixture(scope="module")
def flown():
    """``simulate``'s Result of each of the four scenarios."""
    return {name: simulate(name) for name in FOUR}


@pytest.fixture(scope="module")
def sims():
    """A Simulator of each of the four scenarios, shared by the tests (each resets it)."""
    return {name: Simulator(name) for name in FOUR}


def assert_same(a, b):
    """Two Results identical: time series, events, metrics, status."""
    assert a.status == b.status and a.columns == b.columns
    assert np.array_equal(a.data, b.data, equal_nan=True)  # a failed law leaves NaN out
    assert a.events == b.events and a.metrics == b.metrics


def fly_to(sim, t_s):
    """Step ``sim`` a tick at a time until its time reaches ``t_s`` (or the run ends)."""
    while not sim.done and sim.t_s < t_s - 1e-9:
        sim.step()


def fly_out(sim, ticks=(1,)):
    """Step ``sim`` to its end, ticks of the sizes ``ticks`` in turn; its Result."""
    i = 0
    while not sim.done:
        sim.step(ticks[i % len(ticks)])
        i += 1
    return sim.result()


@pytest.mark.parametrize("name", FOUR)
def test_a_run_flown_tick_by_tick_is_simulate_bit_for_bit(name, flown, sims):
    sim = sims[name]
    sim.reset()
    # no commands, an empty table and NaN (the law's own) are the same nothing
    i = 0
    while not sim.done:
        sim.step(1, (None, {}, {"delta_e_cmd": math.nan})[i % 3])
        i += 1
    assert_same(sim.result(), flown[name])
    assert sim.status == flown[name].status and sim.t_s == flown[name].metrics["t_end_s"]


def test_a_changed_run_is_told_from_simulate(flown, sims):
    """The comparison above can fail: one tick's elevator given differs."""
    sim = sims["nominal"]
    sim.reset()
    fly_to(sim, 30.0)
    sim.step(1, {"delta_e_cmd": sim.u[lay.Cmd.delta_e_cmd] + 1e-9})
    with pytest.raises(AssertionError):
        assert_same(fly_out(sim), flown["nominal"])


@pytest.mark.parametrize("name", ["nominal", "turbulence-moderate"])
def test_ticks_of_any_size_fly_the_run_of_single_ticks(name, flown, sims):
    sim = sims[name]
    sim.reset()
    single = {}  # the state at each tick, flown a tick a call
    while not sim.done:
        single[round(sim.t_s, 6)] = sim.x.copy()
        sim.step()
    sim.reset()
    sizes, i = (1, 7, 2, 50, 3, 1, 333, 4), 0
    while not sim.done:
        assert np.array_equal(sim.x, single[round(sim.t_s, 6)]), sim.t_s
        sim.step(sizes[i % len(sizes)])
        i += 1
    assert_same(sim.result(), flown[name])


def _save_points(r):
    """Before the rotation, about the lift-off (a tick before it) and in the air; for a
    rejected takeoff, before the failure, about its recognition and while braking."""
    m = r.metrics
    if m["t_liftoff_s"] is None:
        return [5.0, m["t_engine_failure_s"] + 1.0, m["t_end_s"] - 5.0]
    return [m["t_rotation_s"] - 5.0, m["t_liftoff_s"] - 0.01, m["t_liftoff_s"] + 5.0]


@pytest.mark.parametrize("name", FOUR)
def test_a_restored_run_flies_on_as_the_uninterrupted_run(name, flown, sims):
    sim = sims[name]
    sim.reset()
    snapshots = []
    for t in _save_points(flown[name]):
        fly_to(sim, t)
        assert not sim.done
        snapshots.append(pickle.loads(pickle.dumps(sim.state())))
        sim.step(5)  # flown on a little between the snapshots
    assert_same(fly_out(sim), flown[name])  # taking a snapshot changes nothing
    for snapshot in snapshots:
        sim.restore(snapshot)
        first = fly_out(sim, (1, 4))
        sim.restore(snapshot)
        assert_same(fly_out(sim), flown[name])
        assert_same(first, flown[name])
    other = Simulator(name)  # into a Simulator of its own
    other.restore(snapshots[1])
    assert_same(fly_out(other), flown[name])


def test_the_result_so_far_is_the_run_cut_there(sims):
    base, _ = load_scenario("nominal")
    for every, t_end in ((1, 30.0), (10, 30.05), (0, 30.0)):
        sim = Simulator(scenario(base, run={"log_every_steps": every}))
        fly_to(sim, t_end)
        so_far, cut = sim.result(), simulate(scenario(sim.scenario, run={"t_end_s": t_end}))
        assert so_far.status == "RUNNING" and cut.status == "time_limit"
        assert np.array_equal(so_far.data, cut.data) and so_far.events == cut.events
        assert so_far.data.shape[0] > 0 and so_far.data[-1, 0] == t_end
        same = {k for k in cut.metrics if cut.metrics[k] == so_far.metrics[k]}
        assert set(cut.metrics) - same == {"status", "failure_reason", "outcome", "success"}
        assert so_far.metrics["outcome"] == "running" and cut.metrics["outcome"] == "failure"
        assert so_far.metrics["success"] is so_far.metrics["failure_reason"] is None


def test_observations_name_the_state(sims):
    sim = sims["crosswind"]
    obs = sim.reset()
    assert obs.t_s == 0.0 and obs.phase == lay.Phase.THREE_WHEEL
    obs = sim.step(100)
    assert obs.t_s == pytest.approx(1.0) and obs["X"] == obs.x[lay.State.X] == sim.x[0]
    assert obs["alpha"] == obs.aux[lay.Aux.alpha] and obs["throttle_cmd"] == obs.u[4]
    assert set(obs) == {c.name for t in (lay.State, lay.Aux, lay.Cmd) for c in t}
    later = sim.step()
    assert later["X"] > obs["X"]  # an observation is a copy; the arrays are views
    assert sim.x[lay.State.X] == later["X"]
    with pytest.raises(ValueError):
        sim.x[0] = 1.0
    with pytest.raises(KeyError, match="did you mean alpha"):
        obs["alpah"]


def test_a_command_given_replaces_that_law_alone_for_those_ticks(sims):
    sim = sims["crosswind"]
    sim.reset()
    fly_to(sim, 60.0)  # airborne, with the crosswind blowing: every law at work
    saved = sim.state()
    own = sim.step().u.copy()
    sim.restore(saved)
    given = sim.step(1, {"delta_e_cmd": -0.05}).u
    assert given[lay.Cmd.delta_e_cmd] == -0.05 != own[lay.Cmd.delta_e_cmd]
    others = [c for c in range(lay.N_U) if c != lay.Cmd.delta_e_cmd]
    assert np.array_equal(given[others], own[others])
    assert sim.step().u[lay.Cmd.delta_e_cmd] != -0.05  # the next tick: the law's again
    sim.restore(saved)
    deg = sim.step(1, {"delta_e_cmd_deg": -2.0}).u[lay.Cmd.delta_e_cmd]
    assert deg == pytest.approx(math.radians(-2.0), abs=1e-15)


def test_more_nose_up_elevator_rotates_earlier(sims):
    """docs/model.md: a negative elevator pitches the nose up."""
    sim = sims["nominal"]
    pitch, rotated = {}, {}
    for delta_e_deg in (-30.0, 30.0):
        sim.reset()
        fly_to(sim, 20.0)  # before the laws rotate, at 26.4 s
        for _ in range(100):  # 1 s: held longer, full nose-up strikes the tail
            sim.step(1, {"delta_e_cmd_deg": delta_e_deg})
        pitch[delta_e_deg] = sim.observation["pitch"]
        rotated[delta_e_deg] = any(e["event"] == "nose_wheel_liftoff" for e in sim.result().events)
    assert rotated == {-30.0: True, 30.0: False}
    assert pitch[-30.0] > pitch[30.0] + math.radians(0.5)


def test_a_seed_draws_the_random_streams(flown, sims):
    sim = sims["turbulence-moderate"]

    def fly(seed):
        sim.reset(seed)
        sim.step(300)
        return sim.x.copy()

    one, again, other, own = fly(1), fly(1), fly(2), fly(None)
    assert np.array_equal(one, again) and not np.array_equal(one, other)
    turbulence, sensors, _ = stream_seeds(1)
    sim.reset(1)
    assert sim.seed == 1 and sim.scenario.wind.turbulence_seed == turbulence
    assert sim.scenario.sensors.seed == sensors
    sim.reset()  # back to the scenario's own streams: simulate's run
    assert sim.seed is None and not np.array_equal(own, one)
    assert_same(fly_out(sim), flown["turbulence-moderate"])
    # a snapshot carries its streams: restored after a reset to others, it flies on its own
    sim.reset(1)
    sim.step(300)
    saved = sim.state()
    whole = fly_out(sim)
    sim.reset(2)
    sim.restore(saved)
    assert sim.seed == 1
    assert_same(fly_out(sim), whole)


def test_mistakes_are_clear_errors(sims):
    sim = sims["nominal"]
    sim.reset()
    with pytest.raises(ValueError, match="no command 'delta_e'; did you mean delta_e_cmd"):
        sim.step(1, {"delta_e": 0.0})
    with pytest.raises(TypeError):
        sim.step(1.5)
    with pytest.raises(ValueError, match="n_ticks = 0: a step flies one tick or more"):
        sim.step(0)
    saved = sim.state()
    fly_out(sim, (1000,))
    with pytest.raises(RuntimeError, match=r"the run has ended \(safe_altitude at t = 93\.199"):
        sim.step()
    sim.restore(saved)  # a run restored goes on
    assert not sim.done and sim.step().t_s > 0.0
    with pytest.raises(ValueError, match=r"of scenario 'nominal' .* of scenario 'crosswind'"):
        sims["crosswind"].restore(saved)
    with pytest.raises(ValueError, match=r"not a Simulator\.state\(\)"):
        sim.restore({"m": saved.m})
    base, _ = load_scenario("nominal")
    heavier = Simulator(scenario(base, uncertainty={"mass": 1.01}))
    with pytest.raises(ValueError, match=r"of another run \(a key, the vehicle or a user law"):
        heavier.restore(saved)
    with pytest.raises(DesignError, match=r"nominal cannot be designed .*no run to step"):
        Simulator(scenario(base, nominal={"V_R_mps": 10.0}))


def test_a_user_law_steps_saves_and_restores_as_simulate_flies_it():
    whole = simulate("nominal", pitch_law=noisy_pd)
    sim = Simulator("nominal", pitch_law=noisy_pd)
    fly_to(sim, 35.0)  # the pitch law flies from the rotation on (26.4 s)
    saved = pickle.loads(pickle.dumps(sim.state()))
    assert_same(fly_out(sim), whole)
    assert "user_draw" in whole.columns and np.ptp(whole.column("user_draw")) > 0.5
    sim.restore(saved)  # the law's memory and generator with the rest
    assert_same(fly_out(sim, (3,)), whole)

    def drawn(seed):
        sim.reset(seed)
        fly_to(sim, 30.0)
        return sim.x.copy()

    assert np.array_equal(drawn(1), drawn(1)) and not np.array_equal(drawn(1), drawn(2))
    assert sim.scenario.control.user.seed == stream_seeds(2)[2]


@pytest.mark.parametrize("pd", [noisy_pd, python_pd], ids=["numba", "python"])
def test_a_user_law_that_raises_ends_the_stepped_run_as_simulate_s(pd):
    base, _ = load_scenario("nominal")
    gives_up = scenario(base, control={"user": {"params": {"t_raise": 30.0}}})
    whole = simulate(gives_up, pitch_law=pd)
    sim = Simulator(gives_up, pitch_law=pd)
    with pytest.raises(UserLawError, match="ValueError: the law gave up"):
        fly_out(sim)
    assert sim.done and sim.status == whole.status == "user_law_error"
    assert_same(sim.result(), whole)
    assert "the law gave up" in sim.result().metrics["failure_reason"]
    with pytest.raises(RuntimeError, match="the run has ended"):
        sim.step()


def test_the_docs_table_of_commands_is_the_generated_one():
    text = (ROOT / "docs" / "open-loop.md").read_text()
    block = text.split("<!-- generated from simulation/stepper: COMMANDS -->\n")[1]
    assert block.split("\n<!-- end")[0] == commands_markdown(), (
        "docs/open-loop.md is out of date: its table of commands is commands_markdown()"
    )


def test_every_command_name_is_a_control_command():
    names = {n for n in COMMANDS if not n.endswith("_deg")}
    assert names == {c.name for c in lay.Cmd if c.name.endswith("_cmd")}
    assert len(names) == 7 and "u_g" not in COMMANDS


def test_the_save_restore_example_shows_what_it_says():
    done = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "save_restore.py")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "restored and flown on: identical to the uninterrupted run" in out, out
    assert "nose_wheel_liftoff at 20.50 s, tail_strike at" in out, out
    assert "restored: t = 20.00 s" in out and "safe_altitude at t = 93.20 s" in out, out
