"""Every user mistake in the configuration is refused in one line that names the key or the
file, with exit code 2 and nothing written; the Python API validates like the command line."""

import copy
import pickle

import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel
from typer.testing import CliRunner

from rlv_takeoff.cli.main import app
from rlv_takeoff.config import (
    ConfigError,
    Scenario,
    Vehicle,
    load_scenario,
    load_vehicle,
    override,
    validate_scenario,
)
from rlv_takeoff.config.base import merge_tables
from rlv_takeoff.config.scenario import MassOverride

runner = CliRunner()

# id: (files: name -> text, bytes or None for a folder; "bad.toml" is run; words the message
# must contain). A message names the scenario file unless its words name another file.
FILES = {
    # unknown keys at every level
    "unknown top-level key": ({"bad.toml": "nope = 1\n"}, ["nope", "unknown key"]),
    "unknown key": ({"bad.toml": "[mass]\nm_kgg = 5.0\n"}, ["mass.m_kgg"]),
    "unknown section": ({"bad.toml": "[engine]\nthrust = 1\n"}, ["engine"]),
    "unknown nested key": ({"bad.toml": "[control.throttle]\nz = [1.0]\n"}, ["control.throttle.z"]),
    "unknown nested section": ({"bad.toml": "[control.rudder]\nx = [0.0]\n"}, ["control.rudder"]),
    "unknown channel key": (
        {"bad.toml": "[guidance.speed]\novershoot = 5.0\n"},
        ["guidance.speed.overshoot"],
    ),
    "unknown vehicle table key": (
        {"bad.toml": '[vehicle]\nbasis = "default"\n'},
        ["vehicle.basis"],
    ),
    "unknown vehicle key": (
        {"bad.toml": "[vehicle.propulsion]\nT_max_Nx = 1.0\n"},
        ["vehicle.propulsion.T_max_Nx: unknown key"],
    ),
    "unknown vehicle section": ({"bad.toml": "[vehicle.engine]\nT = 1.0\n"}, ["vehicle.engine"]),
    "unknown actuator": (
        {"bad.toml": "[vehicle.actuators.flap]\nmax_deg = 1.0\n"},
        ["vehicle.actuators.flap"],
    ),
    "unknown actuator key": (
        {"bad.toml": "[vehicle.actuators.elevator]\nmax = 1.0\n"},
        ["vehicle.actuators.elevator.max"],
    ),
    # wrong types
    "text for a number": ({"bad.toml": '[run]\ndt_s = "fast"\n'}, ["run.dt_s"]),
    "number as text": ({"bad.toml": '[run]\nt_end_s = "20"\n'}, ["run.t_end_s"]),
    "switch for a number": ({"bad.toml": "[uncertainty]\nlift = true\n"}, ["uncertainty.lift"]),
    "text for a switch": ({"bad.toml": '[forces]\ngear = "yes"\n'}, ["forces.gear"]),
    "number for a switch": ({"bad.toml": "[forces]\naero = 1\n"}, ["forces.aero"]),
    "number for an array": (
        {"bad.toml": "[initial]\nomega_deg_s = 5.0\n"},
        ["initial.omega_deg_s"],
    ),
    "number for a table": ({"bad.toml": "initial = 5\n"}, ["initial", "expects a table"]),
    "unknown choice": ({"bad.toml": '[control]\nmode = "closed"\n'}, ["control.mode"]),
    "fraction for a count": ({"bad.toml": "[mpc]\nhorizon_steps = 10.5\n"}, ["mpc.horizon_steps"]),
    "number for a name": ({"bad.toml": "name = 5\n"}, ["name"]),
    "number for the vehicle": ({"bad.toml": "vehicle = 5\n"}, ["vehicle"]),
    "text for a vehicle number": (
        {"bad.toml": '[vehicle.propulsion]\nT_max_N = "big"\n'},
        ["vehicle.propulsion.T_max_N"],
    ),
    "text for a schedule": (
        {"bad.toml": '[control.throttle]\ny = "0.8"\n'},
        ["control.throttle.y"],
    ),
    # a scenario's base (issue 20, item 16)
    "its own base": ({"bad.toml": 'base = "bad.toml"\n'}, ["base = 'bad.toml'", "its own base"]),
    "a base loop": (
        {"bad.toml": 'base = "other.toml"\n', "other.toml": 'base = "bad.toml"\n'},
        ["base", "its own base"],
    ),
    "a missing base": ({"bad.toml": 'base = "nope.toml"\n'}, ["nope.toml: no such file"]),
    "an unknown built-in base": ({"bad.toml": 'base = "nominall"\n'}, ["did you mean 'nominal'"]),
    "a number for the base": ({"bad.toml": "base = 3\n"}, ["base = 3"]),
    "a bad key in the base": (
        {"bad.toml": 'base = "other.toml"\n', "other.toml": "[run]\ndt = 1.0\n"},
        ["other.toml", "run.dt: unknown key"],
    ),
    # NaN and infinity
    "NaN": ({"bad.toml": "[initial]\nV_mps = nan\n"}, ["initial.V_mps"]),
    "infinity": ({"bad.toml": "[runway]\nlength_m = inf\n"}, ["runway.length_m"]),
    "minus infinity": ({"bad.toml": "[uncertainty]\ndrag = -inf\n"}, ["uncertainty.drag"]),
    "NaN in the vehicle": (
        {"bad.toml": "[vehicle.aero]\nCL_alpha = nan\n"},
        ["vehicle.aero.CL_alpha"],
    ),
    "NaN in an array": (
        {"bad.toml": "[initial]\nomega_deg_s = [0.0, nan, 0.0]\n"},
        ["initial.omega_deg_s[1]"],
    ),
    # zero and negative mass and inertia
    "zero mass": ({"bad.toml": "[mass]\nm_kg = 0.0\n"}, ["mass.m_kg"]),
    "negative mass": ({"bad.toml": "[mass]\nm_kg = -5.0\n"}, ["mass.m_kg"]),
    "negative inertia": ({"bad.toml": "[mass]\nJ_kgm2 = [1.0, -2.0, 3.0]\n"}, ["mass.J_kgm2[1]"]),
    "zero inertia": ({"bad.toml": "[mass]\nJ_kgm2 = [0.0, 2.0, 3.0]\n"}, ["mass.J_kgm2[0]"]),
    "negative vehicle mass": ({"bad.toml": "[vehicle.mass]\nm_kg = -1.0\n"}, ["vehicle.mass.m_kg"]),
    "zero vehicle inertia": (
        {"bad.toml": "[vehicle.mass]\nJ_kgm2 = [1.0, 2.0, 0.0]\n"},
        ["vehicle.mass.J_kgm2[2]"],
    ),
    # out-of-range angles and values
    "pitch out of range": ({"bad.toml": "[initial]\npitch_deg = 120.0\n"}, ["initial.pitch_deg"]),
    "yaw out of range": ({"bad.toml": "[initial]\nyaw_deg = 200.0\n"}, ["initial.yaw_deg"]),
    "rolled on the runway": ({"bad.toml": "[initial]\nroll_deg = 5.0\n"}, ["initial.roll_deg"]),
    "tail on the runway": ({"bad.toml": "[initial]\npitch_deg = 20.0\n"}, ["initial.pitch_deg"]),
    "climbing on the runway": ({"bad.toml": "[initial]\ntheta_deg = 2.0\n"}, ["initial.theta_deg"]),
    "off the runway": ({"bad.toml": "[initial]\nY_m = 30.0\n"}, ["initial.Y_m"]),
    "alpha limit out of range": (
        {"bad.toml": "[guidance]\nalpha_limits_deg = [-5.0, 95.0]\n"},
        ["guidance.alpha_limits_deg[1]"],
    ),
    "alpha limits reversed": (
        {"bad.toml": "[guidance]\nalpha_limits_deg = [15.0, -5.0]\n"},
        ["guidance.alpha_limits_deg = [15.0, -5.0]: the low limit must be below the high one"],
    ),
    "tail strike below the ground attitude": (
        {"bad.toml": "[vehicle.gear]\npitch_tail_strike_deg = 2.0\n"},
        ["vehicle.gear"],
    ),
    "actuator limit out of range": (
        {"bad.toml": "[vehicle.actuators.elevator]\nmax_deg = 100.0\n"},
        ["vehicle.actuators.elevator.max_deg"],
    ),
    "negative friction": ({"bad.toml": "[runway]\nmu = -0.1\n"}, ["runway.mu"]),
    "period not a multiple": ({"bad.toml": "[control]\nperiod_s = 0.015\n"}, ["control.period_s"]),
    "allocation band reversed": ({"bad.toml": "[lateral]\nV1_mps = 80.0\n"}, ["lateral"]),
    "too many steps": ({"bad.toml": "[run]\nt_end_s = 3600.0\ndt_s = 1e-6\n"}, ["run"]),
    "no gear on the runway": (
        {"bad.toml": "[forces]\ngear = false\n"},
        ["forces.gear", "initial.H_m = 0"],
    ),
    "no gear in the closed loop": (
        {
            "bad.toml": '[forces]\ngear = false\n[control]\nmode = "closed-loop"\n'
            "[initial]\nH_m = 100.0\n"
        },
        ["forces.gear", "closed-loop"],
    ),
    # array lengths, empty arrays, breakpoints
    "array too short": (
        {"bad.toml": "[initial]\nomega_deg_s = [0.0, 0.0]\n"},
        ["initial.omega_deg_s: expects 3 values, got 2"],
    ),
    "array too long": (
        {"bad.toml": "[initial]\nomega_deg_s = [0.0, 0.0, 0.0, 0.0]\n"},
        ["initial.omega_deg_s: expects 3 values, got 4"],
    ),
    "empty inertia": (
        {"bad.toml": "[mass]\nJ_kgm2 = []\n"},
        ["mass.J_kgm2: expects 3 values, got 0"],
    ),
    "one limit": (
        {"bad.toml": "[guidance]\nthrottle_limits = [0.0]\n"},
        ["guidance.throttle_limits: expects 2 values, got 1"],
    ),
    "empty schedule": ({"bad.toml": "[control.throttle]\nx = []\ny = []\n"}, ["control.throttle"]),
    "empty channel": (
        {"bad.toml": "[guidance.speed]\nV_mps = []\nrise_time_s = []\n"},
        ["guidance.speed"],
    ),
    "repeated breakpoint": (
        {"bad.toml": "[control.elevator]\nx = [0.0, 50.0, 50.0]\ny = [0.0, 0.0, -5.0]\n"},
        ["control.elevator"],
    ),
    "decreasing breakpoints": (
        {"bad.toml": "[guidance.height]\nV_mps = [160.0, 80.0]\n"},
        ["guidance.height"],
    ),
    "schedule lengths": (
        {"bad.toml": "[control.throttle]\nx = [0.0, 1.0]\ny = [0.5]\n"},
        ["control.throttle"],
    ),
    "two mistakes": (
        {"bad.toml": '[mass]\nm_kg = -1.0\n[run]\ndt_s = "x"\n'},
        ["mass.m_kg", "; ", "run.dt_s"],
    ),
    # TOML syntax
    "unclosed table": ({"bad.toml": "[run\n"}, ["invalid TOML", "line 1"]),
    "unterminated string": ({"bad.toml": 'name = "my case\n'}, ["invalid TOML"]),
    "duplicate key": ({"bad.toml": "name = 'a'\nname = 'b'\n"}, ["invalid TOML"]),
    "missing value": ({"bad.toml": "[mass]\nm_kg =\n"}, ["invalid TOML"]),
    # missing and unreadable files
    "missing file": ({}, ["bad.toml", "no such file"]),
    "a folder": ({"bad.toml": None}, ["bad.toml: is a folder, not a scenario file"]),
    "not UTF-8": ({"bad.toml": b"name = '\xff'\n"}, ["bad.toml", "cannot read"]),
    # bad vehicle files
    "missing vehicle file": ({"bad.toml": 'vehicle = "v.toml"\n'}, ["v.toml", "no such file"]),
    "missing vehicle base": (
        {"bad.toml": '[vehicle]\nbase = "v.toml"\n'},
        ["v.toml", "no such file"],
    ),
    "vehicle folder": (
        {"bad.toml": 'vehicle = "v.toml"\n', "v.toml": None},
        ["v.toml: is a folder, not a vehicle file"],
    ),
    "vehicle not UTF-8": (
        {"bad.toml": 'vehicle = "v.toml"\n', "v.toml": b"\xfe\xff"},
        ["v.toml", "cannot read"],
    ),
    "vehicle TOML": (
        {"bad.toml": 'vehicle = "v.toml"\n', "v.toml": "[gear\n"},
        ["v.toml", "invalid TOML"],
    ),
    "vehicle unknown key": (
        {"bad.toml": 'vehicle = "v.toml"\n', "v.toml": "[gear]\nmu = 0.3\n"},
        ["v.toml", "gear.mu"],
    ),
    "vehicle bad value": (
        {"bad.toml": 'vehicle = "v.toml"\n', "v.toml": "[mass]\nm_kg = -1.0\n"},
        ["v.toml", "mass.m_kg"],
    ),
    "vehicle cross check": (
        {"bad.toml": 'vehicle = "v.toml"\n', "v.toml": "[gear]\npitch_ground_deg = 17.0\n"},
        ["v.toml", "pitch_tail_strike_deg"],
    ),
}

