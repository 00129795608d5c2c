"""A run flown tick by tick from Python (``Simulator``): reset, step with commands in place of
the laws', named observations and a complete snapshot of the run, all on the compiled loop's
own arrays (``core.sim.loop``: a run is its floats ``m``, its integers ``k``, its log and its
events), so that a run flown a tick a call, or saved and restored, is the run ``simulate``
flies, bit for bit."""

from __future__ import annotations

import difflib
import hashlib
import math
import operator
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rlv_takeoff.config import Scenario, Vehicle, load_scenario, override, validate_scenario
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import (
    EVENTS_MAX,
    NO_COMMANDS,
    UserLawError,
    announce_compilation,
    flown,
    interruptible,
    kernels,
    log_rows,
    state_size,
    stepper,
)
from rlv_takeoff.core.layout.user import Run, Seg
from rlv_takeoff.core.sim.loop import segments
from rlv_takeoff.design.flown_laws import flown_laws, with_laws
from rlv_takeoff.design.nominal import DesignError
from rlv_takeoff.simulation.flight import Result, prepare, result_of

# the commands a step may give, SI and radians (``layout.Cmd``: the turbulence held in the same
# array is the model's, not a command), and each angle in degrees too: name -> (index, to SI)
_CONTROLS = [c for c in lay.Cmd if c.name.endswith("_cmd")]
COMMANDS: dict[str, tuple[int, float]] = {
    **{c.name: (int(c), 1.0) for c in _CONTROLS},
    **{f"{c.name}_deg": (int(c), math.radians(1.0)) for c in _CONTROLS if c.unit == "rad"},
}


def commands_markdown() -> str:
    """The commands a step may give (``COMMANDS``) as a Markdown table, for the docs."""
    rows = []
    for c in _CONTROLS:
        degrees = f"`{c.name}_deg`" if c.unit == "rad" else "-"
        rows.append(f"| `{c.name}` | {c.unit} | {c.doc} | {degrees} |")
    return "\n".join(["| command | unit | meaning | in degrees |", "|---|---|---|---|", *rows])


_NAMES = {**{s.name: (0, int(s)) for s in lay.State}, **{a.name: (1, int(a)) for a in lay.Aux}}
_NAMES.update({c.name: (2, int(c)) for c in lay.Cmd})
_PHASES = {int(phase): phase for phase in lay.Phase}
# plain ints: an enum member costs numpy a conversion as an index, on the hot path
_STEP, _N_LOG, _N_EV, _STATUS = int(Run.step), int(Run.n_log), int(Run.n_ev), int(Run.status)
_PHASE = len(Run) + int(lay.Disc.phase)
_RUNNING, _T = int(lay.Status.RUNNING), int(lay.Log.t_s)
_LAW_FAILED = int(lay.Status.user_law_failed)


def _unknown(name: str, known: Mapping[str, object], what: str) -> str:
    close = difflib.get_close_matches(name, list(known), n=3, cutoff=0.5)
    hint = f"; did you mean {', '.join(close)}?" if close else f"; known: {', '.join(known)}"
    return f"no {what} {name!r}{hint}"


class Observation(Mapping[str, float]):
    """The run at ``t_s``, SI and radians (the core's units, not the ``Result``'s degrees): a
    read-only mapping of every name of ``layout.State``, ``Aux`` and ``Cmd`` to its value, with
    the arrays themselves (copies, taken when the observation was made): ``x`` by ``State``,
    ``aux`` by ``Aux``, ``u`` the commands held over the last tick by ``Cmd``; and the contact
    ``phase`` (``layout.Phase``)."""

    __slots__ = ("aux", "phase", "t_s", "u", "x")

    def __init__(
        self, t_s: float, phase: lay.Phase, x: np.ndarray, aux: np.ndarray, u: np.ndarray
    ) -> None:
        self.t_s, self.phase, self.x, self.aux, self.u = t_s, phase, x, aux, u

    def __getitem__(self, name: str) -> float:
        if name not in _NAMES:
            raise KeyError(_unknown(name, _NAMES, "state, auxiliary or command"))
        array, index = _NAMES[name]
        return float((self.x, self.aux, self.u)[array][index])

    def __iter__(self) -> Iterator[str]:
        return iter(_NAMES)

    def __len__(self) -> int:
        return len(_NAMES)

    def __repr__(self) -> str:
        return f"Observation(t_s={self.t_s:g}, phase={self.phase.name}, V={self['V']:.6g} m/s)"


