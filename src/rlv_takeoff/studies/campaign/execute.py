"""Running chunks of cases: one case is a row whatever happens to it (``cases``); chunks go to
persistent worker processes on this machine (warmed once: compiled core loaded, the base
designed and packed, BLAS on one thread) or to a dask.distributed cluster. The results come
back to the caller one finished chunk at a time."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
from collections import deque
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from itertools import islice
from multiprocessing.connection import Connection, wait
from typing import Any

from threadpoolctl import threadpool_limits

from rlv_takeoff.config import ConfigError, override
from rlv_takeoff.core._jit import core_digest
from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies.campaign.cases import (
    CRASHED,
    Job,
    case_row,
    metrics_base,
    outcome_row,
    packed_base,
    row,
    series,
    timeout,
)
from rlv_takeoff.studies.campaign.cases import job_scenario as job_scenario  # the envelope's

GRACE_S = 0.5  # a case still running this long past its limit is stopped by the parent
POLL_S = 0.2


class CampaignError(RuntimeError):
    """The campaign cannot go on (no worker starts, a cluster runs another core)."""


@dataclass(frozen=True)
class Chunk:
    """Consecutive cases and the value of every varied key for each (plain Python lists)."""

    cases: list[int]
    values: dict[str, list[Any]]

    def inputs(self, j: int) -> dict[str, Any]:
        return {key: column[j] for key, column in self.values.items()}


Done = Callable[[Chunk, list[dict[str, Any]]], None]
# a case flown again with its time series into a results folder: (case, inputs, folder)
Kept = tuple[int, dict[str, Any], str]
Told = Callable[[int], None]  # hears of each kept case written
KeepSeries = Callable[[list[Kept], Told], None]


def write_series(job: Job, kept: Kept) -> None:
    """Fly a kept case with its time series into its results folder (Parquet only)."""
    from rlv_takeoff.files.results import write_results  # pandas: a worker's after its cases

    case, inputs, folder = kept
    write_results(series(job, case, inputs), folder, csv=False)


def run_chunk(job: Job, chunk: Chunk) -> list[dict[str, Any]]:
    """The rows of a chunk, run here (the task of a dask worker)."""
    if core_digest() != job.core:
        raise CampaignError(
            f"a worker runs rlv-takeoff core {core_digest()}, the campaign "
            f"core {job.core}: install the same version on every worker"
        )
    with threadpool_limits(limits=1):
        return [case_row(job, case, chunk.inputs(j)) for j, case in enumerate(chunk.cases)]


# ------------------------------------------------------------------ this machine's cores ----
def limit_blas() -> None:
    """BLAS on one thread in this process, as every case runs: more threads are slower here,
    and the thread count changes the last bits of a run."""
    threadpool_limits(limits=1)


def _worker_main(conn: Connection, job: Job) -> None:
    """A persistent worker: warm up, then run the chunks it is sent, a row per case."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the parent's to handle
    limit_blas()
    try:  # loads the compiled core, designs and packs the base (else flies a step of it)
        if packed_base(job).prepared is None:
            base = metrics_base(job)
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
        if isinstance(chunk, tuple):  # a kept case: its error, if any, is the parent's
            try:
                write_series(job, chunk)
                conn.send(("kept", chunk[0], None))
            except Exception as exc:
                conn.send(("kept", chunk[0], exc))
            continue
        for j, case in enumerate(chunk.cases):
            conn.send(case_row(job, case, chunk.inputs(j)))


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
    kept: Kept | None = None  # the kept case it flies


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


def run_local(
    job: Job,
    chunks: Iterator[Chunk],
    workers: int,
    done: Done,
    after: Callable[[KeepSeries], None] | None = None,
) -> None:
    """Run ``chunks`` on ``workers`` persistent processes of this machine, calling ``done``
    for each finished chunk, then ``after`` with a ``KeepSeries`` that flies kept cases on the
    same warm processes, each writing its own folder. A case that kills its worker is run
    again in a new one; if it kills that one too it is a row 'crashed'. A case past its time
    limit is stopped there (the worker is replaced) and is a row 'timeout'. Rows do not depend
    on ``workers``."""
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

    def keep(kept: list[Kept], told: Told) -> None:
        if not slots:  # every chunk was done already (a resume)
            slots.extend(_start(ctx, job) for _ in range(min(workers, len(kept))))
        _keep(slots, deque(kept), told)

    try:
        while True:
            for slot in slots:
                if slot.ready and slot.task is None and queue:
                    slot.task, slot.since = queue.popleft(), time.monotonic()
                    slot.conn.send(slot.task.rest())
                    if not queue:  # one chunk waits ready: an empty queue means no more
                        queue.extend(_Task(c) for c in islice(chunks, 1))
            if not queue and all(s.task is None for s in slots):
                break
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
        if after is not None:
            after(keep)
    finally:
        for slot in slots:
            _stop(slot)


def _keep(slots: list[_Slot], todo: deque[Kept], told: Told) -> None:
    """Fly the kept cases ``todo`` on the ready ``slots``, telling ``told`` of each written;
    a worker that dies in one stops the campaign (its table is whole: ``--resume`` flies the
    kept cases again)."""
    while todo or any(s.kept is not None for s in slots):
        for slot in slots:
            if slot.ready and slot.kept is None and todo:
                slot.kept = todo.popleft()
                slot.conn.send(slot.kept)
        wait([s.conn for s in slots] + [s.process.sentinel for s in slots], POLL_S)
        for slot in slots:
            _receive(slot, lambda slot: None, told)
            if not slot.process.is_alive():
                what = f"case {slot.kept[0]} with its time series" if slot.kept else "its start"
                raise CampaignError(
                    f"a worker process died flying {what} (exit code {slot.process.exitcode})"
                )


def _receive(slot: _Slot, finish: Callable[[_Slot], None], told: Told | None = None) -> None:
    """Take what ``slot``'s worker has sent: its readiness, rows (``finish`` once its chunk
    is complete) or a kept case written (``told``); raises what writing a kept case raised."""
    error = None
    try:
        while slot.conn.poll() and error is None:
            message = slot.conn.recv()
            if message == "ready":
                slot.ready = True
            elif isinstance(message, tuple):  # a kept case written, or why not
                _, case, error = message
                slot.kept = None
                if error is None and told is not None:
                    told(case)
            else:
                assert slot.task is not None  # a worker reports only on a task
                slot.task.rows.append(message)
                slot.since = time.monotonic()
                if slot.task.complete:
                    finish(slot)
    except (EOFError, OSError):  # the worker died; the caller sees it
        pass
    if error is not None:
        raise error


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
