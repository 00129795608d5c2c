"""The multi-rate takeoff loop and its recorder: one compiled call from brake release to the end
of the run (safe altitude, failure, time limit or a non-finite state)."""

import math

import numpy as np

from rlv_takeoff.core._jit import njit
from rlv_takeoff.core.gnc.control import controller, known_laws
from rlv_takeoff.core.gnc.mpc import controller_memory
from rlv_takeoff.core.gnc.sensors import measure, measured_arrays, sample, truths
from rlv_takeoff.core.layout import (
    N_A,
    N_E,
    N_S,
    N_SM,
    N_T,
    N_TURB,
    N_U,
    N_X,
    Aux,
    Ctl,
    Disc,
    Ev,
    EvCol,
    Par,
    Phase,
    State,
    Status,
)
from rlv_takeoff.core.plant.ideal import active, nose_lifts
from rlv_takeoff.core.plant.turbulence import turbulence
from rlv_takeoff.core.sim.integrate import (
    apply_event,
    event_values,
    locate_event,
    rk4_step,
    start_faults,
)
from rlv_takeoff.core.sim.recorder import record
from rlv_takeoff.core.sim.statistics import accumulate

T_MIN_STEP = 1e-12  # a remainder of a step shorter than this is dropped


@njit
def _log_event(events, n_ev, j, t, x, aux):
    """Record event ``j`` at time t in row n_ev of ``events`` (columns of ``layout.EvCol``);
    returns the number of events recorded (a full record keeps its first rows)."""
    if n_ev < events.shape[0]:
        e = events[n_ev]
        e[EvCol.code], e[EvCol.t], e[EvCol.V], e[EvCol.X] = np.int64(j), t, aux[Aux.V], x[State.X]
        e[EvCol.Y], e[EvCol.H], e[EvCol.pitch] = x[State.Y], x[State.H], aux[Aux.pitch]
        e[EvCol.V_air], e[EvCol.yaw] = aux[Aux.V_air], aux[Aux.yaw]
        return n_ev + 1
    return n_ev


@njit
def _ideal_rotation(t, x, u, d, p, aux, events, n_ev):
    """In the ideal-attitude mode the nose wheel leaves the runway when the command asks for
    more than the ground attitude (the attitude loop is assumed able to do it)."""
    if nose_lifts(u, d, p):
        n_ev = _log_event(events, n_ev, Ev.nose_wheel_liftoff, t, x, aux)
        d[Disc.phase] = Phase.TWO_WHEEL
    return n_ev


@njit
def _fire_at_tick(t, x, d, p, g_before, g_after, events, n_ev, aux):
    """Carry out every event whose function was >= 0 before a tick's discrete change and is
    < 0 after it; returns (events recorded, run status)."""
    status = Status.RUNNING
    for j in range(N_E):
        if g_before[j] >= 0.0 and g_after[j] < 0.0:
            n_ev = _log_event(events, n_ev, j, t, x, aux)
            s = apply_event(j, x, d, p)
            if s != Status.RUNNING:
                status = s
    return n_ev, status


LOAD_EVENTS = (Ev.nose_wheel_liftoff, Ev.liftoff)
PASSED_AT_START = (Ev.engine_failure, Ev.V1)


@njit
def _fire_negative(which, t, x, u, d, p, g, xdot, aux, events, n_ev):
    """The events of ``which`` whose function is already negative in the state just reached
    fire now, as no later step would see them cross zero: a support load (a re-contact with
    more lift than weight, a tick's re-trim, the initial state: a lift-off now), a speed
    already passed at the start (an engine failing at or below the initial airspeed, a V1 at
    or below it). Fires them in turn (``g`` re-evaluated after each); returns (events
    recorded, 1 if the vehicle lifted off)."""
    lifted = 0
    for _ in range(len(which)):
        fired = False
        for j in which:
            if g[j] < 0.0:
                n_ev = _log_event(events, n_ev, j, t, x, aux)
                apply_event(j, x, d, p)
                event_values(x, u, d, p, g, xdot, aux)
                if j == Ev.liftoff:
                    lifted = 1
                fired = True
                break
        if not fired:
            break
    return n_ev, lifted