# id: (scenario, --set values, words the message must contain)
SETS = {
    "no equals sign": ("nominal", ["justtext"], ["KEY=VALUE"]),
    "no key": ("nominal", ["=5"], ["KEY=VALUE"]),
    "empty key part": ("nominal", ["uncertainty..lift=1"], ["--set key", "uncertainty..lift"]),
    "out of range": ("nominal", ["uncertainty.lift=50"], ["--set", "uncertainty.lift = 50"]),
    "NaN": ("nominal", ["uncertainty.lift=nan"], ["uncertainty.lift"]),
    "unknown section": ("nominal", ["nope.key=1"], ["nope"]),
    "negative time": ("nominal", ["run.t_end_s=-1"], ["run.t_end_s"]),
    "short array": (
        "nominal",
        ["initial.omega_deg_s=[1, 2]"],
        ["initial.omega_deg_s: expects 3 values, got 2"],
    ),
    "broken array": ("nominal", ["initial.omega_deg_s=[1, 2"], ["initial.omega_deg_s"]),
    "unknown vehicle key": (
        "nominal",
        ["vehicle.propulsion.T_max_Nx=1"],
        ["vehicle.propulsion.T_max_Nx"],
    ),
    "zero vehicle mass": ("nominal", ["vehicle.mass.m_kg=0"], ["vehicle.mass.m_kg"]),
    "closed loop without gear": ("nominal", ["forces.gear=false"], ["forces.gear"]),
    "missing vehicle": ("nominal", ["vehicle=missing-vehicle.toml"], ["missing-vehicle.toml"]),
    "unknown mode": ("nominal", ["control.mode=fast"], ["control.mode"]),
    "unknown key in a table": (
        "nominal",
        ["guidance.speed={overshoot = 5}"],
        ["guidance.speed.overshoot"],
    ),
    "key below a value": ("nominal", ["uncertainty.lift.x=1"], ["uncertainty.lift"]),
    "unknown scenario": ("nominl", [], ["unknown scenario", "'nominal'"]),
    "misspelt section": (
        "nominal",
        ["uncertanty.lift=0.9"],
        ["uncertanty: unknown key; did you mean 'uncertainty'?"],
    ),
    "misspelt key": (
        "nominal",
        ["uncertainty.lfit=0.9"],
        ["uncertainty.lfit: unknown key; did you mean 'lift'?"],
    ),
    "misspelt vehicle key": (
        "nominal",
        ["vehicle.propulsion.T_maxN=1"],
        ["vehicle.propulsion.T_maxN: unknown key; did you mean 'T_max_N'?"],
    ),
    "alpha limits reversed": (
        "nominal",
        ["guidance.alpha_limits_deg=[15,-5]"],
        ["guidance.alpha_limits_deg = [15, -5]: the low limit must be below the high one"],
    ),
    "alpha limits equal": (
        "nominal",
        ["guidance.alpha_limits_deg=[5,5]"],
        ["guidance.alpha_limits_deg = [5, 5]: the low limit"],
    ),
    "throttle limits reversed": (
        "nominal",
        ["guidance.throttle_limits=[1,0]"],
        ["guidance.throttle_limits = [1, 0]: the low limit"],
    ),
    "K_F limits reversed": (
        "nominal",
        ["mpc.K_F_limits=[2,0.5]"],
        ["mpc.K_F_limits = [2, 0.5]: the low limit"],
    ),
}


