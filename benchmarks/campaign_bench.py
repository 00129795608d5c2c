"""Campaign benchmark: `python benchmarks/campaign_bench.py [--runs 2000] [--workers 2] [--extras]`.

Side by side in one run, on the built-in `paper-dispersion` campaign:

- the whole campaign as `rlv-takeoff campaign run` runs it (the public `run_campaign` in a new
  process: its imports, the workers started, every case, the kept cases' time series, the
  report) on ``--workers`` processes, in takeoffs per second, with the time after the last case
  (kept cases, report) on its own;
- a sequential loop of `simulate()` over distinct cases of the same campaign in this process,
  half of it before the campaign and half after (the ratio of the two is the campaign's
  speed-up);
- one case's time split: the compiled kernel against the rest, for a case flown from the packed
  base (what a worker does) and for a case `simulate`d as a scenario of its own (what a worker
  did before, and still does for a key that changes the design).

``--extras`` adds the dask path on a local two-worker cluster against the local pool and the
peak memory of campaigns of two sizes (``--sizes``), each in a fresh process. The machine is
shared: every number is the best of ``--repeat`` runs. Writes
benchmarks/campaign_results.json."""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w
from threadpoolctl import threadpool_limits

from rlv_takeoff.config import validate_scenario
from rlv_takeoff.core._jit import core_digest
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.simulation.flight import prepare, result_of, simulate
from rlv_takeoff.studies.campaign import cases, load_spec
from rlv_takeoff.studies.campaign.runner import job_of
from rlv_takeoff.studies.campaign.sampling import case_inputs
from rlv_takeoff.studies.campaign.spec import Campaign, resolve

CAMPAIGN = "paper-dispersion"
WHOLE = """import json, sys, time
t0 = time.perf_counter()
from rlv_takeoff import run_campaign
stamps = []
def progress(tick):
    stamps.append((time.perf_counter() - t0, tick.what, tick.done, tick.total))
run_campaign(sys.argv[1], sys.argv[2], progress=progress, **json.loads(sys.argv[3]))
print(json.dumps({"wall_s": time.perf_counter() - t0, "stamps": stamps}))
"""
MEMORY = """import json, resource, sys
from rlv_takeoff.studies.campaign import run_campaign
run_campaign(sys.argv[1], sys.argv[2])
kib = {"parent": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
       "largest_worker": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss}
print(json.dumps({k: v / 1024 for k, v in kib.items()}))
"""


def campaign(runs: int, keep: bool = True, **scenario: Any) -> Campaign:
    """``CAMPAIGN`` with ``runs`` cases (its kept cases, or none), ``scenario`` laid over."""
    spec = load_spec(CAMPAIGN).spec
    update: dict[str, Any] = {"runs": runs, "scenario": {**spec.scenario, **scenario}}
    if not keep:
        update["keep"] = spec.keep.model_copy(update={"failures": 0, "worst": 0})
    return resolve(spec.model_copy(update=update))


def inputs(c: Campaign, n: int) -> list[dict[str, Any]]:
    """The inputs of the first ``n`` cases, as a chunk carries them."""
    values = {k: v.tolist() for k, v in case_inputs(c, np.arange(n)).items()}
    return [{k: v[i] for k, v in values.items()} for i in range(n)]


def best(repeat: int, measure: Callable[[], dict[str, float]], by: str) -> dict[str, float]:
    """The run of ``measure`` with the smallest ``by`` of ``repeat`` (the machine is shared)."""
    return min((measure() for _ in range(repeat)), key=lambda r: r[by])


def sequential(c: Campaign, n: int) -> dict[str, float]:
    """A plain loop of ``simulate`` over ``n`` distinct cases in this process."""
    base, todo = c.base, inputs(c, n)
    with threadpool_limits(limits=1):
        simulate(base)  # the design, once, as a campaign worker does
        t0 = time.perf_counter()
        for i, values in enumerate(todo):
            simulate(cases.case_scenario(base, c.spec.name, i, values))
        wall = time.perf_counter() - t0
    return {"wall_s": wall, "takeoffs_per_s": n / wall}


