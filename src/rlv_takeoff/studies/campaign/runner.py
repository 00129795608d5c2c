"""Running a campaign into its folder, chunk by chunk (resumable), then flying the kept cases
again with their time series (the report, a view, is written by the caller's ``report``); and
re-running one case exactly."""

from __future__ import annotations

import multiprocessing as mp
import shutil
import tempfile
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from rlv_takeoff.config import ConfigError
from rlv_takeoff.core._jit import core_digest
from rlv_takeoff.files.results import write_results
from rlv_takeoff.simulation.flight import Result
from rlv_takeoff.studies.campaign import CASES, store
from rlv_takeoff.studies.campaign.cases import NOT_SIMULATED, Job, series
from rlv_takeoff.studies.campaign.effect import check_effect
from rlv_takeoff.studies.campaign.execute import (
    CampaignError,
    Chunk,
    KeepSeries,
    Kept,
    Told,
    dask_client,
    default_workers,
    limit_blas,
    run_dask,
    run_local,
)
from rlv_takeoff.studies.campaign.sampling import case_inputs
from rlv_takeoff.studies.campaign.spec import (
    Campaign,
    CampaignSpec,
    Choice,
    Seed,
    load_spec,
    resolve,
    spread,
    stored_campaign,
)
from rlv_takeoff.studies.progress import Progress, Tick, quiet

MAX_CHUNK = 100


def job_of(campaign: Campaign) -> Job:
    """What the workers of ``campaign`` need."""
    spec = campaign.spec
    return Job(campaign.scenario, spec.name, spec.seed, spec.time_limit_s, core_digest())


def input_types(campaign: Campaign) -> dict[str, pa.DataType]:
    """The column type of each varied key: that of its listed values (grid, choice), int64
    for a seed, else float64."""
    spec = campaign.spec
    listed = {
        **spec.grid,
        **{key: d.values for key, d in spec.dispersions.items() if isinstance(d, Choice)},
    }
    seeds = {key for key, d in spec.dispersions.items() if isinstance(d, Seed)}
    return {
        key: pa.array(listed[key]).type
        if key in listed
        else pa.int64()
        if key in seeds
        else pa.float64()
        for key in campaign.keys
    }


def chunks(campaign: Campaign, todo: list[tuple[int, int]], size: int) -> Iterator[Chunk]:
    """The unfinished ranges of cases in chunks of at most ``size``, sampled as they go out."""
    for first, last in todo:
        for start in range(first, last + 1, size):
            cases = np.arange(start, min(start + size, last + 1), dtype=np.int64)
            values = case_inputs(campaign, cases)
            yield Chunk(cases.tolist(), {k: v.tolist() for k, v in values.items()})


def unfinished(n_cases: int, done: list[tuple[int, int]]) -> list[tuple[int, int]]:
    """The ranges of cases 0..n_cases-1 that no shard holds."""
    todo, start = [], 0
    for first, last in done:
        if first > start:
            todo.append((start, first - 1))
        start = max(start, last + 1)
    return todo + ([(start, n_cases - 1)] if start < n_cases else [])


