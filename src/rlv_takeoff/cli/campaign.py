"""``rlv-takeoff campaign``: run a campaign spec into a campaign folder (resumable), redraw its
report, fly one case again. A user mistake is one line on stderr and exit 2; Ctrl-C is one
line and exit 130, the finished chunks kept for ``--resume``. The campaign modules (scipy,
matplotlib), the configuration and the files (pandas) are imported by the commands, so that
other commands, and the help of these, start without them."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    ProgressColumn,
    Task,
    TaskID,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.text import Text

from rlv_takeoff.cli.common import err, fail, group
from rlv_takeoff.studies.campaign import CASES
from rlv_takeoff.studies.progress import Tick

campaign_app = typer.Typer(
    no_args_is_help=True,
    rich_markup_mode=None,
    help="Monte Carlo campaigns of dispersed takeoffs (docs/campaigns.md).",
)
commands = group()
ORDER = 50  # its place in `rlv-takeoff --help`
commands.add_typer(campaign_app, name="campaign")
out = Console(highlight=False, markup=False, soft_wrap=True)  # paths whole, never broken
OutArg = Annotated[Path, typer.Argument(help="A campaign folder written by `campaign run`.")]


class _Rate(ProgressColumn):
    """The cases' runs per second over this session, frozen once they are all done, and the
    failures; nothing for the steps after the cases."""

    def render(self, task: Task) -> Text:
        if "resumed" not in task.fields:
            return Text("")
        elapsed = task.finished_time if task.finished else task.elapsed
        done = task.completed - task.fields["resumed"]
        rate = done / elapsed if elapsed else 0.0
        return Text(f"{rate:6.1f} runs/s {task.fields['failed']} failed")


class _Bar:
    """The campaign's progress: a bar of its cases, then one per step after them (the kept
    cases, the report). Started by the first news, so that a mistake found before is one line
    alone."""

    def __init__(self) -> None:
        self.progress = Progress(
            TextColumn("{task.description:<10}"),
            BarColumn(bar_width=None),  # what the other columns leave
            MofNCompleteColumn(),
            _Rate(),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=err,
            transient=False,
        )
        self.tasks: dict[str, TaskID] = {}

    def __call__(self, tick: Tick) -> None:
        if tick.what == CASES:
            self.cases(tick.done, tick.total or 0, tick.failed)
        else:
            self.step(tick.what, tick.done, tick.total or 0)

    def cases(self, done: int, total: int, failed: int) -> None:
        if "campaign" not in self.tasks:
            self.progress.start()
            self.tasks["campaign"] = self.progress.add_task(
                "campaign", total=total, completed=done, resumed=done, failed=failed
            )
        self.progress.update(self.tasks["campaign"], completed=done, failed=failed)

    def step(self, step: str, done: int, total: int) -> None:
        if step not in self.tasks and total:
            self.tasks[step] = self.progress.add_task(step, total=total)
        if step in self.tasks:
            self.progress.update(self.tasks[step], completed=done)

    def stop(self) -> None:
        if self.tasks:  # a progress never started prints an empty line when it stops
            self.progress.stop()


@campaign_app.command()
def run(
    spec: Annotated[
        str,
        typer.Argument(help="A built-in campaign (`rlv-takeoff list`) or a campaign TOML file."),
    ],
    out_dir: Annotated[
        Path,
        typer.Option(
            "--out",
            "-o",
            help="The campaign folder: runs/ (Parquet, one shard per chunk), "
            "campaign.toml, manifest.json, cases/, report.html. Must be new, "
            "empty, or (with --resume) this campaign's folder.",
        ),
    ],
    workers: Annotated[
        int | None,
        typer.Option(
            min=1,
            help="Worker processes (default: every core); with --scheduler local, the "
            "workers of the local dask cluster.",
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option(
            help="Run the chunks on the dask.distributed scheduler at this address "
            "(tcp://host:8786), or 'local' to start a cluster on this machine's loopback."
        ),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Keep the finished chunks of --out and run the rest.")
    ] = False,
    chunk_size: Annotated[
        int | None,
        typer.Option(
            min=1,
            help="Cases per chunk (default: about a quarter of the cases per worker, at "
            "most 100); the results do not depend on it.",
        ),
    ] = None,
    runs: Annotated[
        int | None,
        typer.Option(
            min=1,
            help="Run this many cases instead of the spec's `runs` (at most 10^7), the first "
            "ones: with random or sobol sampling case i draws the same inputs whatever the "
            "number, and --resume grows a campaign so; not with a grid or saltelli "
            "sampling, whose size is their design.",
        ),
    ] = None,
) -> None:
    """Run a campaign: one row per case in OUT/runs, then the kept time series and the
    report."""
    from rlv_takeoff.config import ConfigError
    from rlv_takeoff.files.results import OutputPathError
    from rlv_takeoff.studies.campaign import store
    from rlv_takeoff.studies.campaign.execute import CampaignError
    from rlv_takeoff.studies.campaign.spec import Campaign, load_spec, with_runs
    from rlv_takeoff.studies.campaign.stats import proportion, success_flags
    from rlv_takeoff.views.campaign import run_campaign

    bar = _Bar()
    try:
        source: str | Campaign = spec if runs is None else with_runs(load_spec(spec), runs)
        try:
            table = run_campaign(
                source,
                out_dir,
                workers=workers,
                scheduler=scheduler,
                resume=resume,
                chunk_size=chunk_size,
                progress=bar,
            )
        finally:
            bar.stop()
    except (ConfigError, OutputPathError) as exc:
        fail(str(exc))
    except CampaignError as exc:
        fail(str(exc), 1)
    except KeyboardInterrupt:
        held = (out_dir / store.RUNS).is_dir() and store.finished(out_dir)
        err.print(
            f"interrupted: the finished chunks are in {out_dir}; add --resume to "
            "finish the campaign"
            if held
            else "interrupted: nothing written"
        )
        raise typer.Exit(130) from None
    flags = success_flags(table)
    p = proportion(int(flags.sum()), flags.size)
    out.print(
        f"{p['n']} cases: {p['k']} successful takeoffs, P = {p['p']:.4f} (95 % Wilson "
        f"[{p['wilson'][0]:.4f}, {p['wilson'][1]:.4f}]); report: "
        f"{out_dir / 'report.html'}"
    )


@campaign_app.command()
def report(out_dir: OutArg) -> None:
    """Write OUT/report.html again from the campaign folder's files (nothing is simulated)."""
    from rlv_takeoff.files.results import OutputPathError
    from rlv_takeoff.views.campaign import write_report

    try:
        path = write_report(out_dir)
    except OutputPathError as exc:
        fail(str(exc))
    out.print(f"report: {path}")


