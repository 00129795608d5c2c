"""The core's side of a user law (core/gnc/user.py, core/sim/loop.py): the random generator a
law draws from, the commands given in place of the laws', and a run flown in pieces."""

import numpy as np
import pytest

from rlv_takeoff.config import load_scenario, override
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import (
    NO_COMMANDS,
    flown,
    kernels,
    log_rows,
    run_packed,
    state_size,
    stepper,
)
from rlv_takeoff.core.gnc.user import next_u64, normal, seed, uniform
from rlv_takeoff.simulation.flight import prepare


def test_xoshiro256starstar_matches_its_reference_sequence():
    # the reference implementation (prng.di.unimi.it/xoshiro256starstar.c) from s = 1, 2, 3, 4
    rng = np.array([1, 2, 3, 4], dtype=np.uint64)
    first = [int(next_u64(rng)) for _ in range(4)]
    assert first == [11520, 0, 1509978240, 1215971899390074240]


def test_the_generator_is_seeded_deterministically_and_its_samples_are_distributed():
    a, b, c = (np.zeros(4, np.uint64) for _ in range(3))
    seed(a, 7), seed(b, 7), seed(c, 8)
    assert np.array_equal(a, b) and not np.array_equal(a, c) and a.any()
    u = np.array([uniform(a) for _ in range(40000)])
    assert ((u >= 0) & (u < 1)).all()
    assert abs(u.mean() - 0.5) < 0.01 and abs(u.var() - 1 / 12) < 0.003
    z = np.array([normal(b) for _ in range(40000)])
    assert abs(z.mean()) < 0.03 and abs(z.std() - 1.0) < 0.02


@pytest.fixture(scope="module")
def nominal():
    scenario, vehicle = load_scenario("nominal")
    return prepare(override(scenario, run={"t_end_s": 40.0}), vehicle)[0]


def _fly_in_pieces(packed, commands, stops):
    """The run of ``packed`` flown by ``start`` then ``stepper`` up to each of ``stops``."""
    start, _ = kernels()
    n_m, n_k = state_size(packed.p)
    m, k = np.empty(n_m), np.empty(n_k, np.int64)
    log = np.empty((log_rows(packed.p, 64), lay.N_L))
    events = np.empty((64, lay.N_EV_COL))
    start(packed.x0, packed.d0, packed.p, packed.tab, m, k, log, events, *flown(packed.p), commands)
    step = stepper(packed.p)
    for stop in stops:
        status = step(m, k, packed.p, packed.tab, log, events, commands, stop)
    return log[: k[lay.Run.n_log]], events[: k[lay.Run.n_ev]], status


def test_a_run_flown_in_pieces_is_the_run_flown_whole(nominal):
    log, events, status, _ = run_packed(nominal)
    pieces = _fly_in_pieces(nominal, NO_COMMANDS, [1, 2, 3, 700, 701, 2500, 10**9])
    assert np.array_equal(pieces[0], log) and np.array_equal(pieces[1], events)
    assert pieces[2] == status == lay.Status.time_limit


def test_a_command_given_replaces_the_laws_own_and_the_others_stay(nominal):
    base = _fly_in_pieces(nominal, NO_COMMANDS, [10**9])[0]
    commands = NO_COMMANDS.copy()
    commands[lay.Cmd.throttle_cmd] = 0.5
    given = _fly_in_pieces(nominal, commands, [10**9])[0]
    assert np.all(given[:, lay.Log.throttle_cmd] == 0.5)
    assert not np.all(base[:, lay.Log.throttle_cmd] == 0.5)
    # less thrust: slower at the same time, and the laws still steer the elevator
    t = 30.0
    at = np.searchsorted(base[:, lay.Log.t_s], t), np.searchsorted(given[:, lay.Log.t_s], t)
    assert given[at[1], lay.Log.V_mps] < base[at[0], lay.Log.V_mps]
    assert np.ptp(given[:, lay.Log.delta_e_cmd_deg]) > 0
