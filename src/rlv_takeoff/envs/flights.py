"""The runs of an environment, n copies of one task's scenario in the loop's own arrays (a row
each), stepped together by one call of the compiled loop a step; a copy is reset alone. The
single environment is n = 1 of the same, so its transitions are the vector one's."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import (
    NO_COMMANDS,
    batch_stepper,
    flown,
    kernels,
    log_rows,
    state_size,
)
from rlv_takeoff.core.layout.user import Run
from rlv_takeoff.core.sim.loop import segments
from rlv_takeoff.envs.kernels import command, ends, read_out
from rlv_takeoff.envs.observation import (
    BOUNDS,
    INV_SCALE,
    N_OBS,
    REASONS,
    TERMINATED,
    TIME_LIMIT,
    columns,
)
from rlv_takeoff.envs.task import Task

ROOM = 16  # events a step may record: the record is emptied before each (``kernels.command``)


class Flights:
    """``n`` runs of ``task``: ``reset`` one, ``step`` them all a control tick with the
    agents' actions; after either, ``signals`` (SI, by ``observation.Obs``) and ``obs`` (the
    observations, float32) hold each copy's, ``status`` its ``layout.Status``."""

    def __init__(self, task: Task, n: int) -> None:
        self.task = task
        p, tab = task.packed.p, task.packed.tab
        n_m, n_k = state_size(p)
        self.m, self.k = np.zeros((n, n_m)), np.zeros((n, n_k), np.int64)
        self.p, self.tab = np.tile(p, (n, 1)), np.tile(tab, (n, 1))
        self.log = np.zeros((n, log_rows(p, ROOM), lay.N_L))
        self.events = np.zeros((n, ROOM, lay.N_EV_COL))
        self.commands = np.tile(NO_COMMANDS, (n, 1))
        self.signals = np.zeros((n, N_OBS))
        self.obs = np.zeros((n, N_OBS), np.float32)
        self.status = np.zeros(n, np.int64)
        self._seeds = np.full((n, 2), -1, np.int64)  # the seeds of each copy's tables
        self._columns = columns(segments(p))
        self._start = kernels()[0]
        self._laws = flown(p, task.laws)
        self._advance = batch_stepper(p, task.laws)

    def reset(self, i: int, values: Mapping[str, float]) -> None:
        """Copy ``i`` at the start of an episode with the dispersed ``values``
        (``Dispersal.draw``); ``read`` then observes it."""
        p, tab = self.p[i], self.tab[i]
        x0, d0 = self.task.dispersal.write(values, p, tab, self._seeds[i])
        arrays = (self.m[i], self.k[i], self.log[i], self.events[i])
        self.status[i] = self._start(x0, d0, p, tab, *arrays, *self._laws, NO_COMMANDS)

    def read(self) -> None:
        """Every copy's signals and observation now."""
        read_out(self.m, self.k, self._columns, INV_SCALE, *BOUNDS, self.signals, self.obs)

    def step(self, actions: np.ndarray) -> np.ndarray:
        """Fly every copy one control tick with ``actions`` (float64, a row per copy, each in
        [-1, 1]: clipped), and observe them; returns the statuses."""
        task, m, k = self.task, self.m, self.k
        command(actions, task.gain, task.offset, task.channels, self.commands, k)
        self.status = self._advance(m, k, self.p, self.tab, self.log, self.events, self.commands, 1)
        read_out(m, k, self._columns, INV_SCALE, *BOUNDS, self.signals, self.obs)
        return self.status

    def ended(self) -> tuple[np.ndarray, np.ndarray, int]:
        """(terminated, truncated) of each copy's episode by its status (``observation``'s
        meanings), and how many ended."""
        n = self.status.shape[0]
        terminated, truncated = np.empty(n, np.bool_), np.empty(n, np.bool_)
        count = ends(self.status, TERMINATED, TIME_LIMIT, terminated, truncated)
        return terminated, truncated, count

    def outcome(self, i: int) -> dict[str, float | bool | str]:
        """How copy ``i``'s episode ended, for its ``info``: the reason (a ``layout.Status``
        name), whether it is a success (the safe altitude reached) and the time [s]."""
        status = int(self.status[i])
        last = int(self.k[i, Run.n_log]) - 1  # the row of the state the step ended at
        return {
            "reason": REASONS[status],
            "success": status == lay.Status.safe_altitude,
            "t_s": float(self.log[i, last, lay.Log.t_s]),
        }