def run_campaign(
    spec: Campaign | CampaignSpec | str | Path,
    out: Path | str | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    chunk_size: int | None = None,
    progress: Progress | None = None,
    report: Callable[[Path, Progress], object] | None = None,
) -> pd.DataFrame:
    """Run a campaign (a built-in spec name, a TOML file or a spec) into the campaign folder
    ``out`` (a temporary one if None) and return its table, one row per case. ``workers``:
    processes of this machine (default: every core), or of the local dask cluster when
    ``scheduler`` is "local"; ``scheduler``: a dask.distributed address. With ``resume`` the
    finished chunks of ``out`` are kept and the rest is run (a campaign whose draws do not
    depend on its size may grow by more runs). ``report(out, progress)`` writes the folder's
    report at the end (the views give it: ``views.campaign.run_campaign``, the public one;
    none here). ``progress`` hears of the cases (``Tick("cases", done, total, failed)``),
    then of the steps after them ("kept cases", and the report's parts if it tells them).
    Everything is checked before anything is written, and a start that fails leaves nothing.
    Raises ``ConfigError`` or ``OutputPathError`` for a user mistake, ``CampaignError`` if
    chunks were lost."""
    campaign = _campaign(spec)
    check_effect(campaign.base, spread(campaign.spec), campaign.origin)
    with ExitStack() as stack:
        if out is None:
            out, resume = Path(stack.enter_context(tempfile.TemporaryDirectory())), False
            out /= "campaign"
        out = Path(out)
        document = campaign.document()
        store.check(out, document, resume=resume, grows=campaign.grows)
        workers = workers or default_workers()
        with ExitStack() as cluster:
            client = cluster.enter_context(dask_client(scheduler, workers)) if scheduler else None
            empty = out.is_dir()  # an empty folder given stays one if the start fails
            made = store.prepare(out, document, resume=resume, grows=campaign.grows)
            tell = progress or quiet
            kept = []  # whether the kept cases were flown by the warm workers

            def after(keep: KeepSeries) -> None:
                kept.append(keep_series(campaign, out, tell, keep))

            try:
                lost = _fly(campaign, out, workers, client, chunk_size, progress, after)
            except BaseException:
                if made:
                    store.discard(out, keep_folder=empty)
                raise
        if lost:
            raise CampaignError(
                f"{lost} chunk(s) lost to dask workers that died; run again with "
                "--resume to finish them"
            )
        if not kept:  # the dask path: in a fresh process here
            keep_series(campaign, out, tell)
        if report is not None:
            report(out, tell)
        return store.read_table(out)