def split(c: Campaign, n: int) -> dict[str, Any]:
    """Milliseconds a case, over ``n`` distinct cases in this process: flown from the packed
    base (its arrays written, the kernel, its metrics; and the whole row) and ``simulate``d as
    its own scenario, logged at every step (validation, design-cache look-up and packing, the
    kernel, the result), each part timed on its own."""
    job, todo = job_of(c), inputs(c, n)
    base = cases.packed_base(job)
    assert base.prepared is not None, "the campaign's base must fly from its arrays"
    overrides = base.overrides(tuple(todo[0]))
    assert overrides is not None, "every key of the campaign is an array key"
    _, nominal, schedules = base.prepared
    full = cases.base_of(job)  # as the case's own scenario: logged at every step
    ms: dict[str, float] = dict.fromkeys(("arrays", "kernel", "metrics", "row"), 0.0)
    ms |= dict.fromkeys(("validate_design_pack", "simulate_kernel", "result"), 0.0)
    with threadpool_limits(limits=1):
        cases.case_row(job, 0, todo[0])  # the base packed, the kernel loaded
        for i, values in enumerate(todo):
            t0 = time.perf_counter()
            packed = overrides.arrays(values)
            t1 = time.perf_counter()
            flown = run_packed(packed)
            t2 = time.perf_counter()
            result_of(base.scenario, base.vehicle, packed, flown, nominal, schedules)
            t3 = time.perf_counter()
            cases.case_row(job, i, values)
            t4 = time.perf_counter()
            ms["arrays"] += t1 - t0
            ms["kernel"] += t2 - t1
            ms["metrics"] += t3 - t2
            ms["row"] += t4 - t3
        for i, values in enumerate(todo):  # simulate's steps, one by one
            t0 = time.perf_counter()
            scenario, vehicle = validate_scenario(cases.case_scenario(full, c.spec.name, i, values))
            packed, nominal, schedules = prepare(scenario, vehicle)
            t1 = time.perf_counter()
            flown = run_packed(packed)
            t2 = time.perf_counter()
            result_of(scenario, vehicle, packed, flown, nominal, schedules)
            t3 = time.perf_counter()
            ms["validate_design_pack"] += t1 - t0
            ms["simulate_kernel"] += t2 - t1
            ms["result"] += t3 - t2
    out = {k: 1e3 * v / n for k, v in ms.items()}
    return {
        "cases": n,
        "from_packed_base_ms": {
            "whole_row": out["row"],
            "kernel": out["kernel"],
            "arrays_written": out["arrays"],
            "metrics": out["metrics"],
            "shell": out["arrays"] + out["metrics"],
        },
        "own_scenario_simulate_ms": {
            "whole": out["validate_design_pack"] + out["simulate_kernel"] + out["result"],
            "kernel_logging_every_step": out["simulate_kernel"],
            "validation_design_lookup_packing": out["validate_design_pack"],
            "result": out["result"],
            "shell": out["validate_design_pack"] + out["result"],
        },
    }


def whole(c: Campaign, workers: int, **how: Any) -> dict[str, float]:
    """The whole campaign with its report, as the command runs it, in a new process (whose
    workers, spawned, import only what a worker needs: this one's imports would be theirs):
    takeoffs per second, the cases' part (start to the last case) and the part after them
    (kept cases, report)."""
    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / "spec.toml"
        spec.write_text(tomli_w.dumps(c.document()))
        options = json.dumps({"workers": workers, **how})
        done = subprocess.run(
            [sys.executable, "-c", WHOLE, str(spec), str(Path(tmp) / "out"), options],
            check=True,
            capture_output=True,
            text=True,
        )
    flown = json.loads(done.stdout)
    stamps, wall = flown["stamps"], flown["wall_s"]
    last = max(t for t, what, done, total in stamps if what == "cases" and done == total)
    first = min(t for t, what, done, _ in stamps if what == "cases" and done > 0)
    steps = {
        what: max(t for t, w, _, _ in stamps if w == what)
        - min(t for t, w, _, _ in stamps if w == what)
        for what in ("kept cases", "report")
    }
    return {
        "wall_s": wall,
        "takeoffs_per_s": c.n_cases / wall,
        "to_first_chunk_s": first,
        "cases_s": last,
        "after_last_case_s": wall - last,
        "kept_cases_s": steps["kept cases"],
        "report_s": steps["report"],
    }


