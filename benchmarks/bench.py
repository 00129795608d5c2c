"""Speed benchmark: `python benchmarks/bench.py [--runs N] [--no-cold]` (what `make bench`
runs). Prints one table and writes benchmarks/results.json; see docs/performance.md."""

import sys
from pathlib import Path

from rlv_takeoff.cli.main import app

if __name__ == "__main__":
    out = Path(__file__).parent / "results.json"
    app(["bench", "--out", str(out), *sys.argv[1:]])
