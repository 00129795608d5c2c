"""A campaign folder: manifest.json (tool, version, the core's hash, library versions),
campaign.toml (the resolved spec), runs/ (a Parquet dataset, one shard per finished chunk of
cases, each written under a hidden name and renamed), cases/ (results folders of the cases
kept with their time series) and report.html. Only a free path, an empty folder or a campaign
folder of this tool is ever written."""

from __future__ import annotations

import json
import os
import platform
import re
import secrets
import shutil
import tomllib
from collections.abc import Sequence
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import tomli_w

from rlv_takeoff import __version__
from rlv_takeoff.core._jit import core_digest
from rlv_takeoff.files.results import (
    MANIFEST,
    TOOL,
    OutputPathError,
    check_output,
    read_manifest,
    unwritable,
    write_atomic,
)
from rlv_takeoff.simulation.metrics import SCHEMA

KIND = "campaign"
SPEC_FILE = "campaign.toml"
RUNS = "runs"
CASES = "cases"
REPORT = "report.html"
LIBRARIES = ("numpy", "numba", "scipy", "pandas", "pyarrow", "pydantic")
METRIC_COLUMNS = tuple(SCHEMA)  # every metric a run may carry, as declared
TEXT_METRICS = tuple(name for name, m in SCHEMA.items() if m.type == "str")
# a metric's column type by its declared type
_ARROW = {"float": pa.float64(), "int": pa.int64(), "bool": pa.bool_(), "str": pa.string()}
_SHARD = re.compile(r"part-(\d+)-(\d+)\.parquet")


def manifest() -> dict[str, Any]:
    """What a campaign folder's results depend on: the package, its core and the libraries."""
    return {
        "tool": TOOL,
        "kind": KIND,
        "version": __version__,
        "core": core_digest(),
        "python": platform.python_version(),
        "libraries": {name: metadata.version(name) for name in LIBRARIES},
        "written_utc": datetime.now(UTC).isoformat(timespec="seconds"),
    }


def schema(inputs: dict[str, pa.DataType]) -> pa.Schema:
    """The table's columns: case, seed, the varied keys, every metric, wall_s."""
    metrics = [(name, _ARROW[m.type]) for name, m in SCHEMA.items()]
    return pa.schema(
        [
            ("case", pa.int64()),
            ("seed", pa.int64()),
            *inputs.items(),
            *metrics,
            ("wall_s", pa.float64()),
        ]
    )


def check(out: Path, document: dict[str, Any], *, resume: bool, grows: bool = False) -> bool:
    """Raise ``OutputPathError`` (one line) unless ``prepare`` may make ``out`` the folder of
    ``document``: a path where ``run`` could write (``results.check_output``), an empty
    folder, or with ``resume`` this campaign's folder, made by this core and version (with
    ``grows``, also one of the same campaign with fewer runs). Nothing is touched. Returns
    whether ``out`` holds a campaign already."""
    try:
        held = (
            sorted(p.name for p in out.iterdir()) if out.is_dir() and not out.is_symlink() else []
        )
        if held:
            why = unwritable(out / RUNS / "shard")  # the shards go there
            if why is not None:
                raise OutputPathError(f"{out}: {why}")
    except OSError as exc:
        raise OutputPathError(f"{out}: cannot look into it: {exc.strerror}") from None
    if not held:
        check_output(out)  # a free path or an empty folder: as for every other output
        return False
    _check_resumable(out, document, held, resume, grows)
    return True


def prepare(out: Path, document: dict[str, Any], *, resume: bool, grows: bool = False) -> bool:
    """Make ``out`` a campaign folder for ``document`` (campaign.toml), or accept it as
    ``check`` says; a campaign that grows gets its new campaign.toml. Anything else is an
    ``OutputPathError`` and nothing is touched. Returns whether it made the folder."""
    if check(out, document, resume=resume, grows=grows):
        for stale in (out / RUNS).glob(".part-*"):  # a shard whose writer was killed
            stale.unlink()
        if read_document(out) != _plain(document):  # more runs: check allowed only that
            write_atomic(out / SPEC_FILE, tomli_w.dumps(document))
        return False
    stage = out.parent / f".{out.name}.staging-{secrets.token_hex(4)}"
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        (stage / RUNS).mkdir(parents=True)
        (stage / SPEC_FILE).write_text(tomli_w.dumps(document))
        (stage / MANIFEST).write_text(json.dumps(manifest(), indent=2) + "\n")
        os.replace(stage, out)  # also over an empty folder
    except OSError as exc:
        raise OutputPathError(f"{out}: cannot write it: {exc.strerror}") from None
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return True


