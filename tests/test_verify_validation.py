"""Validation of requirement / case files: every rule, located, all problems in one pass."""

from __future__ import annotations

import re

import pytest

from fgs_verify.cli import main
from fgs_verify.verify import load_project

from verify_builders import empty_project, requirement, sim_case, write


def issues_of(root):
    return [i.format() for i in load_project(root).issues]


def errors_of(root):
    return [i.format() for i in load_project(root).errors]


@pytest.fixture
def proj(tmp_path):
    root = empty_project(tmp_path)
    write(root / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(root / "verification" / "VC-FGS-010-01.yaml", sim_case("VC-FGS-010-01", "[GB-FGS-010]"))
    return root


def test_valid_project_has_no_issues(proj):
    assert issues_of(proj) == []


def test_duplicate_requirement_id_names_both_files(proj):
    write(proj / "requirements" / "GB-FGS-011.yaml", requirement("GB-FGS-010"))
    errs = errors_of(proj)
    dup = [e for e in errs if "duplicate requirement id 'GB-FGS-010'" in e]
    assert len(dup) == 1
    assert dup[0].startswith(f"{proj}/requirements/GB-FGS-011.yaml:1:5: error:")
    assert f"{proj}/requirements/GB-FGS-010.yaml:1:5" in dup[0]
    # and the file name does not match the id
    assert any("does not match the file name 'GB-FGS-011.yaml'" in e for e in errs)


def test_duplicate_case_id_names_both_files(proj):
    write(proj / "verification" / "VC-FGS-010-02.yaml", sim_case("VC-FGS-010-01", "[GB-FGS-010]"))
    dup = [e for e in errors_of(proj) if "duplicate case id" in e]
    assert len(dup) == 1 and "VC-FGS-010-01.yaml:1:5" in dup[0]


def test_link_to_unknown_requirement_suggests_close_match(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml", sim_case("VC-FGS-010-01", "[GB-FGS-01]"))
    errs = errors_of(proj)
    assert len(errs) == 1
    assert re.match(rf"{proj}/verification/VC-FGS-010-01.yaml:3:12: error: link to unknown "
                    r"requirement 'GB-FGS-01'; did you mean 'GB-FGS-010'\?", errs[0])


def test_link_to_unknown_criterion_lists_criteria(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", '["GB-FGS-010#nope"]'))
    errs = errors_of(proj)
    assert len(errs) == 1 and "no criterion 'nope'; its criteria: GB-FGS-010#main" in errs[0]


def test_parent_cycle_is_reported_once_with_the_path(proj):
    reqs = proj / "requirements"
    write(reqs / "GB-FGS-010.yaml", requirement("GB-FGS-010", parents="[GB-FGS-020]"))
    write(reqs / "GB-FGS-020.yaml", requirement("GB-FGS-020", parents="[GB-FGS-010]"))
    cycles = [e for e in errors_of(proj) if "parent cycle" in e]
    assert len(cycles) == 1
    assert "GB-FGS-010 -> GB-FGS-020 -> GB-FGS-010" in cycles[0]


def test_self_parent_is_a_cycle(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", parents="[GB-FGS-010]"))
    assert any("parent cycle: GB-FGS-010 -> GB-FGS-010" in e for e in errors_of(proj))


def test_unknown_parent(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010", parents="[SCI-A-1]"))
    errs = errors_of(proj)
    assert len(errs) == 1 and "unknown parent 'SCI-A-1'" in errs[0] and "SCI-A-01" in errs[0]


def test_unknown_field_is_located(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", extra="colour: red\n"))
    errs = errors_of(proj)
    assert len(errs) == 1
    line = next(i for i, t in enumerate(
        (proj / "requirements" / "GB-FGS-010.yaml").read_text().splitlines(), 1)
        if t.startswith("colour"))
    assert errs[0].startswith(f"{proj}/requirements/GB-FGS-010.yaml:{line}:")
    assert "unknown field 'colour'" in errs[0]


def test_bad_id(proj):
    write(proj / "requirements" / "gb-fgs-1.yaml", requirement("gb-fgs-1"))
    errs = errors_of(proj)
    assert any("gb-fgs-1.yaml:1:5: error: field 'id'" in e and "pattern" in e for e in errs)


def test_unknown_metric_lists_close_matches(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", metric="los_residual_sdt"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", metric="los_residual_sdt"))
    errs = errors_of(proj)
    assert any("VC-FGS-010-01.yaml:12:9: error: unknown metric 'los_residual_sdt'; did you "
               "mean 'los_residual_std'" in e for e in errs), errs


def test_threshold_unit_that_does_not_fit_the_metric(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", threshold="0.03 m"))
    errs = errors_of(proj)
    assert len(errs) == 1
    assert re.search(r"GB-FGS-010.yaml:10:16: error: threshold '0.03 m' \(length\) does not "
                     r"convert to the metric's unit 'mas'", errs[0])


def test_unparseable_unit(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", threshold="0.03 arcsecs_x"))
    errs = errors_of(proj)
    assert len(errs) == 1 and "cannot parse quantity" in errs[0]


def test_yaml_syntax_error_is_located(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml", "id: GB-FGS-010\ntitle: [unclosed\n")
    errs = errors_of(proj)
    assert any(e.startswith(f"{proj}/requirements/GB-FGS-010.yaml:3:1: error: YAML syntax")
               for e in errs), errs


def test_unsafe_yaml_tag_is_rejected(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          "id: !!python/object/apply:os.system ['echo hi']\n")
    errs = errors_of(proj)
    assert any("GB-FGS-010.yaml:1:5: error: unsafe or unknown YAML tag" in e for e in errs)


def test_duplicate_yaml_key(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010").replace("method: analysis", "method: analysis\nmethod: test"))
    assert any("duplicate key 'method'" in e for e in errors_of(proj))


def test_condition_errors_are_located_in_the_file_that_set_them(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010", conditions="{}"))
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", extra="conditions: {axis: z}\n"))
    errs = errors_of(proj)
    assert any("VC-FGS-010-01.yaml:14:20: error: field 'conditions.axis'" in e
               for e in errs), errs


def test_conflicting_conditions_between_case_and_criterion(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", extra="conditions: {axis: x}\n"))
    errs = errors_of(proj)
    assert len(errs) == 1 and "condition 'axis' = 'x' contradicts" in errs[0]


def test_unknown_condition_key_in_a_requirement(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", conditions="{axes: x}"))
    errs = errors_of(proj)
    assert any("GB-FGS-010.yaml:11:24: error: unknown condition 'axes' for metric "
               "los_residual_std (known: axis, min_window_s)" in e for e in errs), errs
    assert len(errs) == 1   # not repeated by the case that links the criterion


def test_sim_metric_without_scenario_fields(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml", """
        id: VC-FGS-010-01
        title: no scenario details
        verifies: [GB-FGS-010]
        scenario: {model: superbit}
        metric: los_residual_std
        """)
    errs = errors_of(proj)
    assert {e.split("scenario.")[1] for e in errs if "scenario." in e} == {
        "controller is missing", "sensors is missing", "duration_s is missing"}


def test_unknown_model_lists_available(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", model="gigabyte"))
    errs = errors_of(proj)
    assert len(errs) == 1 and "model 'gigabyte' not found" in errs[0] and "superbit" in errs[0]


def test_warnings_requirement_without_case_and_unlinked_case(proj):
    write(proj / "requirements" / "GB-FGS-020.yaml", requirement("GB-FGS-020"))
    write(proj / "verification" / "VC-FGS-010-02.yaml", sim_case("VC-FGS-010-02", "[]"))
    project = load_project(proj)
    assert project.errors == []
    warns = [w.format() for w in project.warnings]
    assert any("GB-FGS-020.yaml:1:5: warning: requirement GB-FGS-020 has no verification case"
               in w for w in warns)
    assert any("VC-FGS-010-02.yaml:3:11: warning: case VC-FGS-010-02 is linked to no "
               "requirement" in w for w in warns)


def test_all_problems_in_one_pass(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", threshold="3 kg", extra="colour: red\n"))
    write(proj / "requirements" / "GB-FGS-020.yaml", "id: [unclosed\n")
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010, GB-OTA-999]"))
    errs = errors_of(proj)
    assert any("GB-FGS-020.yaml" in e and "YAML syntax" in e for e in errs)
    assert any("unknown field 'colour'" in e for e in errs)
    assert any("GB-OTA-999" in e for e in errs)
    assert len(errs) >= 3


def test_validate_command_exit_codes(proj, capsys):
    assert main(["--project", str(proj), "validate"]) == 0
    write(proj / "requirements" / "GB-FGS-020.yaml", requirement("GB-FGS-020"))
    assert main(["--project", str(proj), "validate"]) == 0          # a warning only
    assert main(["--project", str(proj), "validate", "--strict"]) == 2
    write(proj / "requirements" / "GB-FGS-020.yaml", requirement("GB-FGS-020", threshold="1 kg"))
    assert main(["--project", str(proj), "validate"]) == 2
    err = capsys.readouterr().err
    assert re.search(r"GB-FGS-020.yaml:\d+:\d+: error: threshold '1 kg'", err)


def test_run_on_invalid_input_writes_nothing(proj, tmp_path, capsys):
    write(proj / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010", extra="bad: 1\n"))
    out = tmp_path / "out"
    assert main(["--project", str(proj), "run", "--out", str(out)]) == 2
    assert not out.exists()
    assert "unknown field 'bad'" in capsys.readouterr().err


def test_shipped_project_is_valid():
    from verify_builders import REPO

    project = load_project(REPO)
    assert [i.format() for i in project.issues] == []
    assert set(project.requirements) == {"GB-OTA-010", "GB-OTA-020", "GB-OTA-030", "GB-OTA-050",
                                         "GB-OTA-060", "GB-OTA-070", "GB-FGS-010", "GB-FGS-020"}
    assert len(project.requirements["GB-OTA-050"].spec.criteria) == 4


BAD_INPUTS = {
    "duplicate id": ("requirements/GB-FGS-011.yaml", requirement("GB-FGS-010"),
                     "duplicate requirement id"),
    "unknown link": ("verification/VC-FGS-010-02.yaml", sim_case("VC-FGS-010-02", "[GB-X-1]"),
                     "link to unknown requirement"),
    "parent cycle": ("requirements/GB-FGS-020.yaml",
                     requirement("GB-FGS-020", parents="[GB-FGS-020]"), "parent cycle"),
    "unknown field": ("requirements/GB-FGS-020.yaml", requirement("GB-FGS-020", extra="x: 1\n"),
                      "unknown field 'x'"),
    "bad id": ("requirements/GB_FGS.yaml", requirement("GB_FGS"), "field 'id'"),
    "unknown metric": ("requirements/GB-FGS-020.yaml",
                       requirement("GB-FGS-020", metric="strehl"), "unknown metric 'strehl'"),
    "bad unit": ("requirements/GB-FGS-020.yaml", requirement("GB-FGS-020", threshold="2 K"),
                 "does not convert"),
    "yaml syntax": ("requirements/GB-FGS-020.yaml", "id: GB-FGS-020\n  title: x\n",
                    "YAML syntax error"),
    "unsafe tag": ("verification/VC-FGS-010-02.yaml", "id: !!python/name:os.system\n",
                   "unsafe or unknown YAML tag"),
}


@pytest.mark.parametrize("rule", sorted(BAD_INPUTS))
def test_each_rule_exits_2_with_location_and_writes_nothing(proj, tmp_path, capsys, rule):
    rel, text, message = BAD_INPUTS[rule]
    write(proj / rel, text)
    out = tmp_path / "out"
    assert main(["--project", str(proj), "run", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert re.search(rf"{re.escape(str(proj / rel))}:\d+:\d+: error: .*{re.escape(message)}",
                     err), err
    assert not out.exists()
    assert "Traceback" not in err


# --- review fixes: one problem, one message (no knock-on errors on valid files) ---------------

def _throughput_project(proj):
    write(proj / "requirements" / "GB-OTA-070.yaml", requirement(
        "GB-OTA-070", metric="throughput_min", op=">", threshold="0.4",
        conditions="{band_nm: [300, 800], include_detector_qe: false}"))
    write(proj / "verification" / "VC-OTA-070-01.yaml", """
        id: VC-OTA-070-01
        title: throughput
        verifies: [GB-OTA-070]
        scenario: {model: superbit}
        metric: throughput_min
        """)
    assert errors_of(proj) == []
    return proj


@pytest.mark.parametrize("breakage", ["broken requirement", "unknown link", "unknown criterion"])
def test_an_unresolved_link_does_not_also_flag_the_case_conditions(proj, breakage):
    _throughput_project(proj)
    req = proj / "requirements" / "GB-OTA-070.yaml"
    case = proj / "verification" / "VC-OTA-070-01.yaml"
    if breakage == "broken requirement":
        req.write_text(req.read_text() + "colour: red\n")
    elif breakage == "unknown link":
        case.write_text(case.read_text().replace("[GB-OTA-070]", "[GB-OTA-07]"))
    else:
        case.write_text(case.read_text().replace("[GB-OTA-070]", "[GB-OTA-070#nope]"))
    errs = errors_of(proj)
    assert len(errs) == 1, errs
    assert "missing required field" not in errs[0]
    if breakage == "broken requirement":
        assert "GB-OTA-070.yaml" in errs[0] and "unknown field 'colour'" in errs[0]
    else:
        assert "VC-OTA-070-01.yaml:3:" in errs[0]


@pytest.mark.parametrize("threshold", ["0.4 kg", "0.4 furlongs"])
def test_a_bad_threshold_is_one_error_not_also_a_missing_case_warning(proj, threshold):
    _throughput_project(proj)
    req = proj / "requirements" / "GB-OTA-070.yaml"
    req.write_text(req.read_text().replace("threshold: 0.4", f"threshold: {threshold}"))
    project = load_project(proj)
    assert len(project.errors) == 1 and "GB-OTA-070.yaml:10:16" in project.errors[0].format()
    assert [w.format() for w in project.warnings] == []


def test_unknown_metric_in_a_case_is_not_also_a_missing_case_warning(proj):
    write(proj / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", metric="los_residual_sdt"))
    project = load_project(proj)
    assert len(project.errors) == 1 and "unknown metric" in project.errors[0].message
    assert project.warnings == []


def test_unparseable_threshold_message_says_what_is_valid(proj):
    write(proj / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", threshold="30 furlongs"))
    (err,) = errors_of(proj)
    assert "'furlongs' did not parse as unit" in err and "e.g. '0.03 arcsec'" in err
    assert "def_unit" not in err      # astropy's advice on Python custom units is cut