@njit
def _control(t, tick, liftoff_now, x, aux, d, p, tab, c, tel, u, sens):
    """The control laws of a tick (``controller``) on what the sensors measure: the truth
    itself while every sensor is perfect. ``sens`` is (sensor memory, measurements, and the
    measured copies of x and aux)."""
    if p[Par.sens_on] == 0:
        controller(t, tick, liftoff_now, x, aux, d, p, tab, c, tel, u)
        return
    mem, y, xm, am = sens
    measure(x, aux, p, tab, mem, y)
    measured_arrays(x, aux, y, xm, am)
    controller(t, tick, liftoff_now, xm, am, d, p, tab, c, tel, u)


@njit
def _record(log, n, t, x, u, d, aux, c, tel, p, tab, sens, stats):
    """Log row n, the measured columns with what the sensors read now (the truth while they
    are perfect), and fold it into the running statistics."""
    mem, y, _, _ = sens
    if p[Par.sens_on] == 0:
        truths(x, aux, y)
    else:
        measure(x, aux, p, tab, mem, y)
    record(log, n, t, x, u, d, aux, c, tel, p, y)
    accumulate(stats, log[n])


@njit
def _after_events(t, lifted, x, u, d, p, tab, c, tel, g, xdot, aux, events, n_ev, sens):
    """What follows the events carried out at t (the run going on), at a step or at a tick:
    the support loads already negative fire, and if the vehicle has lifted off (``lifted``, or
    one of those) the control laws run again at the lift-off, guidance and clocks included,
    with the events re-evaluated there. Returns the events recorded."""
    n_ev, unloaded = _fire_negative(LOAD_EVENTS, t, x, u, d, p, g, xdot, aux, events, n_ev)
    if (lifted or unloaded != 0) and d[Disc.phase] == Phase.AIRBORNE:
        _control(t, -1, True, x, aux, d, p, tab, c, tel, u, sens)
        event_values(x, u, d, p, g, xdot, aux)
    return n_ev


@njit
def _timed_faults(t, x, u, d, p, g, xdot, aux, events, n_ev):
    """The faults due by t, at the start of a step (``integrate.start_faults``), an engine
    failure recorded as its event; ``g`` is re-evaluated after a change. Returns the events
    recorded. Called only for a run with timed faults (``Par.timed_faults``)."""
    engine, changed = start_faults(t + T_MIN_STEP, d, p)
    if engine:
        n_ev = _log_event(events, n_ev, Ev.engine_failure, t, x, aux)
    if changed:
        event_values(x, u, d, p, g, xdot, aux)
    return n_ev


@njit
def _inputs_changed(
    t, x, u, d, p, tab, c, tel, g_before, g, xdot, aux, events, n_ev, log, n_log, sens, stats
):
    """The inputs held over the coming step changed at t (a tick's commands in the ideal mode,
    the turbulence of a new step): ``g`` and ``xdot`` are evaluated again, and an event the
    change carried across zero (``g_before``: the values before it) fires now, or no later step
    would see it cross. Returns (rows logged, events logged, status): ``log_full`` if the
    record would drop one."""
    event_values(x, u, d, p, g, xdot, aux)
    fired = n_ev
    was_airborne = d[Disc.phase] == Phase.AIRBORNE
    n_ev, status = _fire_at_tick(t, x, d, p, g_before, g, events, n_ev, aux)
    if n_ev > fired or status != Status.RUNNING:
        event_values(x, u, d, p, g, xdot, aux)  # in the new phase
        if status == Status.RUNNING:
            lifted = not was_airborne and d[Disc.phase] == Phase.AIRBORNE
            n_ev = _after_events(
                t, lifted, x, u, d, p, tab, c, tel, g, xdot, aux, events, n_ev, sens
            )
        if n_log >= log.shape[0] or n_ev >= events.shape[0]:
            return n_log, n_ev, Status.log_full
        _record(log, n_log, t, x, u, d, aux, c, tel, p, tab, sens, stats)
        n_log += 1
    return n_log, n_ev, status


@njit
def _finite(x):
    for v in x:
        if not math.isfinite(v):
            return False
    return True


