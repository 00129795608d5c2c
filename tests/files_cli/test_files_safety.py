"""Nothing lost, no traceback: what `run` and `reproduce` may replace, staging and swapping,
Ctrl-C, the outcomes of `run`, and the note before the core is compiled."""

import importlib
import json
import os
import pkgutil
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import numba
import pandas as pd
import pytest
from typer.testing import CliRunner

import rlv_takeoff.cli.main as cli
import rlv_takeoff.simulation.flight as flight
import rlv_takeoff.studies as studies
import rlv_takeoff.studies.paper as paper
from fake_run import COLUMNS, fake_result
from rlv_takeoff import load_results, write_results
from rlv_takeoff.core import entry as kernel
from rlv_takeoff.files.results import MANIFEST, OWNER, OutputPathError, check_output, staged

runner = CliRunner()

SIMULATE = "rlv_takeoff.simulation.flight.simulate"  # what the commands fly
# every study imported now: the commands import theirs when they run, and a module first
# imported while a test replaces ``simulate`` would keep the replacement after the test
STUDIES = [
    importlib.import_module(found.name)
    for found in pkgutil.walk_packages(studies.__path__, f"{studies.__name__}.")
]


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` by relative path, with its bytes."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


def old_results(folder: Path) -> Path:
    """A run folder without a manifest: the files of one, which no version wrote so (the
    package was never released without manifests)."""
    folder.mkdir(parents=True)
    for name in ("metrics.json", "config.json", "timeseries.parquet", "timeseries.csv"):
        (folder / name).write_text("{}")
    return folder


@pytest.fixture
def no_simulation(monkeypatch):
    """Fail the test if anything is simulated: ``simulate`` refused in every module that flies
    it (``STUDIES``)."""

    def refuse(*args, **kwargs):
        raise AssertionError("simulated before checking the output path")

    for module in [m for name, m in sys.modules.items() if name.startswith("rlv_takeoff.")]:
        if getattr(module, "simulate", None) is flight.simulate:
            monkeypatch.setattr(module, "simulate", refuse)


def one_error_line(result) -> str:
    lines = result.stderr.strip().splitlines()
    assert result.exit_code == 2 and len(lines) == 1 and lines[0].startswith("error: "), (
        result.output
    )
    return lines[0]


@pytest.mark.parametrize("command", [["run", "nominal"], ["reproduce"]])
def test_a_foreign_folder_is_never_replaced(tmp_path, command, no_simulation):
    precious = tmp_path / "precious"
    precious.mkdir()
    (precious / "thesis.tex").write_text("years of work")
    for extra in ([], ["--force"]):
        line = one_error_line(runner.invoke(cli.app, [*command, "--out", str(precious), *extra]))
        assert "thesis.tex" in line and "not a results folder" in line
    assert snapshot(precious) == {"thesis.tex": b"years of work"}


@pytest.mark.parametrize("command", [["run", "nominal"], ["reproduce"]])
def test_a_bad_output_path_is_refused_before_simulating(tmp_path, command, no_simulation):
    afile = tmp_path / "afile.txt"
    afile.write_text("keep")
    for out in (afile, afile / "sub"):
        line = one_error_line(runner.invoke(cli.app, [*command, "--out", str(out)]))
        assert "is a file" in line
    assert afile.read_text() == "keep" and sorted(p.name for p in tmp_path.iterdir()) == [
        "afile.txt"
    ]


def test_the_current_folder_and_its_parents_are_never_replaced(
    tmp_path, monkeypatch, no_simulation
):
    work = tmp_path / "work"
    work.mkdir()
    (work / "notes.txt").write_text("mine")
    monkeypatch.chdir(work)
    for out in (".", "..", str(work)):
        line = one_error_line(runner.invoke(cli.app, ["run", "nominal", "--out", out]))
        assert "contains the current folder" in line
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.chdir(empty)
    one_error_line(runner.invoke(cli.app, ["run", "nominal", "--out", "."]))
    assert empty.is_dir() and (work / "notes.txt").read_text() == "mine"


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_an_unwritable_parent_is_refused(tmp_path, no_simulation):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o555)
    line = one_error_line(runner.invoke(cli.app, ["run", "nominal", "--out", str(locked / "r")]))
    assert "cannot write" in line


def run_folder(out: Path) -> Path:
    """A run folder this tool wrote (nothing simulated)."""
    return write_results(fake_result(), out, csv=False)


def reproduce_folder(out: Path) -> Path:
    """A reproduce folder this tool wrote: one run folder, one figure, the report."""
    with staged(out, "reproduce") as stage:
        run_folder(stage / "nominal")
        (stage / "figures").mkdir()
        (stage / "figures" / "fig07.png").write_bytes(b"png")
        (stage / "report.html").write_text("the old report")
    return out


@pytest.mark.parametrize("command", [["run", "nominal"], ["reproduce"]])
def test_what_a_user_put_in_a_tool_folder_is_never_deleted(tmp_path, command, no_simulation):
    out = (run_folder if command[0] == "run" else reproduce_folder)(tmp_path / "a")
    (out / "notes.txt").write_text("mine")
    (out / "myrun").mkdir()
    (out / "myrun" / "data.txt").write_text("mine too")
    before = snapshot(out)
    for extra in ([], ["--force"]):
        line = one_error_line(runner.invoke(cli.app, [*command, "--out", str(out), *extra]))
        assert line == (
            f"error: {out}: holds files rlv-takeoff did not write (myrun/, "
            "notes.txt); choose another --out"
        )
    assert snapshot(out) == before


def test_a_users_run_folders_inside_a_reproduce_folder_are_kept(tmp_path, no_simulation):
    """`run crosswind --out results/cw` into what `make demo` wrote, then `run` or
    `reproduce` over results/: refused, --force or not."""
    out = reproduce_folder(tmp_path / "results")
    run_folder(out / "cw")
    (out / "nominal" / "mine.txt").write_text("in one of the tool's run folders")
    before = snapshot(out)
    for command in (["run", "nominal"], ["reproduce"]):
        for extra in ([], ["--force"]):
            line = one_error_line(runner.invoke(cli.app, [*command, "--out", str(out), *extra]))
            assert "did not write (cw/, nominal/mine.txt)" in line
    assert snapshot(out) == before


def test_the_manifest_lists_what_was_written_and_plot_files_count_as_ours(tmp_path):
    out = reproduce_folder(tmp_path / "results")
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["kind"] == "reproduce" and manifest["runs"] == ["nominal"]
    assert manifest["files"] == ["figures/fig07.png", "report.html"]
    inner = json.loads((out / "nominal" / MANIFEST).read_text())
    assert inner["kind"] == "run" and inner["runs"] == []
    assert inner["files"] == sorted(set(snapshot(out / "nominal")) - {MANIFEST})
    (out / "figures" / "fig08.png").write_bytes(b"png")  # what `plot` draws
    (out / "nominal" / "overview.png").write_bytes(b"png")
    with staged(out, "reproduce") as stage:
        (stage / "report.html").write_text("the new report")
    assert set(snapshot(out)) == {"report.html", MANIFEST}


def test_a_folder_of_the_other_kind_is_replaced_only_with_force(tmp_path, no_simulation):
    run_dir, repro = run_folder(tmp_path / "run"), reproduce_folder(tmp_path / "repro")
    line = one_error_line(runner.invoke(cli.app, ["run", "nominal", "--out", str(repro)]))
    assert line == (
        f"error: {repro}: a reproduce folder of rlv-takeoff, not a run folder; use "
        "--force to replace it"
    )
    line = one_error_line(runner.invoke(cli.app, ["reproduce", "--out", str(run_dir)]))
    assert "a run folder of rlv-takeoff, not a reproduce folder; use --force" in line
    check_output(run_dir, kind="reproduce", force=True)
    write_results(fake_result(), repro, force=True)
    assert json.loads((repro / MANIFEST).read_text())["kind"] == "run"
    assert not (repro / "report.html").exists()


def test_a_run_manifest_without_its_list_is_not_one_staged_wrote(tmp_path):
    """Every folder ``staged`` writes lists its files; one whose manifest lists none is not
    guessed at by the names of its files (no version wrote one), even with force."""
    out = run_folder(tmp_path / "r")
    manifest = json.loads((out / MANIFEST).read_text())
    del manifest["files"], manifest["runs"]
    (out / MANIFEST).write_text(json.dumps(manifest))
    before = snapshot(out)
    with pytest.raises(OutputPathError, match="a run folder of rlv-takeoff; choose another"):
        write_results(fake_result(), out, force=True)
    assert snapshot(out) == before


def test_a_folder_of_another_command_is_never_replaced(tmp_path):
    out = tmp_path / "campaign"
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"tool": "rlv-takeoff", "kind": "campaign"}))
    with pytest.raises(OutputPathError, match="a campaign folder of rlv-takeoff; choose another"):
        write_results(fake_result(), out, force=True)


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="needs Linux /proc")
@pytest.mark.parametrize("command", [["run", "nominal"], ["reproduce"]])
def test_a_parent_where_nothing_can_be_made_is_refused_even_as_root(command, no_simulation):
    line = one_error_line(runner.invoke(cli.app, [*command, "--out", "/proc/x"]))
    assert line.startswith("error: /proc/x: cannot write in /proc (")


def test_write_results_replaces_only_what_it_may(tmp_path):
    r = fake_result()
    with pytest.raises(OutputPathError, match=r"not a results folder of rlv-takeoff") as exc:
        foreign = tmp_path / "foreign"
        foreign.mkdir()
        (foreign / "a.txt").write_text("x")
        write_results(r, foreign, force=True)
    assert str(foreign) in str(exc.value) and "a.txt" in str(exc.value)
    assert len(str(exc.value).splitlines()) == 1 and snapshot(foreign) == {"a.txt": b"x"}
    empty = tmp_path / "empty"
    empty.mkdir()
    write_results(r, empty)  # an empty folder is free
    (empty / "overview.png").write_text("drawn by plot")
    write_results(r, empty, csv=False)  # ours only: replaced as a whole
    assert not (empty / "overview.png").exists() and not (empty / "timeseries.csv").exists()
    manifest = json.loads((empty / MANIFEST).read_text())
    assert manifest["tool"] == "rlv-takeoff" and manifest["kind"] == "run"
    assert {"version", "written_utc"} <= set(manifest)
    assert manifest["files"] == sorted(set(snapshot(empty)) - {MANIFEST})
    (empty / "stale.txt").write_text("from before")  # then it holds something else
    with pytest.raises(OutputPathError, match=r"did not write \(stale\.txt\)"):
        write_results(r, empty, force=True)
    assert (empty / "stale.txt").is_file()
    old = old_results(tmp_path / "old")  # no manifest: not the tool's, whatever it holds
    for force in (False, True):
        with pytest.raises(OutputPathError, match=r"not a results folder .*holds config\.json"):
            write_results(r, old, force=force)
    assert (old / "timeseries.csv").is_file() and not (old / MANIFEST).exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty", "foreign", "old"]


def test_a_folder_without_manifest_is_never_replaced_from_the_command_line(tmp_path, monkeypatch):
    monkeypatch.setattr(SIMULATE, lambda *a: fake_result(outcome="success"))
    old = old_results(tmp_path / "old")
    for force in ((), ("--force",)):
        line = one_error_line(runner.invoke(cli.app, ["run", "nominal", "--out", str(old), *force]))
        assert "not a results folder of rlv-takeoff" in line
    assert not (old / MANIFEST).exists()


def test_a_reproduce_folder_without_manifest_is_no_reproduce_folder(tmp_path):
    out = tmp_path / "results"
    old_results(out / "nominal")
    (out / "figures").mkdir()
    (out / "report.html").write_text("<html>")
    with pytest.raises(OutputPathError, match=r"not a results folder .*figures, nominal"):
        write_results(fake_result(), out, force=True)


def test_a_nominal_only_in_csv_is_no_nominal(tmp_path):
    """load_results reads the Parquet nominal that every version wrote; a CSV copy alone is
    not read as one."""
    out = write_results(fake_result(), tmp_path / "r")
    pd.DataFrame({"t_s": [0.0, 1.0]}).to_csv(out / "nominal.csv", index=False)
    assert load_results(out).nominal is None


@pytest.mark.parametrize("umask", [0o022, 0o027])
def test_a_results_folder_has_the_mode_of_a_plain_mkdir(tmp_path, umask):
    previous = os.umask(umask)
    try:
        write_results(fake_result(), tmp_path / "r")
        (tmp_path / "plain").mkdir()
    finally:
        os.umask(previous)
    assert (tmp_path / "r").stat().st_mode == (tmp_path / "plain").stat().st_mode
    assert (tmp_path / "r").stat().st_mode & 0o777 == 0o777 & ~umask


def test_a_run_without_rows_is_written_and_read_back(tmp_path):
    """A nominal that cannot be designed: no rows, no nominal, still a results folder."""
    write_results(fake_result(rows=0), tmp_path / "r", csv=False)
    back = load_results(tmp_path / "r")
    assert list(back.timeseries.columns) == list(COLUMNS) and len(back.timeseries) == 0
    assert back.nominal is None and back.metrics["outcome"] == "failure"
    assert not (tmp_path / "r" / "timeseries.csv").exists()


def test_a_failed_outcome_exits_1_with_one_line(tmp_path, monkeypatch):
    monkeypatch.setattr(SIMULATE, lambda *a: fake_result(outcome="failure"))
    out = tmp_path / "r"
    result = runner.invoke(cli.app, ["run", "nominal", "--out", str(out)])
    assert result.exit_code == 1, result.output
    assert result.stderr.strip().splitlines()[-1] == (
        f"error: takeoff failed: nominal design: runway overrun (results in {out})"
    )
    assert "nominal: failure" in result.stdout and "–" in result.stdout
    assert load_results(out).metrics["failure_reason"] == "nominal design: runway overrun"


def test_a_completed_run_that_is_no_takeoff_exits_0(tmp_path, monkeypatch):
    monkeypatch.setattr(SIMULATE, lambda *a: fake_result(outcome="completed"))
    result = runner.invoke(cli.app, ["run", "nominal", "--out", str(tmp_path / "r")])
    assert result.exit_code == 0, result.output
    assert "nominal: completed" in result.stdout and "error" not in result.stderr


def own_folder(out: Path, kind: str) -> dict[str, bytes]:
    """A results folder of ``kind`` this tool wrote, with its files."""
    if kind == "run":
        write_results(fake_result(), out)
    else:
        reproduce_folder(out)
    return snapshot(out)


def assert_unchanged(out: Path, before: dict[str, bytes], result) -> None:
    assert result.exit_code == 130, result.output
    assert result.stderr.strip().splitlines()[-1] == (
        f"interrupted: nothing written; {out} is unchanged"
    )
    assert snapshot(out) == before
    assert [p.name for p in out.parent.iterdir()] == [out.name]  # no staging left


def test_ctrl_c_in_run_leaves_the_old_folder(tmp_path, monkeypatch):
    out = tmp_path / "r"
    before = own_folder(out, "run")

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(SIMULATE, lambda *a: fake_result(rows=5))
    monkeypatch.setattr(pd.DataFrame, "to_parquet", interrupt)  # half-way through writing
    assert_unchanged(out, before, runner.invoke(cli.app, ["run", "nominal", "--out", str(out)]))
    monkeypatch.setattr(SIMULATE, interrupt)  # while simulating
    assert_unchanged(out, before, runner.invoke(cli.app, ["run", "nominal", "--out", str(out)]))


def test_ctrl_c_in_reproduce_leaves_the_previous_results_whole(tmp_path, monkeypatch):
    out = tmp_path / "results"
    before = own_folder(out, "reproduce")
    done = []

    def simulate_twice(*args):
        if len(done) == 2:
            raise KeyboardInterrupt
        done.append(1)
        return fake_result(rows=5)

    monkeypatch.setattr(paper, "simulate", simulate_twice)
    assert_unchanged(out, before, runner.invoke(cli.app, ["reproduce", "--out", str(out)]))
    assert len(done) == 2


def interrupt(*args, **kwargs):
    raise KeyboardInterrupt


def test_ctrl_c_after_the_results_were_written_says_so(tmp_path, monkeypatch):
    out = tmp_path / "r"
    own_folder(out, "run")
    monkeypatch.setattr(SIMULATE, lambda *a: fake_result(outcome="success"))
    # while printing the table
    monkeypatch.setattr("rlv_takeoff.studies.text.format_value", interrupt)
    result = runner.invoke(cli.app, ["run", "nominal", "--out", str(out)])
    assert result.exit_code == 130, result.output
    assert result.stderr.strip().splitlines() == [
        f"interrupted after the results were written to {out}"
    ]
    assert load_results(out).metrics["outcome"] == "success"

    def fake_reproduce(out, **kwargs):
        with staged(out, "reproduce") as stage:
            (stage / "report.html").write_text("the report")
        return {}

    monkeypatch.setattr("rlv_takeoff.cli.reproduce.reproduce_paper", fake_reproduce)
    monkeypatch.setattr("rlv_takeoff.cli.run.summary", interrupt)  # while printing the summary
    result = runner.invoke(cli.app, ["reproduce", "--out", str(tmp_path / "results")])
    assert result.exit_code == 130, result.output
    assert result.stderr.strip().splitlines()[-1] == (
        f"interrupted after the results were written to {tmp_path / 'results'}"
    )


def test_ctrl_c_in_any_command_is_one_line(monkeypatch):
    monkeypatch.setattr("rlv_takeoff.cli.show.builtin_names", interrupt)
    result = runner.invoke(cli.app, ["list"])
    assert result.exit_code == 130 and result.stderr == "interrupted\n", result.output


@pytest.fixture
def fake_bench(monkeypatch):
    """`bench` without measuring: the calls of the measurement, one fixed result."""
    calls = []

    def measure(*args, **kwargs):
        calls.append(args)
        return {"nominal_wall_s_median": 0.015}

    monkeypatch.setattr("rlv_takeoff.studies.benchmark.run_benchmark", measure)
    monkeypatch.setattr("rlv_takeoff.studies.benchmark.table_rows", lambda r: [("the table", "")])
    return calls


def test_bench_replaces_only_its_own_output_and_checks_before_measuring(tmp_path, fake_bench):
    mine = tmp_path / "notes.txt"
    mine.write_text("years of work")
    for out, words in (
        (
            mine,
            f"{mine}: exists and is not an output of rlv-takeoff bench; "
            "choose another --out or add --force",
        ),
        (tmp_path, f"{tmp_path}: is a folder; give a file for --out"),
        (mine / "r.json", "is a file, not a folder"),
    ):
        for extra in ([], ["--force"]) if out != mine else ([],):
            line = one_error_line(runner.invoke(cli.app, ["bench", "--out", str(out), *extra]))
            assert words in line
    assert not fake_bench and mine.read_text() == "years of work"  # nothing measured
    ours = tmp_path / "benchmarks" / "results.json"
    for _ in range(2):  # `make bench`, twice
        result = runner.invoke(cli.app, ["bench", "--out", str(ours)])
        assert result.exit_code == 0, result.output
    assert json.loads(ours.read_text()) == {
        "written_by": "rlv-takeoff bench",
        "nominal_wall_s_median": 0.015,
    }
    assert runner.invoke(cli.app, ["bench", "--out", str(mine), "--force"]).exit_code == 0
    assert json.loads(mine.read_text())["written_by"] == "rlv-takeoff bench"


def test_the_compilation_is_announced_once_when_the_cache_is_empty(tmp_path, monkeypatch, capsys):
    """Empty: this checkout's folder holds no compiled loop, even if another checkout's (a
    sibling folder of the same cache) has one."""
    tag = f"py{sys.version_info.major}{sys.version_info.minor}"  # as numba names it
    other = tmp_path / "checkout-other" / "numba-x-y" / "sim_1234"
    other.mkdir(parents=True)
    (other / f"loop.advance-124.{tag}.nbi").write_bytes(b"")
    here = tmp_path / "checkout-this" / "numba-x-y"
    here.mkdir(parents=True)
    monkeypatch.setattr(numba.config, "DISABLE_JIT", False)
    monkeypatch.setattr(kernel, "CACHE_DIR", str(here))
    monkeypatch.setattr(kernel, "CACHE_FALLBACK", None)
    kernel.announce_compilation.cache_clear()
    kernel.announce_compilation()
    kernel.announce_compilation()
    assert capsys.readouterr().err == (
        f"compiling the numerical core, once, {kernel.COMPILE_TIME} (cache: {here})\n"
    )


@pytest.mark.parametrize("case", ["cached", "no jit"])
def test_no_announcement_when_nothing_is_compiled(tmp_path, monkeypatch, capsys, case):
    tag = f"py{sys.version_info.major}{sys.version_info.minor}"
    (tmp_path / "sim_abc").mkdir()
    if case != "no jit":
        (tmp_path / "sim_abc" / f"loop.advance-124.{tag}.nbi").write_bytes(b"")
    monkeypatch.setattr(kernel, "CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(numba.config, "DISABLE_JIT", case == "no jit")
    kernel.announce_compilation.cache_clear()
    kernel.announce_compilation()
    assert capsys.readouterr().err == ""


@pytest.mark.skipif(shutil.which("make") is None, reason="needs make")
def test_make_clean_removes_what_the_tools_leave_in_the_checkout():
    done = subprocess.run(
        ["make", "-n", "clean"],
        cwd=Path(__file__).parents[2],
        capture_output=True,
        text=True,
        check=True,
    )
    for path in (
        ".venv",
        "results",
        ".pytest_cache",
        ".hypothesis",
        ".ruff_cache",
        ".mypy_cache",
        "src/rlv_takeoff.egg-info",
        "src/rlv_takeoff/core/__pycache__",  # where numba would cache if nowhere else
    ):
        assert path in done.stdout.split(), path
    # this checkout's compiled core, not the whole cache with every other checkout's
    assert "remove_caches()" in done.stdout and 'rlv_takeoff"' not in done.stdout


def test_make_clean_removes_only_this_checkouts_compiled_core(tmp_path, monkeypatch):
    here = tmp_path / "checkout-this" / "numba-0.68.1-aaaa"
    for folder in (
        here / "sim_1",
        tmp_path / "checkout-this" / "numba-0.60.0-bbbb" / "sim_1",  # an older core or numba
        tmp_path / "checkout-other" / "numba-0.68.1-aaaa" / "sim_2",
    ):
        folder.mkdir(parents=True)
        (folder / "loop.advance-124.py311.nbi").write_bytes(b"16 MB")
    (tmp_path / "notes").mkdir()
    monkeypatch.setattr(kernel, "CACHE_DIR", str(here))
    assert kernel.remove_caches() == [tmp_path / "checkout-this"]
    left = sorted(str(p.relative_to(tmp_path)) for p in tmp_path.glob("*/*/*"))
    assert left == ["checkout-other/numba-0.68.1-aaaa/sim_2"]
    assert (tmp_path / "notes").is_dir() and kernel.remove_caches() == []


def test_an_unwritable_numba_cache_dir_falls_back_to_the_default_and_says_so(tmp_path):
    """numba itself would cache in src/rlv_takeoff/core/__pycache__, where a kernel is not
    compiled again when another file of the core it inlines changes."""
    afile = tmp_path / "afile"
    afile.write_text("")
    code = (
        "import numba; numba.config.DISABLE_JIT = False\n"
        "from rlv_takeoff.core import entry as kernel\n"
        "print(kernel.CACHE_DIR)\n"
        "kernel.announce_compilation()\n"
    )
    env = dict(
        os.environ, NUMBA_CACHE_DIR=str(afile / "cache"), XDG_CACHE_HOME=str(tmp_path / "xdg")
    )
    env.pop("NUMBA_DISABLE_JIT", None)
    done = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    where = Path(done.stdout.strip())
    assert where.parent.parent == tmp_path / "xdg" / "rlv_takeoff", where
    assert where.parent.name.startswith("checkout-") and where.name.startswith("numba-")
    assert done.stderr == (
        f"compiling the numerical core, once, {kernel.COMPILE_TIME} "
        f"(cache: {where}; NUMBA_CACHE_DIR {afile / 'cache'} is not writable)\n"
    )


def fake_stage(parent: Path, name: str, owner: dict | None) -> Path:
    """A staging folder as ``staged`` makes them, of ``owner`` (None: without the mark)."""
    stage = parent / name
    (stage / "nominal").mkdir(parents=True)
    (stage / "timeseries.parquet").write_bytes(b"half of 126 MB")
    if owner is not None:
        (stage / OWNER).write_text(json.dumps(owner))
    return stage


def dead_pid() -> int:
    done = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        check=True,
        capture_output=True,
        text=True,
    )
    return int(done.stdout)


def test_a_staging_folder_of_a_killed_process_is_removed_by_the_next_write(tmp_path):
    host = socket.gethostname()
    dead, live = dead_pid(), os.getppid()
    mine = {"tool": "rlv-takeoff", "host": host}
    stages = {
        "dead": fake_stage(tmp_path, ".r.staging-0123abcd", {**mine, "pid": dead}),
        "dead, another output": fake_stage(tmp_path, ".b.staging-4567cdef", {**mine, "pid": dead}),
        "live": fake_stage(tmp_path, ".r.staging-89abcdef", {**mine, "pid": live}),
        "another machine": fake_stage(
            tmp_path, ".r.staging-00000000", {**mine, "host": host + "-other", "pid": dead}
        ),
        "no mark": fake_stage(tmp_path, ".r.staging-11111111", None),
        "another tool": fake_stage(
            tmp_path, ".r.staging-22222222", {"tool": "mine", "host": host, "pid": dead}
        ),
        "another name": fake_stage(tmp_path, ".r.staging-old", {**mine, "pid": dead}),
    }
    run_folder(tmp_path / "r")
    kept = {what for what, stage in stages.items() if stage.exists()}
    assert kept == {"live", "another machine", "no mark", "another tool", "another name"}
    assert OWNER not in json.loads((tmp_path / "r" / MANIFEST).read_text())["files"]
    assert not (tmp_path / "r" / OWNER).exists()


def test_kill_9_while_writing_leaves_a_stage_the_next_run_removes(tmp_path):
    """A process killed while it writes its results folder, for real."""
    code = (
        "import sys, time, pandas as pd\n"
        "sys.path.insert(0, sys.argv[1])\n"
        "from fake_run import fake_result\n"
        "from rlv_takeoff import write_results\n"
        "def stall(*args, **kwargs):\n"
        "    print('writing', flush=True)\n"
        "    time.sleep(60)\n"
        "pd.DataFrame.to_parquet = stall\n"
        "write_results(fake_result(rows=5), sys.argv[2])\n"
    )
    process = subprocess.Popen(
        [sys.executable, "-c", code, str(Path(__file__).parents[1]), str(tmp_path / "r")],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert process.stdout is not None and process.stdout.readline() == "writing\n"
    process.kill()
    process.wait()
    (left,) = tmp_path.iterdir()
    assert left.name.startswith(".r.staging-") and (left / OWNER).is_file()
    run_folder(tmp_path / "r")
    assert [p.name for p in tmp_path.iterdir()] == ["r"]


def test_bench_writes_nothing_without_out(tmp_path, monkeypatch, fake_bench):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(cli.app, ["bench", "--no-cold"])
    assert result.exit_code == 0 and "the table" in result.stdout, result.output
    assert list(tmp_path.iterdir()) == [] and len(fake_bench) == 1  # measured, kept nowhere
    line = one_error_line(runner.invoke(cli.app, ["bench", "--force"]))
    assert "--force" in line and "--out" in line and len(fake_bench) == 1
