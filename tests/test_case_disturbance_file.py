"""A case's replayed disturbance must name a telemetry file, checked by ``validate`` (issue 25
fault 8: ``disturbance: /etc/passwd`` used to validate and then fail the case at run time)."""

from __future__ import annotations

import re

import pytest

from fgs_verify.cli import main
from fgs_verify.disturbance.telemetry_model import MAGIC
from verify_builders import copy_shipped_project


@pytest.fixture
def proj(tmp_path):
    return copy_shipped_project(tmp_path / "proj")


def _with_disturbance(proj, value: str):
    case = proj / "verification" / "VC-FGS-010-02.yaml"
    text = case.read_text(encoding="utf-8")
    assert "disturbance: synthetic" in text
    case.write_text(text.replace("disturbance: synthetic", f"disturbance: {value}"),
                    encoding="utf-8")
    return case


@pytest.mark.parametrize("name, content, why", [
    ("passwd", "root:x:0:0:root:/root:/bin/bash\n", "telemetry files are .csv or .npz"),
    ("night.csv", "t_s,x,y\n0,0,0\n", f"its first line is not '# {MAGIC}'"),
    ("night.npz", "not a zip", "not a zip archive, as .npz files are"),
])
def test_a_file_that_is_not_telemetry_is_a_located_validation_error(proj, capsys, name,
                                                                     content, why):
    data = proj / name
    data.write_text(content, encoding="utf-8")
    case = _with_disturbance(proj, str(data))
    assert main(["--project", str(proj), "validate"]) == 2
    err = capsys.readouterr().err
    assert re.search(rf"{re.escape(str(case))}:\d+:\d+: error: disturbance .* is neither "
                     rf"'synthetic' nor a telemetry file \([^)]*{re.escape(why)}\)", err), err
    assert "Traceback" not in err


def test_a_telemetry_file_is_accepted_by_validate(proj, capsys):
    data = proj / "flights" / "night.csv"
    data.parent.mkdir()
    assert main(["flight", "synth", "--out", str(data), "--duration", "20", "--seed", "1"]) == 0
    _with_disturbance(proj, "../flights/night.csv")
    assert main(["--project", str(proj), "validate"]) == 0, capsys.readouterr().err