def _one_line_exit_2(args, out, words):
    result = runner.invoke(app, [*args, "--out", str(out)])
    assert result.exit_code == 2, result.output
    message = result.stderr.strip()
    assert len(message.splitlines()) == 1, message
    assert message.startswith("error: ") and "Traceback" not in result.output
    for word in words:
        assert word in message, message
    assert not out.exists()
    return message


@pytest.mark.parametrize("case", sorted(FILES))
def test_a_bad_file_is_one_line_exit_2_and_nothing_written(case, tmp_path):
    files, words = FILES[case]
    for name, content in files.items():
        if content is None:
            (tmp_path / name).mkdir()
        elif isinstance(content, bytes):
            (tmp_path / name).write_bytes(content)
        else:
            (tmp_path / name).write_text(content)
    message = _one_line_exit_2(["run", str(tmp_path / "bad.toml")], tmp_path / "out", words)
    if not any(".toml" in word for word in words):  # a mistake in the scenario file
        assert "bad.toml" in message


@pytest.mark.parametrize("case", sorted(SETS))
def test_a_bad_set_is_one_line_exit_2_and_nothing_written(case, tmp_path):
    source, sets, words = SETS[case]
    args = ["run", source, *[arg for value in sets for arg in ("--set", value)]]
    _one_line_exit_2(args, tmp_path / "out", words)


