"""The ``[control.user]`` table (docs/open-loop.md): a channel set to "user" names its law, each
reference has one of the two forms, values are numbers or lists of them by name, a relative law
file is the scenario file's (an override's: the current folder's); the table dumps, pickles
and hashes as the rest of a scenario."""

import pickle

import pytest

from rlv_takeoff.config import ConfigError, Scenario, load_scenario, override


def _user(**user):
    return override(load_scenario("nominal")[0], control={"user": user})


@pytest.mark.parametrize("plane", ["pitch", "lateral"])
def test_a_user_channel_without_its_law_names_the_key(plane):
    sc = load_scenario("nominal")[0]
    with pytest.raises(
        ConfigError, match=rf'control: {plane} = "user" needs control\.user\.{plane}'
    ):
        override(sc, control={plane: "user"})
    named = override(sc, control={plane: "user", "user": {plane: "my_laws.pd:law"}})
    assert getattr(named.control.user, plane) == "my_laws.pd:law"


@pytest.mark.parametrize(
    "reference", ["pd", "laws.py", ":pd", "laws.py:", "my laws:pd", "laws.py:p-d", "a..b:pd"]
)
def test_a_law_reference_has_one_of_the_two_forms(reference):
    with pytest.raises(ConfigError, match=r"control\.user\.pitch = .*expects \"package\.module"):
        _user(pitch=reference)


@pytest.mark.parametrize(
    ("value", "says"),
    [
        ("x", "k = 'x': expects a finite number or a list of them"),
        (True, "k = True: expects a finite number"),
        (float("nan"), "k = nan: expects a finite number"),
        ([], "k = \\[\\]: expects at least one number"),
        ([1.0, "2"], "k = '2'"),
    ],
)
def test_a_value_is_a_number_or_a_list_of_numbers(value, says):
    for table in ("params", "memory"):
        with pytest.raises(ConfigError, match=rf"control\.user\.{table}: {says}"):
            _user(**{table: {"k": value}})


def test_values_keep_their_names_and_order_and_the_scenario_hashes_and_pickles():
    sc = _user(params={"k_p": 2, "table": [1, 2.5]}, memory={"e": 0.0}, seed=7)
    assert sc.control.user.params == (("k_p", 2.0), ("table", (1.0, 2.5)))
    assert sc.model_dump()["control"]["user"]["params"] == {"k_p": 2.0, "table": (1.0, 2.5)}
    again = Scenario.model_validate(sc.model_dump(mode="json"))
    assert again == sc and hash(again) == hash(sc) == hash(pickle.loads(pickle.dumps(sc)))
    # an override lays its values over the table's by name
    laid = override(sc, control={"user": {"params": {"k_p": 3.0}}})
    assert dict(laid.control.user.params) == {"k_p": 3.0, "table": (1.0, 2.5)}


def test_the_seed_and_the_lateral_outputs_are_checked():
    with pytest.raises(ConfigError, match=r"control\.user\.seed = 9007199254740993"):
        _user(seed=2**53 + 1)
    with pytest.raises(ConfigError, match=r"control\.user\.lateral_outputs = 'rudder'"):
        _user(lateral_outputs="rudder")


def test_a_relative_law_file_is_the_scenario_file_s_and_an_override_s_the_current_folder(
    tmp_path, monkeypatch
):
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "base.toml").write_text(
        'base = "nominal"\n[control.user]\nlateral = "laws/lat.py:law"\n'
    )
    (tmp_path / "cases" / "sub").mkdir()
    (tmp_path / "cases" / "sub" / "my.toml").write_text(
        'base = "../base.toml"\n[control]\npitch = "user"\n[control.user]\npitch = "pitch.py:pd"\n'
    )
    monkeypatch.chdir(tmp_path)
    sc, _ = load_scenario("cases/sub/my.toml")
    assert sc.control.user.pitch == f"{tmp_path / 'cases' / 'sub' / 'pitch.py'}:pd"
    assert sc.control.user.lateral == f"{tmp_path / 'cases' / 'laws' / 'lat.py'}:law"
    by_set, _ = load_scenario("cases/sub/my.toml", {"control.user.pitch": "mine.py:pd"})
    assert by_set.control.user.pitch == f"{tmp_path / 'mine.py'}:pd"
    as_module, _ = load_scenario("cases/sub/my.toml", {"control.user.pitch": "pkg.laws:pd"})
    assert as_module.control.user.pitch == "pkg.laws:pd"
    absolute = f"{tmp_path / 'x' / 'y.py'}:pd"
    assert (
        load_scenario("cases/sub/my.toml", {"control.user.pitch": absolute})[0].control.user.pitch
        == absolute
    )