@dataclass(frozen=True)
class Snapshot:
    """A run at one instant, complete (``Simulator.state``): copies of the loop's arrays (the
    floats ``m``, the integers ``k``, the log rows and the events so far), the seed of its
    random streams, what a user law raised if one ended the run, and the identity of the run
    it belongs to. Opaque; it pickles."""

    identity: str
    scenario: str
    seed: int | None
    m: np.ndarray
    k: np.ndarray
    log: np.ndarray
    events: np.ndarray
    raised: str | None = None


def stream_seeds(seed: int) -> tuple[int, int, int]:
    """The seeds of the turbulence, the sensors and the user laws' generator that
    ``Simulator.reset(seed)`` flies: the first three words of
    ``numpy.random.SeedSequence(seed)``, cut to 53 bits (the user laws' seed is exact in a
    float parameter)."""
    words = np.random.SeedSequence(seed).generate_state(3, np.uint64) >> np.uint64(11)
    return int(words[0]), int(words[1]), int(words[2])


def _seeded(scenario: Scenario, seed: int) -> Scenario:
    """``scenario`` with its random streams drawn from ``seed`` (``stream_seeds``)."""
    turbulence, sensors, user = stream_seeds(seed)
    return override(
        scenario,
        wind={"turbulence_seed": turbulence},
        sensors={"seed": sensors},
        control={"user": {"seed": user}},
    )


