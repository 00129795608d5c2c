"""Every source file the README and the docs name exists where they say: a module as a path
below src/rlv_takeoff/ (``core/gnc/mpc.py``, a package as ``core/layout/``), a test by its name
or its path below the repository; a file a worked example adds, written "(new)" after it, in a
folder that is there."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[2]
PACKAGE = ROOT / "src" / "rlv_takeoff"
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PATH = re.compile(r"`((?:[\w.-]+/)*[\w.-]+\.py|(?:[\w-]+/)+)(?::[^`]*)?`(\*\*)?( \(new\))?")


def missing(text: str) -> list[str]:
    """The paths named in ``text`` that are not there."""
    tests = {p.name for p in (ROOT / "tests").rglob("test_*.py")}
    bad = []
    for path, _, new in PATH.findall(text):
        if new:  # a file a worked example adds: its folder is there
            where = ROOT if path.startswith(("tests/", "src/")) else PACKAGE
            found = (where / path).parent.is_dir()
        elif path.startswith(("tests/", "src/", "benchmarks/", "docs/", ".ci/")):
            found = (ROOT / path).exists()
        elif path.startswith("test_"):
            found = path in tests
        elif path.endswith("/"):  # a package; or a folder a run writes (``results/``, ``runs/``)
            found = not (PACKAGE / path.split("/")[0]).is_dir() or (PACKAGE / path).is_dir()
        else:
            found = (PACKAGE / path).exists()
        if not found:
            bad.append(path)
    return bad


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_the_files_a_doc_names_exist(doc):
    bad = missing(doc.read_text())
    assert not bad, f"{doc.name} names files that are not there: {', '.join(bad)}"


def test_a_moved_module_is_found():
    assert missing("`core/gnc/mpc.py`, `core/layout/`, `results/` and `test_golden.py`") == []
    assert missing("**`core/gnc/pd.py`** (new), `tests/control/test_pd.py` (new)") == []
    assert missing("`core/gone/pd.py` (new)") == ["core/gone/pd.py"]
    assert missing("see `core/mpc.py`, `kernel.py`, `core/gnc/gone/` and `test_gone.py`") == [
        "core/mpc.py",
        "kernel.py",
        "core/gnc/gone/",
        "test_gone.py",
    ]


def test_the_architecture_names_every_module():
    text = (ROOT / "docs" / "architecture.md").read_text()
    unnamed = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE)
        if len(rel.parts) == 1 or rel.name == "__init__.py":
            continue  # the top level; a package's own job is on its floor
        if f"`{rel.as_posix()}`" not in text and f"`{rel.parent.as_posix()}/`" not in text:
            unnamed.append(rel.as_posix())
    assert not unnamed, "docs/architecture.md does not say the job of: " + ", ".join(unnamed)
