"""What docs/architecture.md's "how to add" steps rely on: the tables of core/layout.py are
the one declaration, and everything derived from them agrees."""

import ast
import re
from pathlib import Path

import numpy as np

from rlv_takeoff.config import load_scenario
from rlv_takeoff.core import layout as lay
from rlv_takeoff.core.entry import NO_COMMANDS, flown, kernels, state_size
from rlv_takeoff.design.nominal import design_nominal
from rlv_takeoff.design.pack import pack

ROOT = Path(__file__).parents[2]
CORE = ROOT / "src" / "rlv_takeoff" / "core"


def test_the_columns_doc_is_the_generated_table():
    text = (ROOT / "docs" / "columns.md").read_text()
    block = re.search(r"<!-- generated from core/layout: Log -->\n(.*?)\n<!-- end", text, re.S)
    assert block and block.group(1) == lay.markdown_table(lay.Log), (
        "docs/columns.md is out of date: regenerate its table (see the file)"
    )


def test_every_parameter_is_packed():
    for name in ("nominal", "open-loop-takeoff", "nesc-case-2"):
        sc, vehicle = load_scenario(name)
        nominal = design_nominal(sc, vehicle) if sc.control.mode == "closed-loop" else None
        p = pack(sc, vehicle, nominal=nominal).p
        assert p.shape == (len(lay.Par),) and np.isfinite(p).all(), name


def test_the_recorder_writes_every_log_column():
    sc, vehicle = load_scenario("crosswind")
    packed = pack(sc, vehicle, nominal=design_nominal(sc, vehicle))
    packed.p[lay.Par.t_end] = 1.0
    start, advance = kernels()
    n_m, n_k = state_size(packed.p)
    m, k = np.empty(n_m), np.empty(n_k, np.int64)
    log = np.full((200, lay.N_L), np.nan)
    events = np.full((8, lay.N_EV_COL), np.nan)
    args = (packed.p, packed.tab, m, k, log, events, *flown(packed.p), NO_COMMANDS)
    start(packed.x0, packed.d0, *args)
    advance(m, k, packed.p, packed.tab, log, events, *flown(packed.p), NO_COMMANDS, 10**6)
    n_log = k[lay.Run.n_log]
    unwritten = [c.name for c in lay.Log if np.isnan(log[:n_log, c]).any()]
    assert n_log > 50 and not unwritten, unwritten


def test_no_core_file_imports_more_than_20_names_from_the_layout():
    for path in CORE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and (node.module or "").endswith("layout"):
                assert len(node.names) <= 20, (path.name, len(node.names))


def test_log_units_and_scales_agree():
    for column, scale in zip(lay.Log, lay.LOG_SCALE, strict=True):
        assert column.name.endswith(("_deg", "_deg_s")) == (scale != 1.0), column.name
        assert lay.LOG_COLUMNS[column] == (column.name, scale)
