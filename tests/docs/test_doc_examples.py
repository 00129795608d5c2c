"""Every example in README.md and docs/ does what the text around it says.

Fenced blocks carry a language: ``sh`` blocks are run line by line in a shell (a trailing
``# exit N`` states the exit code the text promises, 0 if none), ``python`` blocks are executed
(their ``assert`` lines are the stated outcome), ``toml`` blocks must be valid scenario files,
``text`` blocks are output and not run. The blocks of one file share a fresh working folder and
run in order, so a later block can use what an earlier one wrote. Not run here: ``make`` lines
(the set-up commands, which CI itself runs), ``rlv-takeoff bench`` (minutes;
``test_run_safety.py`` runs the benchmark with fewer repeats) and the scripts of
``benchmarks/`` (minutes, from a checkout; ``test_performance_doc.py`` runs the doc's own).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from rlv_takeoff.config import load_scenario

pytestmark = pytest.mark.compiled  # the examples fly

ROOT = Path(__file__).parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
EXIT = re.compile(r"#\s*exit (\d+)")
NOT_RUN = ("make ", "rlv-takeoff bench", "python benchmarks/")
LANGUAGES = ("sh", "python", "toml", "text")


def blocks(path: Path) -> list[tuple[str, str]]:
    return [(m.group(1), m.group(2)) for m in FENCE.finditer(path.read_text())]


def commands(code: str) -> list[tuple[str, int]]:
    """(command, expected exit code) of each line of a shell block that is run."""
    out = []
    for line in code.splitlines():
        line = line.strip()
        if not line or line.startswith("#") or line.startswith(NOT_RUN):
            continue
        expected = EXIT.search(line)
        out.append((line, int(expected.group(1)) if expected else 0))
    return out


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_every_block_says_what_it_is(path):
    for language, code in blocks(path):
        assert language in LANGUAGES, f"{path.name}: untagged or unknown block:\n{code}"


@pytest.mark.slow
@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_examples_do_what_the_text_says(path, tmp_path):
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    for language, code in blocks(path):
        if language == "sh":
            for command, expected in commands(code):
                done = subprocess.run(
                    command, shell=True, cwd=tmp_path, env=env, capture_output=True, text=True
                )
                assert done.returncode == expected, (
                    f"{path.name}: `{command}` exited {done.returncode}, the text says "
                    f"{expected}\n{done.stdout}\n{done.stderr}"
                )
                if expected == 0:
                    assert "Traceback" not in done.stderr, done.stderr
        elif language == "python":
            cwd = Path.cwd()
            os.chdir(tmp_path)
            try:
                exec(compile(code, f"{path.name} example", "exec"), {})
            finally:
                os.chdir(cwd)
        elif language == "toml":
            scenario = tmp_path / "example.toml"
            scenario.write_text(code)
            load_scenario(scenario)  # a ConfigError fails the test with its message
