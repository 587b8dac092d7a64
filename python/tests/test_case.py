"""amcd.Case: case-file keys as keyword arguments and attributes, errors naming the key."""

import copy

import pytest

import amcd


def test_keywords_and_attributes_use_case_file_keys(run_cli):
    case = amcd.Case(axial_warp=0.004, kaa=6000, integrator="rk4", substeps=2, fix_radial=True)
    assert case.axial_warp == pytest.approx(0.004, rel=1e-15)
    assert case.kaa == 6000.0
    assert case.integrator == "rk4"
    assert case.substeps == 2
    assert case.fix_radial is True
    case.kar = 30.0
    assert case.kar == 30.0
    assert case.get("kar") == 30.0
    # Every key the CLI documents is a key here, and every numeric key has its option.
    help_text = run_cli("simulate", "--help", check_status=0).stdout
    for key in amcd.case_keys():
        if key != "warp_harmonics":
            assert "--" + key.replace("_", "-") in help_text, key
    assert set(amcd.case_keys()) | {"controller"} == set(case.to_dict())
    assert "kar=30" in repr(case)


def test_bad_keys_and_values_raise_value_error_naming_the_key():
    case = amcd.Case()
    with pytest.raises(ValueError, match="kaa"):
        case.kaa = -1.0
    with pytest.raises(ValueError, match="kaa"):
        case.kaa = "fast"
    with pytest.raises(ValueError, match="no_such_key"):
        case.no_such_key = 1.0
    with pytest.raises(ValueError, match="no_such_key"):
        amcd.Case(no_such_key=1.0)
    with pytest.raises(ValueError, match="dt"):
        amcd.Case(dt=0.0)
    with pytest.raises(ValueError, match="integrator"):
        case.integrator = "euler"
    with pytest.raises(ValueError, match="substeps"):
        case.substeps = 0
    with pytest.raises(ValueError, match="trig"):
        case.trig = "fast"
    with pytest.raises(ValueError, match="trig"):
        case.trig = 1
    with pytest.raises(ValueError, match="fix_radial"):
        case.fix_radial = "yes"
    with pytest.raises(ValueError, match="warp_harmonics"):
        case.warp_harmonics = [(9, 0.001, 0.0)]
    with pytest.raises(AttributeError, match="no_such_key"):
        case.no_such_key
    # A failed assignment leaves the case as it was.
    assert case.kaa == amcd.Case().kaa
    assert case.integrator == "ab2"
    assert case.warp_harmonics == []


def test_trig_chooses_the_warps_sin_cos():
    case = amcd.Case(trig="polynomial", rpm_final=60, dt=0.002, print_interval=1)
    assert case.trig == "polynomial"
    assert amcd.Case().trig == "polynomial"  # the default
    assert amcd.Case(trig="library").trig == "library"
    polynomial = amcd.simulate(case)
    case.trig = "library"
    library = amcd.simulate(case)
    # The two differ by rounding only.
    assert polynomial.intervals["GPPP"] == pytest.approx(library.intervals["GPPP"], rel=1e-12, abs=1e-15)


def test_warp_harmonics_round_trip():
    case = amcd.Case(warp_harmonics=[(3, 0.001, 45.0), [4, -0.0005, 0]])
    got = case.warp_harmonics
    assert [h[0] for h in got] == [3, 4]
    assert got[0][1] == pytest.approx(0.001, rel=1e-14) and got[0][2] == pytest.approx(45.0, rel=1e-14)
    case.warp_harmonics = []
    assert case.warp_harmonics == []


def test_general_set_point_applies_before_station_set_points():
    case = amcd.Case(set_point_a=0.02, set_point=0.03)
    assert case.set_point_a == pytest.approx(0.02, rel=1e-14)
    assert case.set_point_b == pytest.approx(0.03, rel=1e-14)


def test_config_file_then_keywords(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text('kaa = 6100.0\nintegrator = "rk4"\nrpm_final = 200\n')
    case = amcd.Case(config=str(path), rpm_final=150)
    assert case.kaa == 6100.0 and case.integrator == "rk4" and case.rpm_final == 150.0
    bad = tmp_path / "bad.toml"
    bad.write_text("kaa = -5\n")
    with pytest.raises(ValueError, match="kaa"):
        amcd.Case(config=str(bad))
    with pytest.raises(ValueError, match="missing.toml"):
        amcd.Case(config=str(tmp_path / "missing.toml"))


def test_copies_are_independent():
    case = amcd.Case(kaa=6000)
    other = copy.deepcopy(case)
    other.kaa = 7000
    assert case.kaa == 6000 and other.kaa == 7000
    assert case.copy().kaa == 6000


def test_controller_tables_and_block_fields_by_name():
    """A case file's [controller] tables reach the module; block fields by name; the run changes."""
    import pathlib
    study = pathlib.Path(__file__).resolve().parents[2] / "experiments" / "controllers"
    case = amcd.Case(config=str(study / "zero_power.toml"), spin_torque=0.0, duration=20.0)
    assert case.get("axial.zero_power.gain") == pytest.approx(0.012, rel=1e-12)  # in/(A*s)
    result = amcd.simulate(case)
    assert result.intervals["GPBAR"][-1] == pytest.approx(0.0465, rel=0.02)  # the zero-power gap, in
    assert result.intervals["CRBAR"][-1] < 1.0  # A
    case.set("axial.zero_power.gain", 0.0005)  # slower: not settled after 20 s
    slow = amcd.simulate(case)
    assert abs(slow.intervals["GPBAR"][-1] - 0.0465) > 0.002
    with pytest.raises(ValueError, match="axial.notch.frequency"):
        case.set("axial.notch.frequency", 30.0)  # no notch block in this case
    with pytest.raises(ValueError, match="controller table"):
        amcd.Case().set("axial.pd.kp", 5000.0)


def test_set_controller_from_toml_text():
    """A controller built in Python from TOML text: a notch ahead of the PD; bad tables raise."""
    case = amcd.Case(rpm_final=50.0, print_interval=5.0)
    plain = amcd.simulate(case)
    case.set_controller("""
[controller.axial]
[[controller.axial.block]]
type = "notch"
frequency = 80.0
width = 10.0
depth = 20.0
[[controller.axial.block]]
type = "pd"
""")
    assert "axial.notch.frequency" in case.controller_parameters
    assert case.get("axial.notch.frequency") == 80.0
    assert case.get("axial.pd.kp") == case.kaa  # left out: the case's KAA
    notched = amcd.simulate(case)
    assert notched.status == "completed"
    assert notched.intervals["GPRMS"][-1] != plain.intervals["GPRMS"][-1]
    case.clear_controller()
    assert case.controller_parameters == []
    again = amcd.simulate(case)
    assert list(again.intervals["GPRMS"]) == list(plain.intervals["GPRMS"])
    with pytest.raises(ValueError, match="controller:3"):
        case.set_controller("[controller.axial]\n[[controller.axial.block]]\ntype = \"wobble\"\n")
    with pytest.raises(ValueError, match="only"):
        case.set_controller("kaa = 3\n")


def test_warp_harmonic_is_the_case_files_key_too():
    # Case files and the command line name it warp_harmonic (--warp-harmonic); both spellings work.
    a = amcd.Case(warp_harmonic=[[3, 0.001, 0.0]])
    b = amcd.Case(warp_harmonics=[[3, 0.001, 0.0]])
    assert a.warp_harmonics == b.warp_harmonics == [(3, 0.001, 0.0)]
    assert a.warp_harmonic == a.warp_harmonics
