"""Bad model files: exit status 2 and a located `path:line:col: error:` message, no traceback."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from fgs_verify.cli import main

LOC = re.compile(r"^(?P<path>[^\n]+?):(?P<line>\d+):(?P<col>\d+): error: (?P<msg>.+)$",
                 re.MULTILINE)


def _write_variant(tmp_path: Path, superbit_path: Path, old: str, new: str) -> Path:
    text = superbit_path.read_text()
    assert old in text, f"fixture text {old!r} not in the shipped model"
    out = tmp_path / "bad.yaml"
    out.write_text(text.replace(old, new, 1))
    return out


def _run(capsys, path: Path) -> tuple[int, str, list[re.Match]]:
    code = main(["model", "show", str(path)])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err, list(LOC.finditer(err))


def _line_of(path: Path, needle: str) -> int:
    if needle.startswith("\n"):  # a line that starts with the needle
        needle = needle[1:]
        for i, line in enumerate(path.read_text().splitlines(), start=1):
            if line.startswith(needle):
                return i
    for i, line in enumerate(path.read_text().splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(needle)


CASES = [
    # (old text, new text, expected message fragment, line needle)
    ("  cross_coupling: {x: -0.02, y: -0.02}         # A_x, A_y\n", "",
     "missing required field 'fsm.cross_coupling'", "\nfsm:"),
    ("damping_ratio: {x: 0.7, y: 0.7}", "damping_ratio: {x: -0.7, y: 0.7}",
     "fsm.damping_ratio.x", "damping_ratio"),
    ("range_mrad: 2.0", "range_mrad: \"two\"", "fsm.range_mrad", "range_mrad"),
    ("range_mrad: 2.0", "range_mrad: '2.0'", "valid number", "range_mrad"),
    ("range_reading: plus_minus", "range_reading: sideways", "fsm.range_reading",
     "range_reading: sideways"),
    ("  range_mrad: 2.0\n", "  range_mrad: 2.0\n  rnage_mrad: 3.0\n",
     "unknown field 'fsm.rnage_mrad'", "rnage_mrad"),
    ("name: superbit", "name: !!python/object/apply:os.system ['echo pwned']",
     "unsafe or unknown YAML tag", "name: !!python"),
    ("damping_ratio: {x: 0.7, y: 0.7}", "damping_ratio: {x: 0.7, y: 0.7",
     "YAML syntax error", None),
    ("  range_mrad: 2.0\n", "  range_mrad: 2.0\n  range_mrad: 1.0\n", "duplicate key 'range_mrad'",
     "range_mrad: 1.0"),
]


@pytest.mark.parametrize("old,new,fragment,needle", CASES)
def test_bad_model_file_is_located(tmp_path, capsys, superbit_path, old, new, fragment, needle):
    path = _write_variant(tmp_path, superbit_path, old, new)
    code, err, matches = _run(capsys, path)
    assert code == 2, err
    assert matches, f"no path:line:col diagnostic in {err!r}"
    hit = [m for m in matches if fragment in m["msg"]]
    assert hit, f"{fragment!r} not in {err!r}"
    assert hit[0]["path"] == str(path)
    if needle is not None:
        assert int(hit[0]["line"]) == _line_of(path, needle)


def test_negative_damping_message_says_what_is_valid(tmp_path, capsys, superbit_path):
    path = _write_variant(tmp_path, superbit_path, "damping_ratio: {x: 0.7, y: 0.7}",
                          "damping_ratio: {x: -0.7, y: 0.7}")
    _, err, _ = _run(capsys, path)
    assert "must be within [0.001, 10]" in err and "-0.7" in err


def test_every_problem_reported_in_one_pass(tmp_path, capsys, superbit_path):
    text = superbit_path.read_text()
    text = text.replace("damping_ratio: {x: 0.7, y: 0.7}", "damping_ratio: {x: -0.7, y: 0.7}")
    text = text.replace("range_reading: plus_minus", "range_reading: sideways")
    path = tmp_path / "two.yaml"
    path.write_text(text)
    code, _, matches = _run(capsys, path)
    assert code == 2 and len(matches) == 2


def test_python_tag_is_never_executed(tmp_path, capsys, superbit_path):
    marker = tmp_path / "pwned"
    path = _write_variant(tmp_path, superbit_path, "name: superbit",
                          f"name: !!python/object/apply:os.system ['touch {marker}']")
    code, _, _ = _run(capsys, path)
    assert code == 2 and not marker.exists()


def test_missing_model_lists_available(capsys, repo_root):
    code = main(["--project", str(repo_root), "model", "show", "no-such-model"])
    err = capsys.readouterr().err
    assert code == 2 and "not found" in err and "superbit" in err and "gigabit" in err


def test_top_level_not_a_mapping(tmp_path, capsys):
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    code, err, matches = _run(capsys, path)
    assert code == 2 and "expected a mapping" in err and matches[0]["line"] == "1"