@campaign_app.command()
def rerun(
    out_dir: OutArg,
    case: Annotated[int, typer.Option("--case", help="The case number (the table's `case`).")],
    target: Annotated[
        Path,
        typer.Option(
            "--out", "-o", help="The results folder to write (as `rlv-takeoff run` does)."
        ),
    ],
    force: Annotated[
        bool, typer.Option("--force", help="Also replace a results folder of an older version.")
    ] = False,
) -> None:
    """Fly one case of a campaign again, with its whole time series, into a results folder:
    the same inputs and code give the same metrics. Exits 1 if that takeoff fails."""
    from rlv_takeoff.config import ConfigError
    from rlv_takeoff.files.results import OutputPathError, check_output, write_results
    from rlv_takeoff.studies.campaign.runner import rerun_case

    try:
        check_output(target, force=force)  # before the case flies
        result = rerun_case(out_dir, case)
        write_results(result, target, force=force, csv=False)
    except (ConfigError, OutputPathError) as exc:
        fail(str(exc))
    m = result.metrics
    out.print(f"case {case}: {m.get('outcome')}; results in {target}")
    if m.get("outcome") == "failure":  # as `run`: a stopped rejected takeoff is safe
        fail(f"takeoff failed: {m.get('failure_reason')} (results in {target})", 1)