def test_a_folder_given_as_the_scenario_says_so(tmp_path):
    message = _one_line_exit_2(["run", str(tmp_path)], tmp_path / "out", [])
    assert message == f"error: {tmp_path}: is a folder, not a scenario file"


def test_an_unknown_key_suggests_only_close_keys_of_its_table():
    for make, message in (
        (lambda: Scenario(zzz=1), "Scenario: zzz: unknown key"),
        (
            lambda: Scenario(uncertanty={}),
            "Scenario: uncertanty: unknown key; did you mean 'uncertainty'?",
        ),
        (lambda: Scenario(run={"dt": 0.01}), "Scenario: run.dt: unknown key; did you mean 'dt_s'?"),
    ):
        with pytest.raises(ConfigError) as info:
            make()
        assert str(info.value) == message


def test_the_corpus_has_at_least_50_bad_inputs():
    assert len(FILES) + len(SETS) >= 50


# ------------------------------------------------------------------------- the Python API ---
def test_validate_scenario_catches_what_model_copy_skipped():
    sc, vehicle = load_scenario("nominal")
    assert validate_scenario(sc) == (sc, vehicle)
    lift_50 = sc.model_copy(
        update={"uncertainty": sc.uncertainty.model_copy(update={"lift": 50.0})}
    )
    with pytest.raises(ConfigError) as info:
        validate_scenario(lift_50)
    assert str(info.value) == (
        "scenario 'nominal': uncertainty.lift = 50.0: Input should be less than or equal to 10"
    )
    with pytest.raises(ConfigError, match=r"uncertainty\.lift = nan"):
        validate_scenario(sc.model_copy(update={"uncertainty": {"lift": float("nan")}}))
    with pytest.raises(ConfigError, match=r"forces\.gear"):
        validate_scenario(
            sc.model_copy(update={"forces": sc.forces.model_copy(update={"gear": False})})
        )
    broken = vehicle.model_copy(update={"mass": vehicle.mass.model_copy(update={"m_kg": -1.0})})
    with pytest.raises(ConfigError, match=r"mass\.m_kg = -1\.0"):
        validate_scenario(sc, broken)