@njit
def fly(x0, d0, p, tab, log, events, stats):
    """Fly one run, brake release (or the initial state) to its end, in one compiled call.

    Parameters
    ----------
    x0 : float64 array (len(State),)
        Initial state: position [m], ground velocity [m/s], quaternion, body rates [rad/s],
        mass [kg], deflections [rad], throttle [-].
    d0 : int64 array (len(Disc),)
        Initial discrete state: phase (``Phase``), gear down, wind on.
    p : float64 array (len(Par),)
        Parameters, SI and radians (``config.pack``).
    tab : float64 array
        Schedules, MPC rows, the nominal trajectory, the turbulence normals and the sensors'
        coefficients and standard normals, at the offsets ``p`` holds.
    log : float64 array (rows, len(Log))
        Filled with one row per logged step and per event, SI and radians.
    events : float64 array (rows, len(EvCol))
        Filled with the located events.
    stats : float64 array (len(Stat),)
        The running statistics of every row, logged or not (``layout.Stat``), from
        ``layout.STAT_INITIAL``.

    Returns
    -------
    (rows logged, events logged, status): the status is a ``Status``.
    """
    x = x0.copy()
    d = d0.copy()
    u = np.zeros(N_U)
    c = controller_memory(p)
    tel = np.zeros(N_T)
    c[Ctl.K_F] = 1.0
    c[Ctl.t_rotation] = -1.0
    work = np.empty((5, N_X))
    x_new = np.empty(N_X)
    x_try = np.empty(N_X)
    xdot = np.empty(N_X)
    aux = np.empty(N_A)
    g0 = np.empty(N_E)
    g1 = np.empty(N_E)
    g_try = np.empty(N_E)
    s_ev = np.empty(N_E)
    dt = p[Par.dt]
    n_steps = int(p[Par.t_end] / dt + 0.5)
    n_ctrl = max(1, int(p[Par.control_period] / dt + 0.5))
    n_log, n_ev = 0, 0
    t = 0.0
    ideal = active(p)
    log_every = int(p[Par.log_every])  # 0: the first row, the events and the last row only
    sensing = p[Par.sens_on] != 0
    timed_faults = p[Par.timed_faults] != 0.0
    # sensor memory (then a buffer of a tick's truth per tick of the longest latency), the
    # measurements, and the measured copies of x and aux the controllers read
    sens = (
        np.zeros((N_SM + int(p[Par.sens_lag_max]) + 1, N_S)),
        np.empty(N_S),
        np.empty(N_X),
        np.empty(N_A),
    )
    turbulent = p[Par.turb_W20] > 0.0
    z = np.zeros(N_TURB)  # the forming filters, started at brake release
    z_work = np.empty((6, 3, 3))
    if turbulent:
        turbulence(0, x, u, d, p, tab, z, z_work)

    event_values(x, u, d, p, g0, xdot, aux)
    if sensing:
        sample(0, x, aux, p, tab, sens[0])
    _control(t, 0, False, x, aux, d, p, tab, c, tel, u, sens)
    n_ev = _ideal_rotation(t, x, u, d, p, aux, events, n_ev)
    event_values(x, u, d, p, g0, xdot, aux)
    n_ev = _after_events(t, False, x, u, d, p, tab, c, tel, g0, xdot, aux, events, n_ev, sens)
    n_ev = _fire_negative(PASSED_AT_START, t, x, u, d, p, g0, xdot, aux, events, n_ev)[0]
    _record(log, n_log, t, x, u, d, aux, c, tel, p, tab, sens, stats)
    n_log += 1
    if not known_laws(p):  # a law code the dispatch does not wire flies nothing in its place
        return n_log, n_ev, Status.unknown_law
    for i in range(n_steps):
        t = i * dt
        if timed_faults:  # tested here: a call hands its arrays over at a cost, every step
            n_ev = _timed_faults(t, x, u, d, p, g0, xdot, aux, events, n_ev)
        if turbulent and i > 0:  # before the tick: the controllers measure the air it moves
            g_try[:] = g0
            turbulence(i, x, u, d, p, tab, z, z_work)
            # fmt: off
            n_log, n_ev, status = _inputs_changed(
                t, x, u, d, p, tab, c, tel, g_try, g0, xdot, aux, events, n_ev,
                log, n_log, sens, stats,
            )
            # fmt: on
            if status != Status.RUNNING:
                return n_log, n_ev, status
        if i % n_ctrl == 0 and i > 0:
            # with perfect sensors the laws themselves, not through _control: every array
            # handed through a wrapper costs its reference counts, every tick
            if sensing:
                _control(t, i // n_ctrl, False, x, aux, d, p, tab, c, tel, u, sens)
            else:
                controller(t, i // n_ctrl, False, x, aux, d, p, tab, c, tel, u)
            if ideal:  # the attitude, hence every event function, follows the commands
                n_ev = _ideal_rotation(t, x, u, d, p, aux, events, n_ev)
                g_try[:] = g0
                # a re-trim can unload the main gear at the tick itself
                # fmt: off
                n_log, n_ev, status = _inputs_changed(
                    t, x, u, d, p, tab, c, tel, g_try, g0, xdot, aux, events, n_ev,
                    log, n_log, sens, stats,
                )
                # fmt: on
                if status != Status.RUNNING:
                    return n_log, n_ev, status
        h = dt
        while True:
            # xdot holds the derivative at x (from its event evaluation) unless the attitude
            # itself follows the commands (ideal mode)
            rk4_step(x, u, d, p, h, x_new, work, aux, xdot, not ideal)
            event_values(x_new, u, d, p, g1, xdot, aux)
            s_min = 2.0
            for j in range(N_E):
                s_ev[j] = 2.0
                if g0[j] >= 0.0 and g1[j] < 0.0:
                    s_ev[j] = locate_event(
                        j, x, u, d, p, h, g0[j], g1[j], x_try, work, g_try, xdot, aux
                    )
                    s_min = min(s_min, s_ev[j])
            if s_min > 1.0:
                x[:] = x_new
                g0[:] = g1
                break
            # advance to the earliest event and carry out every event that has fired by then
            rk4_step(x, u, d, p, s_min * h, x_new, work, aux, xdot, False)
            event_values(x_new, u, d, p, g1, xdot, aux)
            x[:] = x_new
            t += s_min * h
            h -= s_min * h
            status = Status.RUNNING
            lifted = s_ev[Ev.liftoff] <= 1.0
            for j in range(N_E):
                if s_ev[j] <= 1.0 and g1[j] < 0.0:
                    n_ev = _log_event(events, n_ev, j, t, x, aux)
                    s = apply_event(j, x, d, p)
                    if s != Status.RUNNING:
                        status = s
            event_values(x, u, d, p, g0, xdot, aux)
            if status == Status.RUNNING:
                n_ev = _after_events(
                    t, lifted, x, u, d, p, tab, c, tel, g0, xdot, aux, events, n_ev, sens
                )
            # a full event record would drop the next event (a lift-off among them)
            if n_log >= log.shape[0] or n_ev >= events.shape[0]:
                return n_log, n_ev, Status.log_full
            _record(log, n_log, t, x, u, d, aux, c, tel, p, tab, sens, stats)
            n_log += 1
            if status != Status.RUNNING:
                return n_log, n_ev, status
            if h <= T_MIN_STEP:
                break
        nq = 1.0 / math.sqrt(
            x[State.q0] ** 2 + x[State.q1] ** 2 + x[State.q2] ** 2 + x[State.q3] ** 2
        )
        x[State.q0] *= nq
        x[State.q1] *= nq
        x[State.q2] *= nq
        x[State.q3] *= nq
        if not _finite(x):
            return n_log, n_ev, Status.non_finite_state
        if sensing and (i + 1) % n_ctrl == 0:  # the state of the next tick: sample it now,
            sample((i + 1) // n_ctrl, x, aux, p, tab, sens[0])  # so the log shows it there
        # every step's row is made and folded into the statistics, so that the metrics are
        # exact at any log rate; the next free row holds it, and only a logged one is kept
        if n_log >= log.shape[0]:
            return n_log, n_ev, Status.log_full
        if sensing:
            _record(log, n_log, (i + 1) * dt, x, u, d, aux, c, tel, p, tab, sens, stats)
        else:  # as at the tick: not through the wrapper
            record(log, n_log, (i + 1) * dt, x, u, d, aux, c, tel, p, truths(x, aux, sens[1]))
            accumulate(stats, log[n_log])
        if (log_every > 0 and (i + 1) % log_every == 0) or i == n_steps - 1:
            n_log += 1
    return n_log, n_ev, Status.time_limit
