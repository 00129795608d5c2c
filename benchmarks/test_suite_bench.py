"""The test suite's wall time, as a developer meets it: `python benchmarks/test_suite_bench.py
[--jobs N]` (about 15 minutes; on a quiet machine: the number is the machine's as much as ours).

In a fresh clone of this repository's HEAD in a temporary folder (its own .venv, installed
first and not timed, and its own compilation cache, empty), it times `make test` (the checks,
then the whole suite: the first worker to fly compiles the core) and then `make test-fast` (the
cache now warm), each the whole command, with pytest's part from pytest's own summary line.
Then `make clean` removes the clone's compiled core. Writes benchmarks/test_suite_results.json
(docs/performance.md's table shows it, benchmarks/performance_doc.py):

    {"started", "ended": ISO times (UTC), "machine": machine_facts.facts() of the clone,
     "jobs": N, "install_s": s,
     "test" and "test_fast": {"command", "wall_s", "pytest_s", "passed", "failed", "skipped",
                              "returncode"}}"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from machine_facts import ROOT, facts, now

OUT = Path(__file__).resolve().parent / "test_suite_results.json"
# pytest's last line, e.g. "1022 passed, 3 skipped in 870.70s (0:14:30)", with -q or without
SUMMARY = re.compile(r"^=*\s*(?P<counts>\d+ \w+(?:, \d+ \w+)*) in (?P<s>[\d.]+)s\b", re.M)


def pytest_summary(output: str) -> dict[str, Any]:
    """pytest's time [s] and counts (passed, failed, skipped; 0 where not said) from the last
    summary line in ``output``; ValueError when there is none (pytest did not run)."""
    found = list(SUMMARY.finditer(output))
    if not found:
        raise ValueError("no pytest summary line")
    last = found[-1]
    counts = {word: int(n) for n, word in re.findall(r"(\d+) (\w+)", last["counts"])}
    return {"pytest_s": float(last["s"])} | {
        k: counts.get(k, 0) for k in ("passed", "failed", "skipped")
    }


def timed(command: list[str], clone: Path) -> tuple[float, subprocess.CompletedProcess[str]]:
    t0 = time.perf_counter()
    done = subprocess.run(command, cwd=clone, capture_output=True, text=True)
    return time.perf_counter() - t0, done


def make(target: str, clone: Path, jobs: int) -> dict[str, Any]:
    """``make target`` in ``clone``: the whole command's wall time and pytest's summary."""
    command = ["make", target, f"JOBS={jobs}"]
    wall, done = timed(command, clone)
    output = done.stdout + done.stderr
    if done.returncode:
        tail = "\n".join(output.splitlines()[-30:])
        print(f"{' '.join(command)}: exit status {done.returncode}\n{tail}", file=sys.stderr)
    try:
        summary = pytest_summary(output)
    except ValueError:
        sys.exit(f"error: {' '.join(command)} ran no tests (exit status {done.returncode})")
    return {"command": " ".join(command), "wall_s": wall, **summary, "returncode": done.returncode}


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2, help="pytest-xdist workers (make's JOBS)")
    args = parser.parse_args(argv)
    started = now()
    with tempfile.TemporaryDirectory(prefix="rlv-takeoff-suite-") as tmp:
        clone = Path(tmp) / "clone"
        subprocess.run(["git", "clone", "--quiet", str(ROOT), str(clone)], check=True)
        installed, done = timed(["make", ".venv/.installed", f"PY={sys.executable}"], clone)
        if done.returncode:
            sys.exit(f"error: the clone's install failed:\n{done.stdout}{done.stderr}")
        machine = facts(clone)
        try:
            results = {"test": make("test", clone, args.jobs)}
            results["test_fast"] = make("test-fast", clone, args.jobs)
        finally:
            subprocess.run(["make", "clean"], cwd=clone, capture_output=True)
    out = {"started": started, "ended": now(), "machine": machine, "jobs": args.jobs}
    OUT.write_text(json.dumps(out | {"install_s": installed} | results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main(sys.argv[1:])
