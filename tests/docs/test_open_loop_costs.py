"""docs/open-loop.md's table of measured costs is the one `make bench` writes from its results
(benchmarks/open_loop_bench.py, benchmarks/open_loop_results.json)."""

import importlib.util
import json
from pathlib import Path

ROOT = Path(__file__).parents[2]


def _bench():
    path = ROOT / "benchmarks" / "open_loop_bench.py"
    spec = importlib.util.spec_from_file_location("open_loop_bench", path)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_costs_table_is_the_benchmarks():
    bench = _bench()
    results = json.loads((ROOT / "benchmarks" / "open_loop_results.json").read_text())
    text = (ROOT / "docs" / "open-loop.md").read_text()
    block = text.split(bench.BEGIN)[1].split(bench.END)[0]
    assert block == bench.markdown(results), "run benchmarks/open_loop_bench.py again"


def test_the_table_is_written_between_its_marks(tmp_path):
    bench = _bench()
    results = json.loads((ROOT / "benchmarks" / "open_loop_results.json").read_text())
    doc = tmp_path / "doc.md"
    doc.write_text(f"before\n{bench.BEGIN}old{bench.END}\nafter\n")
    bench.write_doc(results, doc)
    assert doc.read_text() == f"before\n{bench.BEGIN}{bench.markdown(results)}{bench.END}\nafter\n"
