"""The multi-rate takeoff loop: ``start`` sets a run up at brake release, ``advance`` flies it
step by step up to a given step or its end (safe altitude, failure, time limit or a non-finite
state), one compiled call for a whole run or for a tick. Everything a run carries from one
step to the next lives in two flat arrays, its float state (``layout.Seg``) and its integers
(``layout.Run``, then ``Disc``): saving them and the log so far saves the run, exactly."""

import math

import numpy as np

from rlv_takeoff.core._jit import borrowed, njit, njit_inline
from rlv_takeoff.core.gnc.laws import known_laws
from rlv_takeoff.core.gnc.mpc import controller_memory_size
from rlv_takeoff.core.gnc.sensors import measure, measured_arrays, sample, truths
from rlv_takeoff.core.gnc.user import active as user_active
from rlv_takeoff.core.gnc.user import seed
from rlv_takeoff.core.layout import (
    N_A,
    N_E,
    N_L,
    N_S,
    N_SM,
    N_STAT,
    N_T,
    N_TURB,
    N_U,
    N_X,
    STAT_INITIAL,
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
from rlv_takeoff.core.layout.user import N_OUT, N_REF, N_RNG, N_RUN, N_SEG, N_SIG, Run, Seg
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


@njit_inline
def _ideal_rotation(t, x, u, d, p, aux, events, n_ev):
    """In the ideal-attitude mode the nose wheel leaves the runway when the command asks for
    more than the ground attitude (the attitude loop is assumed able to do it)."""
    if nose_lifts(u, d, p):
        n_ev = _log_event(events, n_ev, Ev.nose_wheel_liftoff, t, x, aux)
        d[Disc.phase] = Phase.TWO_WHEEL
    return n_ev


@njit_inline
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


@njit_inline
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
def _override(u, user):
    """The commands given for this call (``user[8]``, NaN: the laws' own) in place of the
    laws'; ``user[9]`` says whether any is given."""
    if user[9]:
        commands = user[8]
        for k in range(commands.shape[0]):
            if not math.isnan(commands[k]):
                u[k] = commands[k]


@njit_inline
def _control(t, tick, liftoff_now, x, aux, d, p, tab, c, tel, u, sens, user):
    """The control laws of a tick (the run's ``gnc.control.controller``, ``sens[4]``) on what
    the sensors measure: the truth itself while every sensor is perfect; then the commands
    given in their place. ``sens`` is (sensor memory, measurements, the measured copies of x
    and aux, the controller)."""
    if p[Par.sens_on] == 0:
        sens[4](t, tick, liftoff_now, x, aux, d, p, tab, c, tel, u, user)
    else:
        mem, y, xm, am = sens[0], sens[1], sens[2], sens[3]
        measure(x, aux, p, tab, mem, y)
        measured_arrays(x, aux, y, xm, am)
        sens[4](t, tick, liftoff_now, xm, am, d, p, tab, c, tel, u, user)
    _override(u, user)


@njit_inline
def _record_user(log, n, user):
    """The user laws' memory (pitch, then lateral) and commands out after the core's columns
    of log row n, if the log has room for them (the shell names them ``user_*``)."""
    if log.shape[1] > N_L:
        k = N_L
        for part in (user[5], user[6], user[4]):
            for v in part:
                log[n, k] = v
                k += 1


@njit_inline
def _record(log, n, t, x, u, d, aux, c, tel, p, tab, sens, stats, user):
    """Log row n, the measured columns with what the sensors read now (the truth while they
    are perfect), and fold it into the running statistics."""
    mem, y = sens[0], sens[1]
    if p[Par.sens_on] == 0:
        truths(x, aux, y)
    else:
        measure(x, aux, p, tab, mem, y)
    record(log, n, t, x, u, d, aux, c, tel, p, y)
    _record_user(log, n, user)
    accumulate(stats, log[n])


@njit_inline
def _after_events(t, lifted, x, u, d, p, tab, c, tel, g, xdot, aux, events, n_ev, sens, user):
    """What follows the events carried out at t (the run going on), at a step or at a tick:
    the support loads already negative fire, and if the vehicle has lifted off (``lifted``, or
    one of those) the control laws run again at the lift-off, guidance and clocks included,
    with the events re-evaluated there. Returns the events recorded."""
    n_ev, unloaded = _fire_negative(LOAD_EVENTS, t, x, u, d, p, g, xdot, aux, events, n_ev)
    if (lifted or unloaded != 0) and d[Disc.phase] == Phase.AIRBORNE:
        _control(t, -1, True, x, aux, d, p, tab, c, tel, u, sens, user)
        event_values(x, u, d, p, g, xdot, aux)
    return n_ev


@njit_inline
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


@njit_inline
def _inputs_changed(
    t, x, u, d, p, tab, c, tel, g_before, g, xdot, aux, events, n_ev, log, n_log, sens, stats, user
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
                t, lifted, x, u, d, p, tab, c, tel, g, xdot, aux, events, n_ev, sens, user
            )
        if n_log >= log.shape[0] or n_ev >= events.shape[0]:
            return n_log, n_ev, Status.log_full
        _record(log, n_log, t, x, u, d, aux, c, tel, p, tab, sens, stats, user)
        n_log += 1
    return n_log, n_ev, status


@njit
def _finite(x):
    for v in x:
        if not math.isfinite(v):
            return False
    return True


@njit
def segments(p):
    """Where each part of a run's float state lies (``layout.Seg``, in order): their offsets,
    then the length of the whole."""
    n_sens = (N_SM + int(p[Par.sens_lag_max]) + 1) * N_S
    sizes = (
        N_X,
        N_U,
        N_T,
        N_X,
        N_A,
        N_E,
        N_TURB,
        N_STAT,
        N_S,
        N_X,
        N_A,
        N_SIG,
        N_REF,
        N_OUT,
        controller_memory_size(p),
        n_sens,
        int(p[Par.user_pitch_mem_n]),
        int(p[Par.user_lat_mem_n]),
        N_RNG,
    )
    off = np.zeros(N_SEG + 1, np.int64)
    for j in range(N_SEG):
        off[j + 1] = off[j] + sizes[j]
    return off


@njit
def _part(m, off, j):
    return m[off[j] : off[j + 1]]


@njit_inline
def _parts(m, k, p, law_pitch, law_lateral, pitch, lateral, control, commands):
    """Views of a run's state: (x, u, d, tel, xdot, aux, g, z, stats, c, sens, user); ``sens``
    the sensors' memory, measurements and the measured copies of x and aux; ``user`` the laws
    and their arrays (as ``gnc.control.controller`` reads them) with the commands given in
    place of the laws' and whether any is, then the run's built-in pitch and lateral law
    (``gnc.laws``)."""
    o = segments(p)
    sens = (
        _part(m, o, Seg.sens).reshape(((o[Seg.sens + 1] - o[Seg.sens]) // N_S, N_S)),
        _part(m, o, Seg.y),
        _part(m, o, Seg.xm),
        _part(m, o, Seg.am),
        control,
    )
    overriding = False
    for v in commands:
        if not math.isnan(v):
            overriding = True
    user = (
        law_pitch,
        law_lateral,
        _part(m, o, Seg.sig),
        _part(m, o, Seg.ref),
        _part(m, o, Seg.out),
        _part(m, o, Seg.mem_pitch),
        _part(m, o, Seg.mem_lateral),
        _part(m, o, Seg.rng).view(np.uint64),
        commands,
        overriding,
        pitch,
        lateral,
    )
    return (
        _part(m, o, Seg.x),
        _part(m, o, Seg.u),
        k[N_RUN:],
        _part(m, o, Seg.tel),
        _part(m, o, Seg.xdot),
        _part(m, o, Seg.aux),
        _part(m, o, Seg.g),
        _part(m, o, Seg.z),
        _part(m, o, Seg.stats),
        _part(m, o, Seg.c),
        sens,
        user,
    )


@njit
def _stop(k, step, n_log, n_ev, status):
    """Keep where the run is in its integers; returns its status."""
    k[Run.step], k[Run.n_log], k[Run.n_ev], k[Run.status] = step, n_log, n_ev, status
    return status


@njit
def start(
    x0, d0, p, tab, m, k, log, events, law_pitch, law_lateral, pitch, lateral, control, commands
):
    """Set a run up at brake release (or its initial state) in ``m`` (``segments(p)[-1]``
    floats) and ``k`` (len(Run) + len(Disc) integers): the controllers' first tick, the events
    already due, the first log row. Returns the status (RUNNING, or how the run ended already).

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
        Schedules, MPC rows, the nominal trajectory, the turbulence normals, the sensors'
        coefficients and standard normals, the user laws' parameters and initial memory, at
        the offsets ``p`` holds.
    log : float64 array (rows, len(Log) or more)
        Filled with one row per logged step and per event, SI and radians; columns past
        len(Log) take the user laws' memory and commands (``_record_user``).
    events : float64 array (rows, len(EvCol))
        Filled with the located events.
    law_pitch, law_lateral : ``gnc.user.LAW``
        The user laws (``gnc.user.no_law`` for a channel no user law flies).
    pitch, lateral : ``gnc.laws.PITCH``, ``gnc.laws.LATERAL``
        The built-in pitch and lateral law of the run's codes (``gnc.laws.PITCH_LAWS``,
        ``LATERAL_LAWS``; ``no_pitch``, ``no_lateral`` where none flies).
    control : ``gnc.control.CONTROLLER``
        The control laws of a tick, ``gnc.control.controller``: a function argument, so
        that it is compiled once, not again inside each function of the loop.
    commands : float64 array (len(Cmd),)
        Commands in place of the laws' (NaN: the laws' own).
    """
    m[:] = 0.0
    k[:] = 0
    x, u, d, tel, xdot, aux, g0, z, stats, c, sens, user = _parts(
        m, k, p, law_pitch, law_lateral, pitch, lateral, control, commands
    )
    x[:] = x0
    d[:] = d0
    stats[:] = STAT_INITIAL
    c[Ctl.K_F] = 1.0
    c[Ctl.t_rotation] = -1.0
    for part, off in ((user[5], Par.user_pitch_mem_off), (user[6], Par.user_lat_mem_off)):
        o = int(p[off])
        part[:] = tab[o : o + part.shape[0]]
    seed(user[7], int(p[Par.user_seed]))
    n_log, n_ev, t = 0, 0, 0.0
    if p[Par.turb_W20] > 0.0:
        turbulence(0, x, u, d, p, tab, z, np.empty((6, 3, 3)))
    event_values(x, u, d, p, g0, xdot, aux)
    if p[Par.sens_on] != 0:
        sample(0, x, aux, p, tab, sens[0])
    _control(t, 0, False, x, aux, d, p, tab, c, tel, u, sens, user)
    n_ev = _ideal_rotation(t, x, u, d, p, aux, events, n_ev)
    event_values(x, u, d, p, g0, xdot, aux)
    n_ev = _after_events(t, False, x, u, d, p, tab, c, tel, g0, xdot, aux, events, n_ev, sens, user)
    n_ev = _fire_negative(PASSED_AT_START, t, x, u, d, p, g0, xdot, aux, events, n_ev)[0]
    _record(log, n_log, t, x, u, d, aux, c, tel, p, tab, sens, stats, user)
    n_log += 1
    status = Status.RUNNING
    if not known_laws(p):  # a law code the dispatch does not wire flies nothing in its place
        status = Status.unknown_law
    elif c[Ctl.user_fail] != 0:
        status = int(c[Ctl.user_fail])
    return _stop(k, 0, n_log, n_ev, status)


@njit
def advance(
    m, k, p, tab, log, events, law_pitch, law_lateral, pitch, lateral, control, commands, i_stop
):
    """Fly the run of (m, k) (``start``) on from its next step up to step ``i_stop`` (not
    flown) or to its end, the laws' commands replaced by those of ``commands`` that are not
    NaN at every control tick; the arrays are as ``start``'s. Returns the status: RUNNING if
    the run goes on, else how it ended (then a later call flies nothing)."""
    if k[Run.status] != Status.RUNNING:
        return k[Run.status]
    x, u, d, tel, xdot, aux, g0, z, stats, c, sens, user = _parts(
        m, k, p, law_pitch, law_lateral, pitch, lateral, control, commands
    )
    # the step's own arithmetic on borrowed views (``_jit.borrowed``): each array a call hands
    # over would cost two atomic reference counts, and a step makes over a hundred such calls
    xb, ub, db, pb, xdotb, auxb = (
        borrowed(x),
        borrowed(u),
        borrowed(d),
        borrowed(p),
        borrowed(xdot),
        borrowed(aux),
    )
    logb, cb, telb, statsb = borrowed(log), borrowed(c), borrowed(tel), borrowed(stats)
    scratch = np.empty(7 * N_X + 3 * N_E + 6 * 3 * 3)  # kept alive to the end (see below)
    room = borrowed(scratch)
    work = room[: 5 * N_X].reshape((5, N_X))
    x_new, x_try = room[5 * N_X : 6 * N_X], room[6 * N_X : 7 * N_X]
    o_e = 7 * N_X
    g1, g_try, s_ev = (
        room[o_e : o_e + N_E],
        room[o_e + N_E : o_e + 2 * N_E],
        room[o_e + 2 * N_E : o_e + 3 * N_E],
    )
    z_work = room[o_e + 3 * N_E :].reshape((6, 3, 3))
    dt = p[Par.dt]
    n_steps = int(p[Par.t_end] / dt + 0.5)
    n_ctrl = max(1, int(p[Par.control_period] / dt + 0.5))
    n_log, n_ev, i0 = k[Run.n_log], k[Run.n_ev], k[Run.step]
    ideal = active(p)
    log_every = int(p[Par.log_every])  # 0: the first row, the events and the last row only
    sensing = p[Par.sens_on] != 0
    timed_faults = p[Par.timed_faults] != 0.0
    user_laws = user_active(p)
    turbulent = p[Par.turb_W20] > 0.0
    if i0 == 0 and user[9]:  # the commands of the first tick, which ``start`` flew
        _override(u, user)
        event_values(x, u, d, p, g0, xdot, aux)
    for i in range(i0, min(i_stop, n_steps)):
        t = i * dt
        if timed_faults:  # tested here: a call hands its arrays over at a cost, every step
            n_ev = _timed_faults(t, x, u, d, p, g0, xdot, aux, events, n_ev)
        if turbulent and i > 0:  # before the tick: the controllers measure the air it moves
            g_try[:] = g0
            turbulence(i, x, u, d, p, tab, z, z_work)
            # fmt: off
            n_log, n_ev, status = _inputs_changed(
                t, x, u, d, p, tab, c, tel, g_try, g0, xdot, aux, events, n_ev,
                log, n_log, sens, stats, user,
            )
            # fmt: on
            if status != Status.RUNNING:
                return _stop(k, i, n_log, n_ev, status)
        if i % n_ctrl == 0 and i > 0:
            if user_laws:  # where the run is, should a user law raise
                _stop(k, i, n_log, n_ev, Status.RUNNING)
            _control(t, i // n_ctrl, False, x, aux, d, p, tab, c, tel, u, sens, user)
            if c[Ctl.user_fail] != 0:  # the last row shows the state it failed at
                if n_log < log.shape[0]:
                    _record(log, n_log, t, x, u, d, aux, c, tel, p, tab, sens, stats, user)
                    n_log += 1
                return _stop(k, i, n_log, n_ev, int(c[Ctl.user_fail]))
            if ideal:  # the attitude, hence every event function, follows the commands
                n_ev = _ideal_rotation(t, x, u, d, p, aux, events, n_ev)
                g_try[:] = g0
                # a re-trim can unload the main gear at the tick itself
                # fmt: off
                n_log, n_ev, status = _inputs_changed(
                    t, x, u, d, p, tab, c, tel, g_try, g0, xdot, aux, events, n_ev,
                    log, n_log, sens, stats, user,
                )
                # fmt: on
                if status != Status.RUNNING:
                    return _stop(k, i, n_log, n_ev, status)
        h = dt
        while True:
            # xdot holds the derivative at x (from its event evaluation) unless the attitude
            # itself follows the commands (ideal mode)
            rk4_step(xb, ub, db, pb, h, x_new, work, auxb, xdotb, not ideal)
            event_values(x_new, ub, db, pb, g1, xdotb, auxb)
            s_min = 2.0
            for j in range(N_E):
                s_ev[j] = 2.0
                if g0[j] >= 0.0 and g1[j] < 0.0:
                    s_ev[j] = locate_event(
                        j, xb, ub, db, pb, h, g0[j], g1[j], x_try, work, g_try, xdotb, auxb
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
                # fmt: off
                n_ev = _after_events(
                    t, lifted, x, u, d, p, tab, c, tel, g0, xdot, aux, events, n_ev, sens,
                    user,
                )
                # fmt: on
            # a full event record would drop the next event (a lift-off among them)
            if n_log >= log.shape[0] or n_ev >= events.shape[0]:
                return _stop(k, i, n_log, n_ev, Status.log_full)
            _record(log, n_log, t, x, u, d, aux, c, tel, p, tab, sens, stats, user)
            n_log += 1
            if status == Status.RUNNING and c[Ctl.user_fail] != 0:  # at a lift-off's tick
                status = int(c[Ctl.user_fail])
            if status != Status.RUNNING:
                return _stop(k, i, n_log, n_ev, status)
            if h <= T_MIN_STEP:
                break
        nq = 1.0 / math.sqrt(
            x[State.q0] ** 2 + x[State.q1] ** 2 + x[State.q2] ** 2 + x[State.q3] ** 2
        )
        x[State.q0] *= nq
        x[State.q1] *= nq
        x[State.q2] *= nq
        x[State.q3] *= nq
        if not _finite(xb):
            return _stop(k, i, n_log, n_ev, Status.non_finite_state)
        if sensing and (i + 1) % n_ctrl == 0:  # the state of the next tick: sample it now,
            sample((i + 1) // n_ctrl, x, aux, p, tab, sens[0])  # so the log shows it there
        # every step's row is made and folded into the statistics, so that the metrics are
        # exact at any log rate; the next free row holds it, and only a logged one is kept
        if n_log >= log.shape[0]:
            return _stop(k, i, n_log, n_ev, Status.log_full)
        _record(logb, n_log, (i + 1) * dt, xb, ub, db, auxb, cb, telb, pb, tab, sens, statsb, user)
        if (log_every > 0 and (i + 1) % log_every == 0) or i == n_steps - 1:
            n_log += 1
    scratch[0] = 0.0  # the scratch's last use: its borrowed views are used up to here
    if min(i_stop, n_steps) < n_steps:
        return _stop(k, max(i0, i_stop), n_log, n_ev, Status.RUNNING)
    return _stop(k, n_steps, n_log, n_ev, Status.time_limit)


@njit
def advance_many(
    m, k, p, tab, log, events, law_pitch, law_lateral, pitch, lateral, control, commands, n_ticks
):
    """``advance`` each run of a batch (a row of every array: m, k, p, tab, commands; a
    block of log and events) ``n_ticks`` control ticks on, in one call; returns the statuses."""
    status = np.empty(m.shape[0], np.int64)
    for j in range(m.shape[0]):
        n_ctrl = max(1, int(p[j, Par.control_period] / p[j, Par.dt] + 0.5))
        i_stop = k[j, Run.step] + n_ticks * n_ctrl
        # fmt: off
        status[j] = advance(
            m[j], k[j], p[j], tab[j], log[j], events[j], law_pitch, law_lateral, pitch, lateral,
            control, commands[j], i_stop,
        )
        # fmt: on
    return status
