"""Results folders: timeseries.parquet (and .csv on request), events.json, metrics.json,
config.json, manifest.json and, for the closed loop, nominal.parquet (and .csv). A folder is
built in a hidden staging sibling and swapped into place at the end, so a failed or interrupted
write leaves the previous folder whole. Its manifest lists every file written, so that only a
free path, an empty folder or a folder of this tool that holds nothing else is ever replaced.
``load_results`` reads one back."""

from __future__ import annotations

import json
import os
import re
import secrets
import shutil
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from fnmatch import fnmatchcase
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd

from rlv_takeoff import __version__
from rlv_takeoff.core import layout as lay

if TYPE_CHECKING:
    from rlv_takeoff.design.trajectory import Nominal
    from rlv_takeoff.simulation.flight import Result

TOOL = "rlv-takeoff"
MANIFEST = "manifest.json"
# what `plot` adds to a run or a reproduce folder, beside the files its manifest lists
PLOT_FILES = {"run": ("overview.png",), "reproduce": ("report.html", "figures/*.png")}
# what a campaign folder (campaign/store.py) holds: its files, and run folders of kept cases
CAMPAIGN_FILES, CAMPAIGN_RUNS = ("campaign.toml", "report.html", "runs/part-*.parquet"), "cases/*"
# the file that marks a staging folder (``.NAME.staging-XXXXXXXX``) as this tool's and names
# the process filling it, so that a later write can remove it once that process is gone
OWNER = ".rlv-takeoff-staging.json"
_STAGING = re.compile(r"\..+\.staging-[0-9a-f]{8}")
# byte-stream split + zstd: float columns at about 60 % of snappy's size, still exact
_PARQUET = {"compression": "zstd", "use_dictionary": False, "use_byte_stream_split": True}


class ResultsError(ValueError):
    """A folder that is not a readable results folder; the message is one line."""


class OutputPathError(ValueError):
    """An output path that must not be written or replaced; the message is one line."""


@dataclass(frozen=True)
class RunResults:
    """A results folder read back: the time series, events, metrics, configuration, and the
    nominal trajectory of a closed-loop run (else None)."""

    timeseries: pd.DataFrame
    events: list[dict[str, Any]]
    metrics: dict[str, Any]
    config: dict[str, Any]
    nominal: pd.DataFrame | None