def memory(c: Campaign) -> dict[str, float]:
    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / "spec.toml"
        spec.write_text(tomli_w.dumps(c.document()))
        t0 = time.perf_counter()
        done = subprocess.run(
            [sys.executable, "-c", MEMORY, str(spec), str(Path(tmp) / "o")],
            check=True,
            capture_output=True,
            text=True,
        )
        return {
            "cases": c.n_cases,
            "wall_s": time.perf_counter() - t0,
            **{f"{k}_MiB": v for k, v in json.loads(done.stdout).items()},
        }


def extras(runs: int, workers: int, sizes: list[int], repeat: int) -> dict[str, Any]:
    """The dask path against the local pool (whole campaigns, and one-step cases that isolate
    the per-case overhead) and the peak memory of campaigns of ``sizes``."""
    from distributed import LocalCluster

    c, tiny = campaign(runs, keep=False), campaign(5 * runs, keep=False, run={"t_end_s": 0.01})
    out: dict[str, Any] = {}
    cluster_of = {"threads_per_worker": 1, "processes": True, "host": "127.0.0.1"}
    with LocalCluster(n_workers=workers, dashboard_address=None, **cluster_of) as cluster:
        address = cluster.scheduler_address
        for name, which in (("", c), ("_one_step_cases", tiny)):
            dask = best(repeat, partial(whole, which, workers, scheduler=address), "cases_s")
            local = best(repeat, partial(whole, which, workers), "cases_s")
            out[f"dask{name}"], out[f"local{name}"] = dask, local
            per_case = (dask["cases_s"] - local["cases_s"]) / which.n_cases
            out[f"dask_overhead_ms_per_case{name}"] = 1e3 * workers * per_case
    out["peak_memory"] = [memory(campaign(n, keep=False)) for n in sizes]
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=2000, help="cases of the whole campaign")
    parser.add_argument("--workers", type=int, default=2, help="worker processes")
    parser.add_argument("--sequential", type=int, default=200, help="cases of the simulate loop")
    parser.add_argument("--split", type=int, default=40, help="cases of the per-case split")
    parser.add_argument("--repeat", type=int, default=1, help="runs of each, the best kept")
    parser.add_argument("--extras", action="store_true", help="the dask path and the memory")
    parser.add_argument("--sizes", type=int, nargs=2, default=[1000, 4000], help="memory sizes")
    args = parser.parse_args()
    c = campaign(args.runs)
    results: dict[str, Any] = {"campaign": CAMPAIGN, "runs": args.runs, "workers": args.workers}
    results["core"] = core_digest()
    # the loop half before the campaign and half after it: a shared machine's load moves
    loop = [sequential(c, args.sequential // 2)]
    results["whole_campaign"] = best(args.repeat, lambda: whole(c, args.workers), "wall_s")
    loop.append(sequential(c, args.sequential - args.sequential // 2))
    wall = sum(part["wall_s"] for part in loop)
    results["sequential_simulate"] = {"wall_s": wall, "takeoffs_per_s": args.sequential / wall}
    results["whole_over_sequential"] = (
        results["whole_campaign"]["takeoffs_per_s"]
        / results["sequential_simulate"]["takeoffs_per_s"]
    )
    results["per_case"] = split(c, args.split)
    if args.extras:
        results |= extras(400, args.workers, args.sizes, args.repeat)
    results["this_process_peak_MiB"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out = Path(__file__).parent / "campaign_results.json"
    out.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
