"""``--set PATH=VALUE`` overrides: parsing, schema-checked paths, located errors, and the same
model as a file that says the same (the file is the reference)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.cli import main
from fgs_verify.errors import SpecError
from fgs_verify.spec import load_model
from fgs_verify.spec.overrides import Override, apply_overrides, parse_set
from fgs_verify.spec.yaml_source import load_yaml

REPO = Path(__file__).resolve().parents[1]
GIGABIT = REPO / "models" / "gigabit.yaml"
ARW_LINE = "    arw_deg_per_sqrt_h: 0.002 "


def _yaml_float(x: float) -> str:
    """``repr`` as YAML 1.1 reads a float (it needs a dot before an exponent)."""
    text = repr(float(x))
    mant, e, exp = text.partition("e")
    return f"{mant}.0e{exp}" if e and "." not in mant else text


def _variant(tmp_path: Path, old: str, new: str, name: str = "variant.yaml") -> Path:
    text = GIGABIT.read_text()
    assert text.count(old) == 1, old
    out = tmp_path / name
    out.write_text(text.replace(old, new))
    return out


@pytest.mark.parametrize("text, path, value", [
    ("sensors.gyro.arw_deg_per_sqrt_h=0.0005", ("sensors", "gyro", "arw_deg_per_sqrt_h"),
     0.0005),
    ("sensors.gyro.arw_deg_per_sqrt_h=5e-4", ("sensors", "gyro", "arw_deg_per_sqrt_h"), 5e-4),
    ("sensors.fsc.cameras.0.centroid_noise_arcsec = 0.02",
     ("sensors", "fsc", "cameras", 0, "centroid_noise_arcsec"), 0.02),
    ("a.b=true", ("a", "b"), True),
    ("a=[1, 2]", ("a",), [1, 2]),
    ("fsm.natural_frequency_scale={factor: 2, direction: divide}",
     ("fsm", "natural_frequency_scale"), {"factor": 2, "direction": "divide"}),
    ("control.default_controller=pid", ("control", "default_controller"), "pid"),
])
def test_parse_set_reads_yaml_values(text, path, value):
    ov = parse_set(text)
    assert ov.path == path
    assert ov.value == value and type(ov.value) is type(value)


@pytest.mark.parametrize("text, needle", [
    ("sensors.gyro.arw_deg_per_sqrt_h", "expected PATH=VALUE"),
    ("sensors..gyro=1", "invalid path"),
    ("=1", "invalid path"),
    ("a=[1,", "not valid YAML"),
])
def test_malformed_set_is_a_command_line_error(text, needle):
    with pytest.raises(SpecError) as exc:
        parse_set(text)
    issue = exc.value.issues[0]
    assert issue.path.startswith("--set") and issue.line == 0
    assert needle in issue.message


@settings(max_examples=25, deadline=None)
@given(arw=st.floats(min_value=0.0, max_value=0.01, allow_nan=False),
       noise=st.floats(min_value=0.0, max_value=0.1, allow_nan=False))
def test_override_equals_the_file_that_says_the_same(tmp_path_factory, arw, noise):
    tmp = tmp_path_factory.mktemp("ov")
    text = GIGABIT.read_text()
    text = text.replace(ARW_LINE, f"    arw_deg_per_sqrt_h: {_yaml_float(arw)} ")
    text = text.replace("- {name: FSC2, centroid_noise_arcsec: 0.017}",
                        f"- {{name: FSC2, centroid_noise_arcsec: {_yaml_float(noise)}}}")
    (tmp / "m.yaml").write_text(text)
    by_file = load_model(tmp / "m.yaml").spec
    by_set = load_model(GIGABIT, overrides=[
        parse_set(f"sensors.gyro.arw_deg_per_sqrt_h={arw!r}"),
        parse_set(f"sensors.fsc.cameras.1.centroid_noise_arcsec={noise!r}")]).spec
    assert by_set == by_file
    assert by_set.sensors.fsc.cameras[0].centroid_noise_arcsec == 0.017


def test_apply_overrides_leaves_the_document_alone():
    doc = load_yaml(GIGABIT)
    new = apply_overrides(doc, [parse_set("sensors.gyro.rate_hz=200.0")])
    assert doc.data["sensors"]["gyro"]["rate_hz"] == 300.0
    assert new.data["sensors"]["gyro"]["rate_hz"] == 200.0
    assert ("sensors", "gyro", "rate_hz") not in new.locations
    assert new.locations[("sensors", "gyro", "arw_deg_per_sqrt_h")] == \
        doc.locations[("sensors", "gyro", "arw_deg_per_sqrt_h")]


def test_later_override_wins():
    spec = load_model(GIGABIT, overrides=[parse_set("sensors.fsc.latency_s=0.02"),
                                          parse_set("sensors.fsc.latency_s=0.03")]).spec
    assert spec.sensors.fsc.latency_s == 0.03


def test_optional_section_absent_from_the_file_can_be_set(tmp_path):
    path = _variant(tmp_path, "  natural_frequency_scale: {factor: 1.5, direction: multiply}\n",
                    "")
    assert load_model(path).spec.fsm.effective_natural_frequency_rad_s == (700.0, 700.0)
    spec = load_model(path, overrides=[parse_set("fsm.natural_frequency_scale.factor=2.0")]).spec
    assert spec.fsm.effective_natural_frequency_rad_s == (1400.0, 1400.0)


@pytest.mark.parametrize("text, needle", [
    ("sensors.gyro.arw_deg_per_sqr_h=1", "did you mean 'arw_deg_per_sqrt_h'"),
    ("sensor.gyro.rate_hz=1", "did you mean 'sensors'"),
    ("sensors.gyro.arw=1", "did you mean 'arw_deg_per_sqrt_h'"),
    ("sensors.fsc.cameras.name=x", "is a list"),
    ("sensors.gyro.rate_hz.x=1", "single value"),
    ("sensors.fsc.cameras.5.centroid_noise_arcsec=0.1", "index 5 out of range"),
])
def test_bad_path_names_the_close_matches(text, needle):
    with pytest.raises(SpecError) as exc:
        load_model(GIGABIT, overrides=[parse_set(text)])
    issue = exc.value.issues[0]
    assert issue.path == "--set " + text.split("=")[0] and issue.line == 0
    assert needle in issue.message


@pytest.mark.parametrize("path, value, old", [
    ("sensors.gyro.arw_deg_per_sqrt_h", "-0.001", ARW_LINE),
    ("sensors.gyro.arw_deg_per_sqrt_h", "fast", ARW_LINE),
    ("sensors.fsc.exposure_s", "0.2", "    exposure_s: 0.05 "),
    ("fsm.range_reading", "both", "  range_reading: plus_minus"),
])
def test_bad_value_gets_the_message_a_file_gets(tmp_path, path, value, old):
    key = path.rsplit(".", 1)[1]
    indent = old[:len(old) - len(old.lstrip())]
    bad = _variant(tmp_path, old, f"{indent}{key}: {value} ")
    with pytest.raises(SpecError) as from_file:
        load_model(bad)
    with pytest.raises(SpecError) as from_set:
        load_model(GIGABIT, overrides=[parse_set(f"{path}={value}")])
    f_issue, s_issue = from_file.value.issues[0], from_set.value.issues[0]
    assert f_issue.path == str(bad) and f_issue.line > 0
    assert s_issue.path == f"--set {path}" and s_issue.line == 0
    assert s_issue.message.startswith(f_issue.message)


def _sim_args(*extra: str) -> list[str]:
    return ["simulate", "--model", str(GIGABIT), "--duration", "12", "--settle", "2",
            "--controller", "lqr", "--sensors", "fsc+gyro", "--seed", "3", "--json", *extra]


def test_simulate_with_set_equals_simulate_of_the_edited_file(tmp_path, capsys):
    edited = _variant(tmp_path, ARW_LINE, "    arw_deg_per_sqrt_h: 0.0005 ")
    assert main(_sim_args("--set", "sensors.gyro.arw_deg_per_sqrt_h=0.0005")) == 0
    with_set = json.loads(capsys.readouterr().out)
    args = _sim_args()
    args[2] = str(edited)
    assert main(args) == 0
    with_file = json.loads(capsys.readouterr().out)
    assert with_set["overrides"] == [{"path": "sensors.gyro.arw_deg_per_sqrt_h",
                                      "value": 0.0005}]
    assert with_file["overrides"] == []
    assert with_set["metrics"] == with_file["metrics"]


def test_compare_records_overrides(capsys):
    args = ["compare", "--model", str(GIGABIT), "--duration", "5", "--settle", "1",
            "--sensors", "ideal", "--json", "--set", "fsm.natural_frequency_scale.factor=1.2"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["overrides"] == [{"path": "fsm.natural_frequency_scale.factor", "value": 1.2}]
    assert set(out["controllers"]) == {"p", "pid", "lqr"}


@pytest.mark.parametrize("setting, needle", [
    ("sensors.gyro.arw_deg_per_sqr_h=0.001", "did you mean 'arw_deg_per_sqrt_h'"),
    ("sensors.gyro.arw_deg_per_sqrt_h=-1", "arw_deg_per_sqrt_h"),
])
def test_simulate_bad_set_exits_2(capsys, setting, needle):
    assert main(_sim_args("--set", setting)) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"--set {setting.split('=')[0]}: error:") and needle in err
    assert "Traceback" not in err


def test_optics_set_agrees_with_the_aperture_option(capsys):
    base = ["optics", "psf", "--model", str(GIGABIT), "--wavelength-nm", "500", "--json"]
    assert main([*base, "--set", "telescope.aperture_diameter_m=1.3"]) == 0
    by_set = json.loads(capsys.readouterr().out)
    assert main([*base, "--aperture-m", "1.3"]) == 0
    by_option = json.loads(capsys.readouterr().out)
    assert by_set["overrides"] == [{"path": "telescope.aperture_diameter_m", "value": 1.3}]
    assert by_set["fwhm_arcsec"] == by_option["fwhm_arcsec"]
    assert by_set["aperture_m"] == 1.3


def test_run_set_applies_to_the_cases_models_and_is_recorded(tmp_path, capsys):
    from verify_builders import copy_shipped_project

    proj = copy_shipped_project(tmp_path / "proj")
    outs = {}
    for name, sets in (("base", []), ("set", ["--set", "telescope.focal_length_m=31.022"])):
        out = tmp_path / name
        main(["--project", str(proj), "run", "--out", str(out), "--only", "VC-OTA-020-01",
              "--format", "json", *sets])
        outs[name] = json.loads((out / "results.json").read_text())
    capsys.readouterr()
    fov = {k: v["cases"][0]["value"] for k, v in outs.items()}
    # the FOV of a fixed detector scales as 1 / f^2: twice the focal length, a quarter
    assert fov["set"] == pytest.approx(fov["base"] / 4.0, rel=1e-9)
    assert outs["set"]["provenance"]["options"]["overrides"] == [
        {"path": "telescope.focal_length_m", "value": 31.022}]
    assert outs["base"]["provenance"]["options"]["overrides"] == []


def test_run_bad_set_exits_2_and_writes_nothing(tmp_path, capsys):
    from verify_builders import copy_shipped_project

    proj = copy_shipped_project(tmp_path / "proj")
    out = tmp_path / "out"
    code = main(["--project", str(proj), "run", "--out", str(out), "--set",
                 "telescope.focal_lenght_m=10"])
    assert code == 2 and not out.exists()
    assert "did you mean 'focal_length_m'" in capsys.readouterr().err


def test_override_dataclass_json_form():
    ov = Override(("sensors", "fsc", "cameras", 0, "name"), "A")
    assert ov.path_text == "sensors.fsc.cameras.0.name"
    assert ov.to_json() == {"path": "sensors.fsc.cameras.0.name", "value": "A"}