class Simulator:
    """A scenario flown tick by tick (one control period a tick), from Python.

    ``reset`` sets it at brake release; ``step`` flies control ticks, commands given replacing
    the laws' own; ``observation`` names the state; ``state`` and ``restore`` save and
    restore the run exactly; ``result`` is its ``Result`` so far. Flown ``step(1)`` by
    ``step(1)`` to its end (``done``) it is ``simulate(scenario)`` bit for bit.

    Parameters
    ----------
    scenario : Scenario, str or Path
        As ``simulate`` takes it: a scenario object, a built-in name or a TOML file.
    vehicle : Vehicle, optional
        The vehicle; by default the scenario's own.
    pitch_law, lateral_law : optional
        A user law flying the channel, as ``simulate`` takes them (docs/open-loop.md).

    Raises
    ------
    ConfigError
        The scenario is not valid (the key named), or a user law cannot fly (``LawError``).
    DesignError
        Its nominal trajectory cannot be designed (``simulate`` gives a Result with the
        status ``nominal_design_failed`` instead): there is no run to step.

    The arrays ``x`` (by ``layout.State``), ``aux`` (``Aux``) and ``u`` (``Cmd``) are read-only
    views of the run's own state, for hot loops: they change as it flies; ``observation`` (and
    what ``reset`` and ``step`` return) holds copies. The first Simulator of a process compiles
    the binding of the loop to the laws (a few seconds, once).
    """

    def __init__(
        self,
        scenario: Scenario | str | Path,
        vehicle: Vehicle | None = None,
        *,
        pitch_law: object = None,
        lateral_law: object = None,
    ) -> None:
        if not isinstance(scenario, Scenario):
            scenario, loaded = load_scenario(scenario)
            vehicle = vehicle or loaded
        given = {"pitch": pitch_law, "lateral": lateral_law}
        self._base, self._vehicle = validate_scenario(with_laws(scenario, given), vehicle)
        announce_compilation()
        self._flown = flown_laws(self._base, given)
        digest = hashlib.sha256(self._base.model_dump_json().encode())
        digest.update(self._vehicle.model_dump_json().encode())
        self._identity = digest.hexdigest()  # the laws are named in the scenario
        self._raised: str | None = None
        self._load(None)
        p, user_laws = self._packed.p, self._flown.functions
        self._start, self._laws = kernels()[0], flown(p, user_laws)
        self._advance = stepper(p, user_laws)
        self._allocate()
        self.reset()

    def _load(self, seed: int | None) -> None:
        """The arrays of the run of ``seed`` (None: the scenario's own streams): they differ
        from another seed's in their random numbers alone, not in their sizes."""
        scenario = self._base if seed is None else _seeded(self._base, seed)
        try:
            packed, nominal, schedules = prepare(scenario, self._vehicle, self._flown)
        except DesignError as exc:
            raise DesignError(
                f"scenario '{self._base.name}': its nominal cannot be designed ({exc}), so "
                "there is no run to step"
            ) from None
        self._scenario, self._seed = scenario, seed
        self._packed, self._nominal, self._schedules = packed, nominal, schedules
        self._p, self._tab = packed.p, packed.tab

    def _allocate(self) -> None:
        """The state, the recorder and the views of the run ``_load`` packed."""
        p = self._p
        n_m, n_k = state_size(p)
        self._m, self._k = np.empty(n_m), np.empty(n_k, np.int64)
        # the room ``run_packed`` ends with, at most: the run it flies, whatever room it needs
        self._log = np.empty((log_rows(p, EVENTS_MAX), lay.N_L + self._flown.columns))
        self._events = np.empty((EVENTS_MAX, lay.N_EV_COL))
        self._o = o = segments(p)
        self.x, self.aux, self.u = self._view(Seg.x), self._view(Seg.aux), self._view(Seg.u)
        self._stats = self._m[o[Seg.stats] : o[Seg.stats + 1]]
        self._commands = np.empty(lay.N_U)
        self._n_ctrl = max(1, int(p[lay.Par.control_period] / p[lay.Par.dt] + 0.5))
        self._dt = float(p[lay.Par.dt])
        self._log_every = int(p[lay.Par.log_every])

    def _view(self, part: int) -> np.ndarray:
        view = self._m[self._o[part] : self._o[part + 1]]
        view.flags.writeable = False
        return view

    def reset(self, seed: int | None = None) -> Observation:
        """Back to brake release (the scenario's initial state); with ``seed``, the random
        streams (turbulence, sensors and the user laws' generator) drawn from it
        (``stream_seeds``), else the scenario's own. Returns the observation."""
        if seed is not None:
            seed = operator.index(seed)
        if seed != self._seed:
            self._load(seed)
        packed = self._packed
        arrays = (self._p, self._tab, self._m, self._k, self._log, self._events)
        self._raised = None
        self._flown.ended(lay.Status.RUNNING)  # nothing a Python law raised before
        try:
            self._start(packed.x0, packed.d0, *arrays, *self._laws, NO_COMMANDS)
        except Exception as exc:  # a user law's, at the first tick
            self._law_raised(exc)
        self._python_raised()
        return self.observation

    def step(self, n_ticks: int = 1, commands: Mapping[str, float] | None = None) -> Observation:
        """Fly ``n_ticks`` control ticks on (fewer if the run ends on the way), with
        ``commands`` (name: value, SI and radians, or degrees for a ``*_deg`` name; the names of
        ``COMMANDS``) in place of the laws' own at each of them; NaN leaves a channel to its
        law. Returns the observation. ``RuntimeError`` once the run has ended; a user law's
        exception ends the run (``user_law_error``, as ``simulate``'s) and is raised again as
        a ``UserLawError``."""
        k = self._k
        if k.item(_STATUS) != _RUNNING:  # ``item``: numpy's scalars are slow on this path
            raise RuntimeError(
                f"the run has ended ({self.status} at t = {self.t_s:g} s): reset() or "
                "restore() before step()"
            )
        n = operator.index(n_ticks)
        if n < 1:
            raise ValueError(f"n_ticks = {n}: a step flies one tick or more")
        given = NO_COMMANDS if commands is None else self._given(commands)
        i_stop = k.item(_STEP) + n * self._n_ctrl
        try:
            self._advance(self._m, k, self._p, self._tab, self._log, self._events, given, i_stop)
        except SystemError:
            with interruptible():  # a Ctrl-C in the compiled call is a KeyboardInterrupt
                raise
        except Exception as exc:
            self._law_raised(exc)
        self._python_raised()
        return self.observation

    def _python_raised(self) -> None:
        """A Python law's exception ends the core's run as ``user_law_failed``: it is a
        ``user_law_error`` as a numba law's (``FlownLaws.ended``)."""
        if self._k.item(_STATUS) == _LAW_FAILED:
            _, error = self._flown.ended(lay.Status.user_law_failed)
            if error is not None:
                self._law_raised(error)

    def _law_raised(self, exc: Exception) -> None:
        """A user law raised ``exc`` (nothing else of the core raises): the run ends there,
        with the status ``user_law_error`` and what it flew (as ``simulate``'s), and the
        exception is raised again as a ``UserLawError``."""
        if not self._flown.flying:
            raise exc
        k = self._k
        k[_STATUS] = lay.Status.user_law_error  # the core kept where the run was
        rows, events = self._log[: k[_N_LOG]].copy(), self._events[: k[_N_EV]].copy()
        error = UserLawError(exc, rows, events, self._stats.copy())
        self._raised = str(error)
        raise error from exc

    def _given(self, commands: Mapping[str, float]) -> np.ndarray:
        """The commands array of ``commands`` (NaN where none is given)."""
        given = self._commands
        given[:] = np.nan
        for name, value in commands.items():
            if name not in COMMANDS:
                raise ValueError(_unknown(name, COMMANDS, "command"))
            index, to_si = COMMANDS[name]
            given[index] = float(value) * to_si
        return given

    @property
    def observation(self) -> Observation:
        """The run now (copies of its arrays)."""
        at = self.t_s
        phase = _PHASES[self._k.item(_PHASE)]
        return Observation(at, phase, self.x.copy(), self.aux.copy(), self.u.copy())

    @property
    def done(self) -> bool:
        """Whether the run has ended (its ``status`` is not ``RUNNING``)."""
        return self._k.item(_STATUS) != _RUNNING

    @property
    def status(self) -> str:
        """``RUNNING``, or how the run ended (a ``layout.Status`` name, as ``Result.status``)."""
        return lay.Status(int(self._k[_STATUS])).name

    @property
    def phase(self) -> lay.Phase:
        """The contact phase now."""
        return _PHASES[self._k.item(_PHASE)]

    @property
    def t_s(self) -> float:
        """The time of the state [s]: that of the next tick while the run goes on, that of its
        last row once it has ended (an event within a step ends it there)."""
        k = self._k
        if k.item(_STATUS) == _RUNNING:
            return k.item(_STEP) * self._dt
        return self._log.item(k.item(_N_LOG) - 1, _T)

    @property
    def seed(self) -> int | None:
        """The seed of the random streams flown (``reset``); None: the scenario's own."""
        return self._seed

    @property
    def scenario(self) -> Scenario:
        """The scenario flown, with the seeds of its random streams (``reset``)."""
        return self._scenario

    def _rows(self) -> int:
        """The log rows of the run so far: those kept and, while it goes on, the row of the
        state now if the log rate did not keep it (the last row of a run ending now)."""
        k = self._k
        n, step = int(k[_N_LOG]), int(k[_STEP])
        if k[_STATUS] != _RUNNING or step == 0:
            return n
        every = self._log_every
        return n if every > 0 and step % every == 0 else n + 1

    def result(self) -> Result:
        """The ``Result`` of the run so far (its time series, events and metrics, with the
        state now as its last row; the status ``RUNNING`` while it goes on); once ``done``,
        the Result ``simulate`` gives."""
        flown = (
            self._log[: self._rows()].copy(),
            self._events[: self._k[_N_EV]].copy(),
            int(self._k[_STATUS]),
            self._stats.copy(),
        )
        at = (self._scenario, self._vehicle, self._packed)
        return result_of(
            *at, flown, self._nominal, self._schedules, laws=self._flown, raised=self._raised
        )

    def state(self) -> Snapshot:
        """A complete snapshot of the run now (``restore``): every array the loop carries from
        one step to the next, copied."""
        return Snapshot(
            self._identity,
            self._base.name,
            self._seed,
            self._m.copy(),
            self._k.copy(),
            self._log[: min(int(self._k[_N_LOG]) + 1, self._log.shape[0])].copy(),
            self._events[: self._k[_N_EV]].copy(),
            self._raised,
        )

    def restore(self, snapshot: Snapshot) -> Observation:
        """The run back where ``snapshot`` (``state``) was taken, with its random streams;
        ``ValueError`` for a snapshot of another scenario, vehicle or laws. Returns the
        observation."""
        name = self._base.name
        if not isinstance(snapshot, Snapshot) or snapshot.identity != self._identity:
            if not isinstance(snapshot, Snapshot):
                whose = f"{type(snapshot).__name__}, not a Simulator.state(),"
            elif snapshot.scenario != name:
                whose = f"of scenario '{snapshot.scenario}'"
            else:  # the same name, another configuration
                whose = "of another run (a key, the vehicle or a user law differs)"
            raise ValueError(
                f"cannot restore a snapshot {whose} into a Simulator of scenario '{name}'"
            )
        if snapshot.seed != self._seed:
            self._load(snapshot.seed)
        self._m[:] = snapshot.m
        self._k[:] = snapshot.k
        self._log[: len(snapshot.log)] = snapshot.log
        self._events[: len(snapshot.events)] = snapshot.events
        self._raised = snapshot.raised
        return self.observation

    def __repr__(self) -> str:
        return f"Simulator('{self._base.name}', t_s={self.t_s:g}, status={self.status})"
