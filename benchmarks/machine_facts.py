"""The machine, the software and the commit a benchmark ran on, for the JSON it writes
(benchmarks/performance_doc.py prints them above docs/performance.md's table)."""

from __future__ import annotations

import datetime
import os
import platform
import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent


def _cpu() -> str:
    """The processor's model name (Linux's /proc/cpuinfo; else what platform knows)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _memory_gib() -> float | None:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    except (ValueError, OSError, AttributeError):
        return None


def _version(package: str) -> str | None:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


def _git(*args: str, root: Path) -> str:
    return subprocess.run(
        ["git", *args], cwd=root, check=True, capture_output=True, text=True
    ).stdout.strip()


def now() -> str:
    """The time now, UTC, to the second (ISO 8601)."""
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")


def facts(root: Path = ROOT) -> dict[str, Any]:
    """The machine (processor, cores, memory, system, its load average now), the versions
    that weigh on the speed (Python, numba, numpy, JSBSim), and the commit of ``root`` with
    whether its source (src/) differs from it."""
    return {
        "cpu": _cpu(),
        "cores": os.cpu_count(),
        "memory_GiB": _memory_gib(),
        "system": platform.platform(terse=True),
        "load_average": list(os.getloadavg()),
        "python": platform.python_version(),
        "numba": _version("numba"),
        "numpy": _version("numpy"),
        "jsbsim": _version("jsbsim"),
        "commit": _git("rev-parse", "--short", "HEAD", root=root),
        "src_changed": bool(_git("status", "--porcelain", "--", "src", root=root)),
    }
