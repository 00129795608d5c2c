"""Campaign benchmark: `python benchmarks/campaign_bench.py [--runs N] [--sizes 1000 4000]`.

Throughput of the built-in `paper-dispersion` campaign on 1 and 2 local workers beside a plain
sequential loop of `simulate()` over the same cases in this process; the dask path on a local
two-worker cluster against the local pool, on the same cases and on one-step cases (which
isolate the per-case overhead), the best of two runs each (the machine is shared); the peak
memory (parent and largest worker) of whole campaigns of two sizes, each in a fresh process.
Writes benchmarks/campaign_results.json."""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import tomli_w
from threadpoolctl import threadpool_limits

from rlv_takeoff.simulation.flight import simulate
from rlv_takeoff.studies.campaign import execute, load_spec, run_campaign
from rlv_takeoff.studies.campaign.sampling import case_inputs
from rlv_takeoff.studies.campaign.spec import Campaign, resolve

MEMORY = """import json, resource, sys
from rlv_takeoff.studies.campaign import run_campaign
run_campaign(sys.argv[1], sys.argv[2])
kib = {"parent": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
       "largest_worker": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss}
print(json.dumps({k: v / 1024 for k, v in kib.items()}))
"""


def campaign(runs: int, **scenario: Any) -> Campaign:
    spec = load_spec("paper-dispersion").spec
    tables = {**spec.scenario, **scenario}
    return resolve(
        spec.model_copy(
            update={
                "runs": runs,
                "scenario": tables,
                "keep": spec.keep.model_copy(update={"failures": 0, "worst": 0}),
            }
        )
    )


def sequential(c: Campaign, runs: int) -> float:
    """Runs per second of a plain loop over the same cases in this process."""
    base = c.base
    values = case_inputs(c, list(range(runs)))
    with threadpool_limits(limits=1):
        simulate(base)  # the design, once, as a campaign worker does
        t0 = time.perf_counter()
        for i in range(runs):
            simulate(
                execute.case_scenario(
                    base, c.spec.name, i, {k: v[i].item() for k, v in values.items()}
                )
            )
    return runs / (time.perf_counter() - t0)


def timed(c: Campaign, repeat: int = 2, **how: Any) -> dict[str, float]:
    """Runs per second of a whole campaign (start-up, report included) and of its steady
    part (first finished chunk to last), the best of ``repeat`` (the machine is shared)."""
    best: dict[str, float] = {}
    for _ in range(repeat):
        stamps: list[tuple[float, int]] = []

        def progress(done: int, total: int, failed: int, stamps: list = stamps) -> None:
            stamps.append((time.perf_counter(), done))

        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            run_campaign(c, Path(tmp) / "out", progress=progress, **how)
            wall = time.perf_counter() - t0
        (t_first, n_first), (t_last, n_last) = stamps[1], stamps[-1]
        steady = (n_last - n_first) / (t_last - t_first)
        if steady > best.get("steady_runs_per_s", 0.0):
            best = {"wall_s": wall, "runs_per_s": c.n_cases / wall, "steady_runs_per_s": steady}
    return best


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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=400, help="cases of the timed campaigns")
    parser.add_argument(
        "--sizes",
        type=int,
        nargs=2,
        default=[1000, 4000],
        help="two campaign sizes for the peak memory",
    )
    args = parser.parse_args()
    from distributed import LocalCluster

    c = campaign(args.runs)
    tiny = campaign(5 * args.runs, run={"t_end_s": 0.01})
    results: dict[str, Any] = {
        "campaign": "paper-dispersion",
        "runs": args.runs,
        "sequential_simulate_runs_per_s": sequential(c, args.runs // 4),
    }
    for workers in (1, 2):
        results[f"local_{workers}_workers"] = timed(c, workers=workers)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        results["dask_2_workers"] = timed(c, scheduler=address)
        results["dask_2_workers_one_step_cases"] = timed(tiny, scheduler=address)
    results["local_2_workers_one_step_cases"] = timed(tiny, workers=2)
    for name in ("", "_one_step_cases"):
        dask = results[f"dask_2_workers{name}"]["steady_runs_per_s"]
        local = results[f"local_2_workers{name}"]["steady_runs_per_s"]
        results[f"dask_overhead_ms_per_case{name}"] = 2e3 * (1 / dask - 1 / local)  # per worker
    results["peak_memory"] = [memory(campaign(n)) for n in args.sizes]
    results["this_process_peak_MiB"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out = Path(__file__).parent / "campaign_results.json"
    out.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