def _fly(
    campaign: Campaign,
    out: Path,
    workers: int,
    client: Any,
    chunk_size: int | None,
    progress: Progress | None,
    after: Callable[[KeepSeries], None],
) -> int:
    """Fly the cases no shard of ``out`` holds, on this machine's ``workers`` (then ``after``
    on them: ``execute.run_local``) or the dask ``client``'s cluster; the number of chunks
    lost to dask workers that died."""
    todo = unfinished(campaign.n_cases, store.finished(out))
    size = chunk_size or max(1, min(MAX_CHUNK, -(-campaign.n_cases // (4 * workers))))
    table_schema = store.schema(input_types(campaign))
    count = _Counter(campaign.n_cases, _failed(out), progress)

    def done(chunk: Chunk, rows: list[dict[str, Any]]) -> None:
        store.write_shard(out, rows, table_schema)
        count.add(rows)

    count.show()
    work = chunks(campaign, todo, size)
    job = job_of(campaign)
    if client is not None:
        return run_dask(job, work, client, done)
    run_local(job, work, workers, done, after)
    return 0


class _Counter:
    """Cases done and failed so far, told to ``progress``."""

    def __init__(self, total: int, failed: tuple[int, int], progress: Progress | None) -> None:
        self.total, (self.done, self.failed), self.progress = total, failed, progress

    def add(self, rows: list[dict[str, Any]]) -> None:
        self.done += len(rows)
        self.failed += sum(1 for r in rows if not r.get("success"))
        self.show()

    def show(self) -> None:
        if self.progress is not None:
            self.progress(Tick(CASES, self.done, self.total, self.failed))


def _failed(out: Path) -> tuple[int, int]:
    """(cases done, failed) in the shards already written."""
    if not store.finished(out):
        return 0, 0
    success = pd.read_parquet(out / store.RUNS, columns=["success"])["success"]
    return len(success), int((~success.eq(True)).sum())  # None (no verdict) is no success


def _campaign(spec: Campaign | CampaignSpec | str | Path) -> Campaign:
    if isinstance(spec, Campaign):
        return spec
    if isinstance(spec, CampaignSpec):
        return resolve(spec)
    return load_spec(spec)


def fly_case(out: str, case: int) -> Result:
    """Case ``case`` of the campaign in ``out``, flown here with its whole time series."""
    campaign = stored_campaign(out)
    return series(job_of(campaign), case, _inputs(campaign, [case])[0])


def _inputs(campaign: Campaign, cases: list[int]) -> list[dict[str, Any]]:
    """The inputs of ``cases``, plain Python values (as a chunk carries them)."""
    values = {k: v.tolist() for k, v in case_inputs(campaign, np.array(cases)).items()}
    return [{k: v[j] for k, v in values.items()} for j in range(len(cases))]


def rerun_cases(out: Path | str, cases: list[int]) -> Iterator[tuple[int, Result]]:
    """Cases of the campaign in ``out`` flown again, with their whole time series, in a fresh
    process set up as a campaign worker (BLAS on one thread, its own design cache: both change
    the last bits of a run): the same inputs and code give the same metrics, bit for bit."""
    campaign = stored_campaign(out)
    for case in cases:
        if not 0 <= case < campaign.n_cases:
            raise ConfigError(f"--case {case}: the campaign has cases 0 to {campaign.n_cases - 1}")
    with ProcessPoolExecutor(1, mp_context=mp.get_context("spawn"), initializer=limit_blas) as pool:
        for case in cases:
            yield case, pool.submit(fly_case, str(out), case).result()


def rerun_case(out: Path | str, case: int) -> Result:
    """Case ``case`` of the campaign in ``out`` flown again (``rerun_cases``)."""
    return next(rerun_cases(out, [case]))[1]


def kept_cases(campaign: Campaign, table: pd.DataFrame) -> list[int]:
    """The cases ``[keep]`` asks the time series of: the first failures, the first cases, the
    worst by a metric; only cases that were simulated."""
    keep = campaign.spec.keep
    flown = table[~table["status"].isin(NOT_SIMULATED)]
    chosen = set(flown.loc[~flown["success"].eq(True), "case"].head(keep.failures))
    chosen |= set(flown.loc[flown["case"] < keep.first, "case"])
    ranked = flown.dropna(subset=[keep.by]).sort_values(
        [keep.by, "case"], ascending=[keep.order == "smallest", True]
    )
    chosen |= set(ranked["case"].head(keep.worst))
    return sorted(int(c) for c in chosen)


def keep_series(
    campaign: Campaign, out: Path, progress: Progress = quiet, keep: KeepSeries | None = None
) -> list[Path]:
    """Fly the kept cases again into OUT/cases/case-N/ (results folders, Parquet only) by
    ``keep`` (the campaign's warm workers, ``execute.run_local``; by default a fresh process,
    ``rerun_cases``), telling ``progress`` of each; a case already there is left as it is,
    and one that is kept no more (the campaign grew) is removed, so that the folder is that
    of a fresh campaign."""
    spec = campaign.spec.keep
    if not (spec.failures or spec.first or spec.worst):
        return []
    columns = ["case", "success", "status", spec.by]
    table = pd.read_parquet(out / store.RUNS, columns=columns).sort_values("case")
    cases = kept_cases(campaign, table)
    folders = {store.case_folder(out, case) for case in cases}
    for stale in sorted((out / store.CASES).glob("case-*")):
        if stale not in folders:
            shutil.rmtree(stale)
    missing = [case for case in cases if not store.case_folder(out, case).exists()]
    progress(Tick("kept cases", 0, len(missing)))
    if missing:
        written = iter(range(1, len(missing) + 1))

        def told(case: int) -> None:
            progress(Tick("kept cases", next(written), len(missing)))

        folders_of = [str(store.case_folder(out, case)) for case in missing]
        todo = list(zip(missing, _inputs(campaign, missing), folders_of, strict=True))
        (keep or _fresh(out))(todo, told)
    return [store.case_folder(out, case) for case in cases]


def _fresh(out: Path) -> KeepSeries:
    """Kept cases flown in a fresh process here (``rerun_cases``), written here."""

    def keep(todo: list[Kept], told: Told) -> None:
        flown = rerun_cases(out, [case for case, _, _ in todo])
        for (case, _, folder), (_, result) in zip(todo, flown, strict=True):
            write_results(result, folder, csv=False)
            told(case)

    return keep
