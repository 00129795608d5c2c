"""The command line's own mistakes (its options and arguments, of every command and of
campaign's), each refused like every other mistake: one line on stderr starting "error: ",
exit code 2, no traceback, nothing written."""

import pytest
from typer.testing import CliRunner

import rlv_takeoff.cli.main as cli

# id: (arguments, words the line must contain)
MISTAKES = {
    "missing required option": (["run", "nominal"], ["rlv-takeoff run", "missing option '--out'"]),
    "unknown option": (
        ["run", "nominal", "--outt", "r"],
        ["no such option: --outt", "--out", "rlv-takeoff run --help"],
    ),
    "bad int value": (["bench", "--runs", "many"], ["'--runs'", "valid integer"]),
    "int below its minimum": (["bench", "--runs", "2"], ["'--runs'", "greater than or equal to 5"]),
    "missing argument": (["run", "--out", "r"], ["missing argument 'scenario'"]),
    "extra argument": (["run", "nominal", "extra", "--out", "r"], ["unexpected extra argument"]),
    "option without its value": (["envelope", "--out"], ["'--out' requires an argument"]),
    "unknown command": (["rnu", "nominal"], ["no such command 'rnu'"]),
    "unknown root option": (["--verbose", "list"], ["no such option: --verbose"]),
    "a controller named twice": (
        ["baselines", "--out", "b", "--controllers", "impc/mpc,impc/mpc"],
        ["--controllers impc/mpc,impc/mpc: impc/mpc named more than once"],
    ),
    "bench --force without --out": (["bench", "--force"], ["--force", "give --out"]),
    "campaign: missing argument": (["campaign", "run"], ["campaign run", "'spec'"]),
    "campaign: unknown command": (["campaign", "start", "x"], ["no such command 'start'"]),
    "campaign: bad int value": (
        ["campaign", "rerun", "c", "--case", "first", "--out", "r"],
        ["campaign rerun", "'--case'", "valid integer"],
    ),
    "campaign: missing required option": (
        ["campaign", "rerun", "c", "--out", "r"],
        ["missing option '--case'"],
    ),
}


@pytest.mark.parametrize("case", sorted(MISTAKES))
def test_an_option_mistake_is_one_line_and_exit_2(case, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    args, words = MISTAKES[case]
    result = CliRunner().invoke(cli.app, args, prog_name="rlv-takeoff")
    lines = result.stderr.splitlines()
    assert result.exit_code == 2 and len(lines) == 1, result.output
    assert lines[0].startswith("error: ") and "Traceback" not in result.output, lines
    for word in words:
        assert word in lines[0], (word, lines[0])
    assert result.stdout == "" and list(tmp_path.iterdir()) == []


def test_help_and_no_arguments_still_show_the_help():
    for args in ([], ["campaign"]):
        result = CliRunner().invoke(cli.app, args)
        assert "Usage:" in result.output and "Commands:" in result.output
        assert "error:" not in result.output
    result = CliRunner().invoke(cli.app, ["run", "--help"])
    assert result.exit_code == 0 and "--out" in result.stdout


# id: (the scenario file's bytes, or None for no file; words the line must contain)
FILES = {
    "a UTF-8 byte-order mark": (
        b"\xef\xbb\xbf[uncertainty]\nlift = 0.95\n",
        ["nominal.toml: invalid TOML", "starts with a UTF-8 byte-order mark: save it without"],
    ),
    "a built-in name as a missing file": (
        None,
        ["nominal.toml: no such file", "built-in scenario", ": nominal"],
    ),
}


@pytest.mark.parametrize("case", sorted(FILES))
@pytest.mark.parametrize("command", ["run", "show-config"])
def test_a_scenario_file_mistake_says_what_to_do(case, command, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    data, words = FILES[case]
    if data is not None:
        (tmp_path / "nominal.toml").write_bytes(data)
    args = [command, "nominal.toml", *(["--out", "r"] if command == "run" else [])]
    result = CliRunner().invoke(cli.app, args)
    lines = result.stderr.splitlines()
    assert result.exit_code == 2 and len(lines) == 1 and lines[0].startswith("error: "), lines
    for word in words:
        assert word in lines[0], (word, lines[0])
    assert result.stdout == "" and not (tmp_path / "r").exists()


def test_a_vehicle_file_with_a_byte_order_mark_says_so(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "vehicle.toml").write_bytes(b"\xef\xbb\xbf[mass]\nm_kg = 2.0e5\n")
    (tmp_path / "case.toml").write_text('[vehicle]\nbase = "vehicle.toml"\n')
    result = CliRunner().invoke(cli.app, ["run", "case.toml", "--out", "r"])
    assert result.exit_code == 2 and "byte-order mark" in result.stderr, result.output
    assert not (tmp_path / "r").exists()