def test_a_model_made_in_python_raises_config_error():
    for make in (
        lambda: Scenario(mass={"m_kg": -1}),
        lambda: MassOverride(m_kg=-1),
        lambda: Scenario.model_validate({"mass": {"m_kg": -1}}),
    ):
        with pytest.raises(ConfigError, match=r"m_kg = -1: Input should be greater than 0"):
            make()
    with pytest.raises(
        ConfigError,
        match=r"^Scenario: initial\.omega_deg_s: expects 3 values, "
        r"got 2; nope: unknown key$",
    ):
        Scenario(initial={"omega_deg_s": [0.0, 0.0]}, nope=1)


def test_models_still_copy_and_pickle():
    sc = override(load_scenario("nominal")[0], vehicle={"propulsion": {"T_max_N": 2.0e6}})
    assert pickle.loads(pickle.dumps(sc)) == sc == copy.deepcopy(sc) == copy.copy(sc)
    assert hash(sc) == hash(pickle.loads(pickle.dumps(sc)))


def test_overrides_may_be_a_mapping_or_pairs_and_name_no_cli_option():
    by_map, _ = load_scenario("nominal", overrides={"uncertainty.lift": 0.9})
    by_pairs, _ = load_scenario("nominal", [("uncertainty.lift", 0.9)])
    assert by_map == by_pairs and by_map.uncertainty.lift == 0.9
    for bad in ({"uncertainty.lift": 50.0}, {"": 1}, [("uncertainty.lift",)]):
        with pytest.raises(ConfigError) as info:
            load_scenario("nominal", bad)
        assert "--set" not in str(info.value)
    cli = runner.invoke(app, ["show-config", "nominal", "--set", "uncertainty.lift=50"])
    assert "with --set uncertainty.lift=50" in cli.stderr