def read_manifest(folder: Path) -> dict[str, Any] | None:
    """The manifest of a folder this tool wrote, else None."""
    try:
        data = json.loads((folder / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("tool") == TOOL else None


def _staged(manifest: dict[str, Any] | None) -> bool:
    """Whether a folder of this manifest was written by ``staged``: it lists its files (a
    campaign folder, which grows in place, lists none)."""
    return manifest is not None and isinstance(manifest.get("files"), list)


def _accounted(manifest: dict[str, Any]) -> tuple[list[str], list[str]]:
    """(patterns of the files, run subfolders) that a folder of this tool holds: what its
    manifest lists (a campaign folder: its files and kept cases), and what `plot` adds."""
    kind = str(manifest.get("kind"))
    if not _staged(manifest):
        return [MANIFEST, *CAMPAIGN_FILES], [CAMPAIGN_RUNS]
    files, runs = manifest["files"], manifest.get("runs", [])
    return [MANIFEST, *files, *PLOT_FILES.get(kind, ())], [str(r) for r in runs]


def _unaccounted(folder: Path, manifest: dict[str, Any]) -> list[str]:
    """What ``folder``, a folder of this tool with ``manifest``, holds that the tool did not
    write: paths relative to it, a folder with nothing of the tool's in it as "name/"."""
    patterns, runs = _accounted(manifest)
    found: list[str] = []

    def walk(here: Path, rel: str) -> None:
        for entry in sorted(here.iterdir()):
            name = rel + entry.name
            if entry.is_symlink() or not (entry.is_dir() or entry.is_file()):
                found.append(name)
            elif entry.is_file():
                if not any(fnmatchcase(name, p) for p in patterns):
                    found.append(name)
            elif any(fnmatchcase(name, r) for r in runs) and (sub := read_manifest(entry)):
                found.extend(f"{name}/{p}" for p in _unaccounted(entry, sub))
            elif any(p.startswith(f"{name}/") for p in (*patterns, *runs)):
                walk(entry, f"{name}/")
            else:
                found.append(f"{name}/")

    walk(folder, "")
    return found


def _listing(names: list[str]) -> str:
    return ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")


def unwritable(path: Path | str) -> str | None:
    """Why nothing can be made at ``path``, else None: the nearest existing folder above it is
    a file, or no folder can be made there (one is made and removed to find out, as
    permissions alone do not tell: root may write anywhere, but not in /proc)."""
    parent = Path(path).absolute().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        return f"{parent} is a file, not a folder"
    try:
        _sibling(parent / Path(path).name, "probe").rmdir()
    except OSError as exc:
        return f"cannot write in {parent} ({exc.strerror})"
    return None


def _refusal(out: Path, kind: str, force: bool) -> str | None:
    why = unwritable(out)
    if why is not None:
        return why
    if out.is_symlink():
        return "is a symbolic link; choose another output folder"
    if not out.exists():
        return None
    if not out.is_dir():
        return "is a file, not a folder; choose another output folder"
    here, target = Path.cwd().resolve(), out.resolve()
    if target == here or target in here.parents:
        return "contains the current folder; choose another output folder"
    entries = sorted(p.name for p in out.iterdir())
    if not entries:
        return None
    manifest = read_manifest(out)
    if manifest is None:
        return (
            f"not a results folder of rlv-takeoff (it holds {_listing(entries)}); "
            "choose another output folder"
        )
    found = manifest.get("kind")
    if not _staged(manifest):
        return f"a {found} folder of rlv-takeoff; choose another --out"
    foreign = _unaccounted(out, manifest)
    if foreign:
        return f"holds files rlv-takeoff did not write ({_listing(foreign)}); choose another --out"
    if not force and found != kind:
        return f"a {found} folder of rlv-takeoff, not a {kind} folder; use --force to replace it"
    return None


def check_output(out: Path | str, *, kind: str = "run", force: bool = False) -> None:
    """Raise OutputPathError unless ``out`` may be written as a ``kind`` folder (``run``,
    ``reproduce`` or a study's, ``studies.kinds()``): it does not exist, or is an empty folder
    or a folder that ``staged`` wrote and that holds nothing else (one of another kind only
    with ``force``); a folder can be made in its parent, and it holds no current folder."""
    try:
        why = _refusal(Path(out), kind, force)
    except OSError as exc:
        why = f"cannot look into it: {exc.strerror}"
    if why is not None:
        raise OutputPathError(f"{out}: {why}")


def _sibling(out: Path, tag: str) -> Path:
    path = out.parent / f".{out.name}.{tag}-{secrets.token_hex(4)}"
    path.mkdir()  # the mode of a plain mkdir under the umask
    return path


def _owner() -> dict[str, Any]:
    return {"tool": TOOL, "host": socket.gethostname(), "pid": os.getpid()}


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (OSError, OverflowError):  # another user's process, say: keep what is not known gone
        return True
    return True


def _abandoned(stage: Path) -> bool:
    """Whether ``stage`` is a staging folder of this tool's whose process, on this machine,
    is gone: named as ``staged`` names them, holding its mark."""
    if not _STAGING.fullmatch(stage.name) or stage.is_symlink() or not stage.is_dir():
        return False
    try:
        owner = json.loads((stage / OWNER).read_text())
    except (OSError, ValueError):
        return False
    if not isinstance(owner, dict) or not isinstance(pid := owner.get("pid"), int):
        return False
    here = _owner()
    return (
        owner.get("tool") == here["tool"] and owner.get("host") == here["host"] and not _alive(pid)
    )


def remove_abandoned_stages(parent: Path) -> list[Path]:
    """Remove the staging folders in ``parent`` left by a process that was killed while it
    wrote (``kill -9``, a power cut) and return them; nothing else is touched."""
    removed = [stage for stage in sorted(parent.glob(".*.staging-*")) if _abandoned(stage)]
    for stage in removed:
        shutil.rmtree(stage, ignore_errors=True)
    return removed


def _swap(stage: Path, out: Path) -> None:
    if not out.exists():
        stage.rename(out)
        return
    old = _sibling(out, "old")
    os.replace(out, old)
    try:
        os.replace(stage, out)
    except BaseException:
        os.replace(old, out)
        raise
    shutil.rmtree(old)


def _inventory(stage: Path) -> dict[str, list[str]]:
    """What the manifest lists: every file written, relative to ``stage``, but those in the
    subfolders that carry their own manifest (run folders), which are listed as ``runs``."""
    files, runs = [], []
    for here, folders, names in os.walk(stage):
        rel = Path(here).relative_to(stage)
        if rel.parts and MANIFEST in names:
            runs.append(rel.as_posix())
            folders.clear()
            continue
        files += [(rel / name).as_posix() for name in names]
    return {"files": sorted(files), "runs": sorted(runs)}


@contextmanager
def staged(out: Path | str, kind: str, *, force: bool = False) -> Iterator[Path]:
    """A new hidden folder beside ``out`` to fill; when the block ends it gets the manifest
    (``kind``: that of the command writing it, and the list of what the block wrote) and
    takes the place of ``out``, which is checked before and again at the swap
    (``check_output``). If the block raises or is interrupted, the staging folder is removed
    and ``out`` is left as it was; if the process is killed, the next ``staged`` in the same
    folder removes it."""
    out = Path(out)
    check_output(out, kind=kind, force=force)
    out.parent.mkdir(parents=True, exist_ok=True)
    remove_abandoned_stages(out.parent)
    stage = _sibling(out, "staging")
    try:
        (stage / OWNER).write_text(json.dumps(_owner()) + "\n")
        yield stage
        (stage / OWNER).unlink()  # not part of the results
        manifest = {
            "tool": TOOL,
            "kind": kind,
            "version": __version__,
            "written_utc": datetime.now(UTC).isoformat(timespec="seconds"),
            **_inventory(stage),
        }
        (stage / MANIFEST).write_text(json.dumps(manifest, indent=2) + "\n")
        check_output(out, kind=kind, force=force)
        _swap(stage, out)
    finally:
        shutil.rmtree(stage, ignore_errors=True)  # already gone after the swap


def nominal_frame(nominal: Nominal) -> pd.DataFrame:
    """The nominal trajectory as a table with units in the column names."""
    data = {"t_s": nominal.t}
    for name, column in zip(lay.Nom, lay.NOMINAL_LOG_COLUMNS, strict=True):
        data[column.name] = nominal.table[name] * lay.LOG_SCALE[column]
    return pd.DataFrame(data)


def _write_table(frame: pd.DataFrame, path: Path, csv: bool) -> None:
    frame.to_parquet(path.with_suffix(".parquet"), index=False, **_PARQUET)
    if csv:
        frame.to_csv(path.with_suffix(".csv"), index=False, float_format="%.10g")


def write_results(
    result: Result, out: Path | str, *, force: bool = False, csv: bool = True
) -> Path:
    """Write ``result`` as the results folder ``out``, with CSV copies of the tables if
    ``csv``; an existing ``out`` is replaced only as ``check_output`` allows (else
    OutputPathError, nothing touched)."""
    out = Path(out)
    with staged(out, "run", force=force) as tmp:
        data = np.asarray(result.data).reshape(-1, len(result.columns))  # zero rows are fine
        _write_table(pd.DataFrame(data, columns=list(result.columns)), tmp / "timeseries", csv)
        if result.nominal is not None:
            _write_table(nominal_frame(result.nominal), tmp / "nominal", csv)
        (tmp / "events.json").write_text(json.dumps(result.events, indent=2) + "\n")
        (tmp / "metrics.json").write_text(json.dumps(result.metrics, indent=2) + "\n")
        config = {
            "scenario": result.scenario.model_dump(mode="json"),
            "vehicle": result.vehicle.model_dump(mode="json"),
        }
        (tmp / "config.json").write_text(json.dumps(config, indent=2) + "\n")
    return out


def _read_nominal(folder: Path) -> pd.DataFrame | None:
    path = folder / "nominal.parquet"
    return pd.read_parquet(path) if path.is_file() else None


def write_atomic(path: Path, text: str) -> None:
    """``text`` into ``path`` whole or not at all: written beside it, then swapped in; an
    ``OSError`` leaves nothing of the attempt."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    except OSError:
        tmp.unlink(missing_ok=True)
        raise


def load_results(folder: Path | str) -> RunResults:
    """Read a results folder written by ``write_results`` (``rlv-takeoff run``)."""
    folder = Path(folder)
    needed = ("timeseries.parquet", "events.json", "metrics.json", "config.json")
    missing = [n for n in needed if not (folder / n).is_file()]
    if missing:
        raise ResultsError(f"{folder}: not a results folder (missing {', '.join(missing)})")
    try:
        return RunResults(
            timeseries=pd.read_parquet(folder / "timeseries.parquet"),
            events=json.loads((folder / "events.json").read_text()),
            metrics=json.loads((folder / "metrics.json").read_text()),
            config=json.loads((folder / "config.json").read_text()),
            nominal=_read_nominal(folder),
        )
    except (OSError, ValueError) as exc:
        raise ResultsError(f"{folder}: cannot read the results: {exc}") from None
