"""Running chunks of cases: one case is a row whatever happens to it; chunks go to persistent
worker processes on this machine (warmed once: compiled core loaded, nominal designed and kept
in ``nominal.cached_design`` across chunks, BLAS on one thread) or to a dask.distributed
cluster. The results come back to the caller one finished chunk at a time."""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import signal
import time
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from functools import lru_cache
from itertools import islice
from multiprocessing.connection import Connection, wait
from typing import Any

from threadpoolctl import threadpool_limits

from rlv_takeoff.config import ConfigError, Scenario, load_vehicle, override
from rlv_takeoff.config.keys import nest
from rlv_takeoff.core._jit import core_digest
from rlv_takeoff.simulation.flight import simulate

GRACE_S = 0.5  # a case still running this long past its limit is stopped by the parent
POLL_S = 0.2
# row statuses of cases that did not give a simulation result
INVALID, ERROR, TIMEOUT, CRASHED = "invalid", "error", "timeout", "crashed"
NOT_SIMULATED = (INVALID, ERROR, TIMEOUT, CRASHED)


class CampaignError(RuntimeError):
    """The campaign cannot go on (no worker starts, a cluster runs another core)."""


@dataclass(frozen=True)
class Job:
    """What every worker needs: the resolved base scenario (JSON tables), the campaign's name
    and seed, the per-case time limit and the core the cases must run on."""

    scenario: dict[str, Any]
    name: str
    seed: int
    time_limit_s: float
    core: str


@dataclass(frozen=True)
class Chunk:
    """Consecutive cases and the value of every varied key for each (plain Python lists)."""

    cases: list[int]
    values: dict[str, list[Any]]

    def inputs(self, j: int) -> dict[str, Any]:
        return {key: column[j] for key, column in self.values.items()}


Done = Callable[[Chunk, list[dict[str, Any]]], None]


def case_scenario(base: Scenario, name: str, case: int, inputs: dict[str, Any]) -> Scenario:
    """Case ``case`` of campaign ``name``: ``base`` with its varied keys, validated."""
    return override(base, **nest({"name": f"{name} case {case}", **inputs}))


def outcome_row(status: str, message: str) -> dict[str, Any]:
    """The metrics of a case that gave no simulation result."""
    return {"outcome": "failure", "success": False, "status": status, "failure_reason": message}


def run_case(job: Job, base: Scenario, case: int, inputs: dict[str, Any]) -> dict[str, Any]:
    """One case as a table row: its inputs, the metrics of its run (or why there are none:
    'invalid' for a configuration error, 'error' for an exception, 'timeout' past the time
    limit) and its wall time."""
    t0 = time.perf_counter()
    try:
        metrics = simulate(case_scenario(base, job.name, case, inputs)).metrics
    except ConfigError as exc:
        metrics = outcome_row(INVALID, str(exc))
    except Exception as exc:  # a case that raises is a row; the campaign goes on
        metrics = outcome_row(ERROR, f"{type(exc).__name__}: {exc}")
    wall_s = time.perf_counter() - t0
    return row(job, case, inputs, timeout(job) if wall_s > job.time_limit_s else metrics, wall_s)


def row(
    job: Job, case: int, inputs: dict[str, Any], metrics: dict[str, Any], wall_s: float | None
) -> dict[str, Any]:
    """A table row: the case, the campaign seed, the inputs, the metrics, the wall time."""
    return {"case": case, "seed": job.seed, **inputs, **metrics, "wall_s": wall_s}


def timeout(job: Job) -> dict[str, Any]:
    """The metrics of a case past the time limit."""
    return outcome_row(TIMEOUT, f"ran past the time limit of {job.time_limit_s:g} s")


def job_scenario(scenario: Scenario) -> dict[str, Any]:
    """``scenario`` as the JSON tables a worker rebuilds it from (``base_of``), its vehicle
    written out, so that it runs the same in any folder and on any machine."""
    tables = scenario.model_dump(mode="json", exclude_none=True)
    vehicle = load_vehicle(scenario.vehicle).model_dump(mode="json")
    return {**tables, "vehicle": {"base": "default", **vehicle}}