# ------------------------------------------------------- a table merges over its defaults ---
def test_a_table_names_only_what_differs(tmp_path):
    (tmp_path / "sc.toml").write_text("[guidance.speed]\novershoot_pct = 5.0\n")
    default = Scenario().guidance.speed
    from_file = load_scenario(tmp_path / "sc.toml")[0].guidance.speed
    from_set = load_scenario("nominal", {"guidance.speed.rise_time_s": [15.0, 10.0]})[0]
    from_override = override(Scenario(), guidance={"height": {"overshoot_pct": 5.0}})
    from_model = Scenario(guidance={"speed": {"overshoot_pct": 5.0}}).guidance.speed
    assert from_file == from_model == default.model_copy(update={"overshoot_pct": 5.0})
    assert from_set.guidance.speed.V_mps == default.V_mps
    assert from_set.guidance.speed.rise_time_s == (15.0, 10.0)
    assert from_override.guidance.height.V_mps == Scenario().guidance.height.V_mps
    result = runner.invoke(
        app, ["show-config", "nominal", "--set", "guidance.speed.rise_time_s=[15,10]"]
    )
    assert result.exit_code == 0, result.output


# ---------------------------------------------------------------------- vehicle overrides ---
def test_vehicle_keys_are_set_from_a_scenario_or_the_command_line(tmp_path):
    (tmp_path / "heavy.toml").write_text("[mass]\nm_kg = 200000.0\n")
    (tmp_path / "sc.toml").write_text('vehicle = "heavy.toml"\n')
    sc, vehicle = load_scenario(tmp_path / "sc.toml", {"vehicle.propulsion.T_max_N": 2.5e6})
    assert sc.vehicle.base == str((tmp_path / "heavy.toml").resolve())  # kept absolute
    assert vehicle.mass.m_kg == 200000.0 and vehicle.propulsion.T_max_N == 2.5e6
    assert load_vehicle(sc.vehicle) == vehicle
    (tmp_path / "table.toml").write_text(
        '[vehicle]\nbase = "heavy.toml"\n[vehicle.actuators.elevator]\nmax_deg = 20.0\n'
    )
    _, table = load_scenario(tmp_path / "table.toml")
    assert table.mass.m_kg == 200000.0 and table.actuators.elevator.max_deg == 20.0
    assert table.actuators.elevator.tau_s == load_vehicle().actuators.elevator.tau_s
    shown = runner.invoke(
        app, ["show-config", "nominal", "--set", "vehicle.propulsion.T_max_N=2.5e6", "--vehicle"]
    )
    assert "T_max_N = 2500000.0" in shown.stdout