def discard(out: Path, *, keep_folder: bool = False) -> None:
    """Remove a campaign folder ``prepare`` made that holds no finished chunk (its start
    failed), so that the same command can be given again; anything else in it stays, and
    with ``keep_folder`` the folder itself (it was given empty)."""
    if finished(out):
        return
    for path in (*(out / RUNS).glob(".part-*"), out / SPEC_FILE, out / MANIFEST):
        path.unlink(missing_ok=True)
    for folder in (out / RUNS, *(() if keep_folder else (out,))):
        try:
            folder.rmdir()
        except OSError:  # not empty: something of someone else's
            return


def _plain(document: dict[str, Any]) -> dict[str, Any]:
    """``document`` as campaign.toml reads back."""
    return tomllib.loads(tomli_w.dumps(document))


def _differences(a: Any, b: Any, key: str = "") -> list[tuple[str, Any, Any]]:
    """The dotted keys at which the tables ``a`` and ``b`` differ, with the two values
    (None where a key is missing), in key order."""
    if not (isinstance(a, dict) and isinstance(b, dict)):
        return [] if a == b else [(key, a, b)]
    out = []
    for name in sorted(set(a) | set(b)):
        part = f'"{name}"' if "." in name else name
        out += _differences(a.get(name), b.get(name), f"{key}.{part}" if key else part)
    return out


def _check_resumable(
    out: Path, document: dict[str, Any], held: list[str], resume: bool, grows: bool
) -> None:
    found = read_manifest(out)
    if found is None or found.get("kind") != KIND:
        what = (
            f"a {found.get('kind')} folder of rlv-takeoff"
            if found
            else f"not a campaign folder of rlv-takeoff (it holds {', '.join(held[:3])}"
            f"{' ...' if len(held) > 3 else ''})"
        )
        raise OutputPathError(f"{out}: {what}; choose another --out")
    if not resume:
        raise OutputPathError(
            f"{out}: holds a campaign; add --resume to finish it, or choose another --out"
        )
    mine = manifest()
    for key in ("version", "core"):
        if found.get(key) != mine[key]:
            raise OutputPathError(
                f"{out}: made by rlv-takeoff {key} {found.get(key)}, this is "
                f"{mine[key]}: its cases would not be comparable; choose "
                "another --out"
            )
    differ = _differences(read_document(out), _plain(document))
    if not differ:
        return
    key, there, here = differ[0]
    if len(differ) == 1 and key == "runs" and isinstance(there, int) and isinstance(here, int):
        if grows and here > there:
            return
        why = (
            "a campaign grows, it never shrinks"
            if here < there
            else "this campaign's draws depend on its size (lhs or saltelli sampling, a grid)"
        )
        raise OutputPathError(
            f"{out}: holds this campaign with runs = {there}, not {here}: {why}; choose "
            "another --out"
        )
    more = f" and {len(differ) - 1} more key(s)" if len(differ) > 1 else ""
    raise OutputPathError(
        f"{out}: holds a different campaign: its {SPEC_FILE} has {key} = {_short(there)}, "
        f"this spec {_short(here)}{more}; choose another --out"
    )


def _short(value: Any) -> str:
    """A value for a one-line message: itself if short."""
    text = "nothing" if value is None else json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."


def read_document(out: Path | str) -> dict[str, Any]:
    """campaign.toml of a campaign folder."""
    out = Path(out)
    if read_manifest(out) is None or not (out / SPEC_FILE).is_file():
        raise OutputPathError(f"{out}: not a campaign folder of rlv-takeoff")
    return tomllib.loads((out / SPEC_FILE).read_text())


def finished(out: Path) -> list[tuple[int, int]]:
    """The (first, last) cases of every shard written, in order."""
    found = (_SHARD.fullmatch(p.name) for p in (out / RUNS).iterdir())
    return sorted((int(m[1]), int(m[2])) for m in found if m)


def shard_name(first: int, last: int) -> str:
    """The file name of the shard of cases ``first`` to ``last``."""
    return f"part-{first:08d}-{last:08d}.parquet"


def write_shard(out: Path, rows: Sequence[dict[str, Any]], table_schema: pa.Schema) -> Path:
    """One finished chunk (rows in case order) as runs/part-FIRST-LAST.parquet, atomically."""
    columns = {name: [row.get(name) for row in rows] for name in table_schema.names}
    table = pa.table(columns, schema=table_schema)
    path = out / RUNS / shard_name(rows[0]["case"], rows[-1]["case"])
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    pq.write_table(table, tmp, compression="zstd")
    os.replace(tmp, path)
    return path


def read_table(out: Path | str) -> pd.DataFrame:
    """Every finished case of the campaign folder ``out``, one row each, in case order."""
    out = Path(out)
    read_document(out)
    if not finished(out):
        return pd.DataFrame()
    return pd.read_parquet(out / RUNS).sort_values("case", ignore_index=True)


def case_folder(out: Path, case: int) -> Path:
    """Where the kept time series of ``case`` go."""
    return out / CASES / f"case-{case:08d}"
