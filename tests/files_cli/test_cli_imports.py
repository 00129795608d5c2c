"""The command line starts light: ``rlv-takeoff --help`` and ``rlv-takeoff list`` import none of
the heavy modules (the compiled core, pandas, pyarrow, matplotlib, scipy, python-control,
dask); each command imports its own when it runs (cli/main.py loads its module then). The
modules a new process of the console script imports are tests/files_cli/test_startup.py's."""

import importlib
import json
import subprocess
import sys

import typer

from rlv_takeoff.cli import listing

HEAVY = (
    "numba",
    "rlv_takeoff.core.entry",
    "rlv_takeoff.core.sim.loop",
    "pandas",
    "pyarrow",
    "matplotlib",
    "scipy",
    "control",
    "dask",
)

PROBE = """
import json, sys
from typer.testing import CliRunner
from rlv_takeoff.cli.main import app
result = CliRunner().invoke(app, sys.argv[1:])
assert result.exit_code == 0, result.output
print(json.dumps(sorted(sys.modules)))
"""


def imported(*args: str) -> set[str]:
    """The modules loaded by a fresh Python that runs ``rlv-takeoff ARGS``."""
    done = subprocess.run(
        [sys.executable, "-c", PROBE, *args], capture_output=True, text=True, check=True
    )
    return set(json.loads(done.stdout.splitlines()[-1]))


def test_help_imports_no_heavy_module():
    assert not imported("--help") & set(HEAVY)


def test_list_imports_no_heavy_module():
    assert not imported("list") & set(HEAVY)


def test_a_command_imports_its_own_when_it_runs():
    # the probe sees what is imported: `list` loads the scenarios, the configuration's pydantic
    assert "pydantic" in imported("list") - imported("--help")


def test_the_listing_read_from_the_source_is_what_the_modules_define():
    # what `--help` lists without importing is each module's commands, named and helped alike
    listed = {name: (module, text) for name, (module, text) in listing.declared().items()}
    defined = {
        name: (module, command.help)
        for module in listing.groups()
        for name, command in typer.main.get_group(
            importlib.import_module(f"rlv_takeoff.cli.{module}").commands
        ).commands.items()
    }
    assert listed == defined and {"run", "field-length", "list", "campaign"} <= set(listed)
