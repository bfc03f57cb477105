"""No shipped verdict may rest on a value copied from its own case configuration (issue 22).

A verdict must be able to fail: a case whose value is a number of its own YAML (or the sum or
difference of two of them, as ``duration_s - settle_s``) measures its set-up, not the design.
The check runs the shipped project and compares every case value with those numbers.
"""

from __future__ import annotations

import itertools
import json
import math

import pytest
import yaml

from fgs_verify.cli import main
from verify_builders import copy_shipped_project

#: Cases known to be judged on their own configuration, each with the issue that fixes it
#: (none now: VC-FGS-020-01 judged duration - settle = 310 s of its own YAML until issue 22).
#: The test fails when one of them stops being flagged (remove it here) or another appears.
KNOWN_COPIES: dict[str, str] = {}


def _numbers(data) -> list[float]:
    if isinstance(data, bool):
        return []
    if isinstance(data, (int, float)):
        return [float(data)] if math.isfinite(float(data)) else []
    if isinstance(data, dict):
        return [x for v in data.values() for x in _numbers(v)]
    if isinstance(data, list):
        return [x for v in data for x in _numbers(v)]
    return []


def copied_from(value: float, config: dict) -> float | None:
    """The configuration number (or sum / difference of two) that ``value`` equals, if any."""
    nums = sorted(set(_numbers(config)))
    candidates = set(nums)
    for a, b in itertools.combinations(nums, 2):
        candidates.update((a + b, a - b, b - a))
    for c in candidates:
        if abs(value - c) <= 1e-9 * max(1.0, abs(c)):
            return c
    return None


def test_the_detector_catches_a_copied_window_and_passes_a_measured_value():
    config = {"scenario": {"duration_s": 320.0, "monte_carlo": {"runs": 45, "seed": 1000}},
              "window": {"settle_s": 10.0}}
    assert copied_from(310.0, config) == 310.0
    assert copied_from(45.0, config) == 45.0
    assert copied_from(43.87, config) is None and copied_from(307.573, config) is None


@pytest.mark.slow
def test_no_shipped_case_value_is_copied_from_its_own_configuration(tmp_path, repo_root):
    proj = copy_shipped_project(tmp_path / "proj")
    out = tmp_path / "out"
    assert main(["--project", str(proj), "run", "--out", str(out), "--format", "json",
                 "--no-progress"]) in (0, 1)
    res = json.loads((out / "results.json").read_text(encoding="utf-8"))
    flagged = {}
    for case in res["cases"]:
        value = case.get("value")
        if not isinstance(value, (int, float)) or not math.isfinite(value):
            continue
        config = yaml.safe_load((repo_root / "verification" / f"{case['id']}.yaml")
                                .read_text(encoding="utf-8"))
        c = copied_from(float(value), config)
        if c is not None:
            flagged[case["id"]] = c
    assert set(flagged) == set(KNOWN_COPIES), flagged