def test_gear_off_is_allowed_above_the_runway_or_without_gravity():
    assert not load_scenario("nesc-case-2")[0].forces.gear
    for overrides in (
        {"forces.gear": False, "forces.gravity": False},
        {"forces.gear": False, "initial.H_m": 100.0, "initial.V_mps": 100.0},
    ):
        load_scenario("open-loop-takeoff", overrides)


# ------------------------------------------------------------------------- property based ---
def _paths(model: type[BaseModel], prefix: str = "") -> list[str]:
    """Every dotted key of ``model`` (tables and values)."""
    paths = []
    for name, field in model.model_fields.items():
        paths.append(prefix + name)
        for kind in (field.annotation, *getattr(field.annotation, "__args__", ())):
            if isinstance(kind, type) and issubclass(kind, BaseModel):
                paths += _paths(kind, f"{prefix}{name}.")
    return paths


PATHS = sorted(set(_paths(Scenario)) | set(_paths(Vehicle, "vehicle.")))
PART = st.sampled_from(sorted({p for path in PATHS for p in path.split(".")})) | st.text(max_size=6)
KEY = st.sampled_from(PATHS) | st.lists(PART, min_size=1, max_size=4).map(".".join)
LEAF = (
    st.none()
    | st.booleans()
    | st.integers()
    | st.floats()
    | st.floats(min_value=0.0, max_value=1.0)
    | st.sampled_from([10**400, 1e308, -1e308, 5e-324, -0.0, 2.0, 100.0])
    | st.text(max_size=8)
    | st.sampled_from(["default", "closed-loop", "mpc", "t_s"])
)
VALUE = st.recursive(
    LEAF,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(PART, inner, max_size=4),
    max_leaves=8,
)
PLAUSIBLE = st.tuples(st.sampled_from(PATHS), st.floats(0.1, 1.0) | st.booleans())
PAIRS = st.lists(st.tuples(KEY, VALUE) | PLAUSIBLE, max_size=3)


def _nested(pairs):
    """Dotted (key, value) pairs as nested tables."""
    sections = {}
    for key, value in pairs:
        for part in reversed(key.split(".")):
            value = {part: value}
        sections = merge_tables(sections, value)
    return sections


def _valid_or_one_line(make):
    try:
        result = make()
    except ConfigError as exc:
        assert str(exc) and len(str(exc).splitlines()) == 1
        event("ConfigError")
    else:
        assert isinstance(result, Scenario)
        event("valid")


@settings(max_examples=200, deadline=None)
@given(PAIRS)
def test_any_override_is_a_scenario_or_one_config_error(pairs):
    _valid_or_one_line(lambda: load_scenario("nominal", overrides=pairs)[0])


BASE = load_scenario("nominal")[0]


@settings(max_examples=200, deadline=None)
@given(PAIRS)
def test_any_section_override_is_a_scenario_or_one_config_error(pairs):
    _valid_or_one_line(lambda: validate_scenario(override(BASE, **_nested(pairs)))[0])


@pytest.mark.parametrize("bad", [[None], [1, 2], [(1,)]])
def test_a_user_table_that_is_not_a_table_is_one_config_error(bad):
    """Found by hypothesis: a list that is not (name, value) pairs raised a TypeError."""
    scenario, _ = load_scenario("nominal")
    with pytest.raises(ConfigError, match="expects a table of name = value"):
        override(scenario, control={"user": {"memory": bad}})
