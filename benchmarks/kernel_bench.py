"""The compiled takeoff against an earlier core, side by side: `python benchmarks/kernel_bench.py
[--baseline REV] [--runs N] [--rounds R] [--instructions]` (what `make bench` runs).

The baseline's source (git REV, default the start of issue 23) is exported once into
~/.cache/rlv_takeoff/bench/REV, where it keeps its own compiled core. Each round times the
compiled `nominal` run (`core.entry.run_packed`, logging every step, as `simulate()` flies it)
in a fresh process of each tree in turn, the median of N runs after a warm-up; the result is the
best round of each, and their ratio. With --instructions, valgrind's callgrind also counts the
instructions of one run of each tree: a count that does not move with the machine's load.
Writes benchmarks/kernel_results.json."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
BASELINE = "ffb414a"  # main when issue 23 (speed) was taken up
TIMED = """
import json, statistics, sys, time
from rlv_takeoff.config import load_scenario
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.design.nominal import design_nominal
from rlv_takeoff.design.pack import pack
sc, v = load_scenario("nominal")
packed = pack(sc, v, nominal=design_nominal(sc, v))
log = run_packed(packed)[0]
samples = []
for _ in range(int(sys.argv[1])):
    t0 = time.perf_counter()
    run_packed(packed)
    samples.append(time.perf_counter() - t0)
print(json.dumps({"median_s": statistics.median(samples), "min_s": min(samples),
                  "t_sim_s": float(log[-1, 0]), "X_last_m": float(log[-1, 1])}))
"""
COUNTED = """
import sys
from rlv_takeoff.config import load_scenario
from rlv_takeoff.core.entry import run_packed
from rlv_takeoff.design.nominal import design_nominal
from rlv_takeoff.design.pack import pack
sc, v = load_scenario("nominal")
packed = pack(sc, v, nominal=design_nominal(sc, v))
run_packed(packed)
print("ready", flush=True)
sys.stdin.readline()
run_packed(packed)
print("done", flush=True)
sys.stdin.readline()
"""


def baseline_tree(rev: str) -> Path:
    """The baseline's source tree, exported from git once (its compiled core is cached by its
    path, so it is compiled once too)."""
    cache = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    tree = cache / "rlv_takeoff" / "bench" / rev
    if not (tree / "src" / "rlv_takeoff").is_dir():
        tree.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile() as archive:
            subprocess.run(["git", "archive", rev, "src"], cwd=ROOT, stdout=archive, check=True)
            archive.seek(0)
            with tarfile.open(fileobj=archive) as tar:
                tar.extractall(tree, filter="data")
    return tree


def _env(tree: Path) -> dict[str, str]:
    return dict(os.environ, PYTHONPATH=str(tree / "src"), OPENBLAS_NUM_THREADS="1")


def timed(tree: Path, runs: int) -> dict[str, float]:
    """The compiled nominal run of ``tree`` in a fresh process (compiled first if need be)."""
    done = subprocess.run(
        [sys.executable, "-c", TIMED, str(runs)],
        env=_env(tree),
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(done.stdout.splitlines()[-1])


def instructions(tree: Path) -> float:
    """Instructions of one compiled nominal run of ``tree`` (callgrind, switched on for it
    alone)."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        command = ["valgrind", "--tool=callgrind", "--instr-atstart=no"]
        child = subprocess.Popen(
            [*command, f"--callgrind-out-file={out}", sys.executable, "-c", COUNTED],
            env=_env(tree),
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        assert child.stdin is not None and child.stdout is not None
        assert child.stdout.readline().strip() == "ready"
        switch = ["callgrind_control", "-i"]
        subprocess.run([*switch, "on", str(child.pid)], check=True, capture_output=True)
        child.stdin.write("go\n")
        child.stdin.flush()
        assert child.stdout.readline().strip() == "done"
        subprocess.run([*switch, "off", str(child.pid)], check=True, capture_output=True)
        child.stdin.write("end\n")
        child.stdin.flush()
        child.wait()
        totals = [line for line in out.read_text().splitlines() if line.startswith("summary:")]
        return float(totals[-1].split()[1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE)
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--instructions", action="store_true")
    args = parser.parse_args()
    trees = {"baseline": baseline_tree(args.baseline), "current": ROOT}
    rounds: dict[str, list[dict[str, float]]] = {name: [] for name in trees}
    for _ in range(args.rounds):  # alternated, so that a busy spell hits both
        for name, tree in trees.items():
            rounds[name].append(timed(tree, args.runs))
            print(name, rounds[name][-1], flush=True)
    best = {name: min(r["median_s"] for r in results) for name, results in rounds.items()}
    result: dict[str, Any] = {
        "baseline": args.baseline,
        "runs": args.runs,
        "rounds": rounds,
        "best_median_s": best,
        "speed_up": best["baseline"] / best["current"],
        "same_run": len({r["X_last_m"] for results in rounds.values() for r in results}) == 1,
    }
    if args.instructions:
        counts = {name: instructions(tree) for name, tree in trees.items()}
        result["instructions"] = counts
        result["instruction_ratio"] = counts["baseline"] / counts["current"]
    (HERE / "kernel_results.json").write_text(json.dumps(result, indent=1) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k != "rounds"}, indent=1))


if __name__ == "__main__":
    main()
