"""``rlv-takeoff bench``: the speed of the closed loop, side by side with JSBSim, as one table
(docs/performance.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from rlv_takeoff.cli.common import err, fail, group, out
from rlv_takeoff.core.entry import COMPILE_TIME

commands = group()
ORDER = 40  # its place in `rlv-takeoff --help`


@commands.command()
def bench(
    out_file: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            help="Also write the measurements as JSON to this file: a new one, or one "
            "that `bench` wrote before (`make bench`: benchmarks/results.json). Without it "
            "nothing is written.",
        ),
    ] = None,
    runs: Annotated[
        int,
        typer.Option(
            min=5, help="Timed runs of each case (after a warm-up); medians are reported."
        ),
    ] = 20,
    cold: Annotated[
        bool,
        typer.Option(
            "--cold/--no-cold",
            help=f"Also time a first compilation with an empty cache ({COMPILE_TIME}).",
        ),
    ] = True,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an --out file that `bench` did not write.")
    ] = False,
) -> None:
    """Measure the speed of the closed loop, side by side with JSBSim (install the `bench`
    extra for it), and print one table."""
    from rlv_takeoff.files.results import OutputPathError
    from rlv_takeoff.studies import benchmark

    if out_file is None and force:
        fail("--force replaces an --out file: give --out FILE.json")
    try:
        if out_file is not None:
            benchmark.check_output(out_file, force=force)
    except OutputPathError as exc:
        fail(str(exc))
    with err.status("benchmarking") as status:
        results = benchmark.run_benchmark(
            runs, cold=cold, progress=lambda tick: status.update(f"benchmarking: {tick.what}")
        )
    table = Table("measurement", "value", title=benchmark.TABLE_TITLE)
    for name, value in benchmark.table_rows(results):
        table.add_row(name, value)
    out.print(table)
    if out_file is None:
        return
    try:
        benchmark.write_json(results, out_file)
    except OSError as exc:
        fail(f"{out_file}: cannot write it: {exc.strerror}")
    out.print(f"measurements in {out_file}")