@lru_cache(maxsize=4)
def _base(scenario_json: str) -> Scenario:
    return Scenario.model_validate(json.loads(scenario_json))


def base_of(job: Job) -> Scenario:
    """The job's base scenario, validated once per process."""
    return _base(json.dumps(job.scenario, sort_keys=True))


def run_chunk(job: Job, chunk: Chunk) -> list[dict[str, Any]]:
    """The rows of a chunk, run here (the task of a dask worker)."""
    if core_digest() != job.core:
        raise CampaignError(
            f"a worker runs rlv-takeoff core {core_digest()}, the campaign "
            f"core {job.core}: install the same version on every worker"
        )
    base = base_of(job)
    with threadpool_limits(limits=1):
        return [run_case(job, base, case, chunk.inputs(j)) for j, case in enumerate(chunk.cases)]


# ------------------------------------------------------------------ this machine's cores ----
def limit_blas() -> None:
    """BLAS on one thread in this process, as every case runs: more threads are slower here,
    and the thread count changes the last bits of a run."""
    threadpool_limits(limits=1)


def _worker_main(conn: Connection, job: Job) -> None:
    """A persistent worker: warm up, then run the chunks it is sent, a row per case."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    limit_blas()
    base = base_of(job)
    try:  # one step: loads the compiled core and designs the base's nominal (cached_design)
        simulate(override(base, run={"t_end_s": base.run.dt_s}))
    except Exception:  # the cases will say it: each is an 'error' row
        pass
    conn.send("ready")
    while True:
        try:
            chunk = conn.recv()
        except EOFError:  # the parent is gone
            return
        if chunk is None:
            return
        for j, case in enumerate(chunk.cases):
            conn.send(run_case(job, base, case, chunk.inputs(j)))


@dataclass
class _Task:
    """A chunk and the rows that have come back for it, in case order."""

    chunk: Chunk
    rows: list[dict[str, Any]] = field(default_factory=list)

    def rest(self) -> Chunk:
        n = len(self.rows)
        return Chunk(self.chunk.cases[n:], {k: v[n:] for k, v in self.chunk.values.items()})

    @property
    def current(self) -> int:
        return self.chunk.cases[len(self.rows)]

    @property
    def complete(self) -> bool:
        return len(self.rows) == len(self.chunk.cases)


@dataclass
class _Slot:
    process: Any
    conn: Connection
    ready: bool = False
    task: _Task | None = None
    since: float = 0.0


def _start(ctx: Any, job: Job) -> _Slot:
    parent, child = ctx.Pipe()
    process = ctx.Process(target=_worker_main, args=(child, job), daemon=True)
    process.start()
    child.close()
    return _Slot(process, parent)


def _stop(slot: _Slot) -> None:
    if slot.process.is_alive():
        slot.process.kill()
    slot.process.join()
    slot.conn.close()


def run_local(job: Job, chunks: Iterator[Chunk], workers: int, done: Done) -> None:
    """Run ``chunks`` on ``workers`` persistent processes of this machine, calling ``done``
    for each finished chunk. A case that kills its worker is run again in a new one; if it
    kills that one too it is a row 'crashed'. A case past its time limit is stopped there
    (the worker is replaced) and is a row 'timeout'. Rows do not depend on ``workers``."""
    ctx = mp.get_context("spawn")
    queue: deque[_Task] = deque(_Task(c) for c in islice(chunks, 1))
    crashed_once: set[int] = set()
    slots = [_start(ctx, job) for _ in range(workers)] if queue else []

    def finish(slot: _Slot) -> None:
        task, slot.task = slot.task, None
        assert task is not None
        done(task.chunk, task.rows)

    def replace(i: int, task: _Task | None) -> None:
        _stop(slots[i])
        slots[i] = _start(ctx, job)
        if task is not None:
            queue.appendleft(task)

    try:
        while True:
            for slot in slots:
                if slot.ready and slot.task is None and queue:
                    slot.task, slot.since = queue.popleft(), time.monotonic()
                    slot.conn.send(slot.task.rest())
                    if not queue:  # one chunk waits ready: an empty queue means no more
                        queue.extend(_Task(c) for c in islice(chunks, 1))
            if not queue and all(s.task is None for s in slots):
                return
            wait([s.conn for s in slots] + [s.process.sentinel for s in slots], POLL_S)
            for i, slot in enumerate(slots):
                _receive(slot, finish)
                if not slot.process.is_alive():
                    _died(slot, job, crashed_once, finish)
                    replace(i, slot.task)
                elif slot.task and time.monotonic() - slot.since > job.time_limit_s + GRACE_S:
                    running = slot.task
                    running.rows.append(
                        row(
                            job,
                            running.current,
                            running.rest().inputs(0),
                            timeout(job),
                            time.monotonic() - slot.since,
                        )
                    )
                    left = None if running.complete else running
                    if left is None:
                        finish(slot)
                    replace(i, left)
    finally:
        for slot in slots:
            _stop(slot)


def _receive(slot: _Slot, finish: Callable[[_Slot], None]) -> None:
    try:
        while slot.conn.poll():
            message = slot.conn.recv()
            if message == "ready":
                slot.ready = True
                continue
            assert slot.task is not None  # a worker reports only on a task
            slot.task.rows.append(message)
            slot.since = time.monotonic()
            if slot.task.complete:
                finish(slot)
    except (EOFError, OSError):  # the worker died; the caller sees it
        pass


def _died(slot: _Slot, job: Job, crashed_once: set[int], finish: Callable[[_Slot], None]) -> None:
    """A worker is gone: the case it was running gets another try, or a 'crashed' row."""
    code = slot.process.exitcode
    if not slot.ready and (code is None or code >= 0):  # it ended by itself while starting
        raise CampaignError(
            f"a worker process could not start (exit code {code}); a script "
            "must call run_campaign under `if __name__ == '__main__':`"
        )
    task = slot.task
    if task is None:  # killed before it had work (even while starting): just replaced
        return
    case = task.current
    if case not in crashed_once:
        crashed_once.add(case)
        return
    reason = f"the worker process died twice in this case (exit code {code})"
    task.rows.append(row(job, case, task.rest().inputs(0), outcome_row(CRASHED, reason), None))
    if task.complete:
        finish(slot)


# ---------------------------------------------------------------------------------- dask ----
CONNECT_TIMEOUT_S = 30.0  # dask's own default


@contextmanager
def dask_client(address: str, workers: int) -> Iterator[Any]:
    """A client of the dask.distributed scheduler at ``address`` ("local": a cluster of
    ``workers`` processes on this machine, on loopback, dashboard off); a ``ConfigError`` of
    one line if there is none to reach there, so that a campaign checks it before it writes
    anything."""
    from distributed import Client, LocalCluster

    cluster = (
        LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        )
        if address == "local"
        else None
    )
    try:
        try:
            client = Client(cluster or address, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            why = " ".join(str(exc).split()) or type(exc).__name__
            raise ConfigError(
                f"--scheduler {address}: no dask scheduler to reach there ({why}); give "
                "tcp://HOST:PORT of a running `dask scheduler`, or 'local'"
            ) from None
        with client:
            yield client
    finally:
        if cluster is not None:
            cluster.close()


def run_dask(job: Job, chunks: Iterator[Chunk], client: Any, done: Done) -> int:
    """Run ``chunks`` on the dask.distributed cluster of ``client`` (``dask_client``), a few
    chunks in flight per worker thread. Returns the number of chunks lost to workers that died
    (dask retries a task a few times first); their cases stay unfinished for ``--resume``."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    shared = client.scatter(job, broadcast=True, hash=False)
    flying: dict[str, Chunk] = {}
    pending = as_completed()

    def submit() -> None:
        chunk = next(chunks, None)
        if chunk is not None:
            future = client.submit(run_chunk, shared, chunk, pure=False)
            flying[future.key] = chunk
            pending.add(future)

    for _ in range(max(4, 2 * sum(client.nthreads().values()))):
        submit()
    lost = 0
    for future in pending:
        chunk = flying.pop(future.key)
        try:
            rows = future.result()
        except KilledWorker:
            lost += 1
        else:
            done(chunk, rows)
        submit()
    return lost


def default_workers() -> int:
    """Every core this process may use."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1
