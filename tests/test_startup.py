"""The quick commands (validate, list, trace, new, --help) import only what they need:
none of the numerical or rendering stack. Their speed is measured in
benchmarks/bench_startup.py, not here."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: Heavy top-level packages the quick commands must not import.
HEAVY = ("numpy", "scipy", "numba", "llvmlite", "matplotlib", "typst", "astropy",
         "control", "filterpy", "jinja2", "reqif", "lxml", "dask", "distributed")

PROBE = """
import json, sys
from fgs_verify.cli import main
try:
    rc = main(sys.argv[1:])
except SystemExit as exc:   # --help exits
    rc = exc.code
heavy = sorted({m.split('.')[0] for m in sys.modules} & set(json.loads(%r)))
print(json.dumps({"rc": rc, "heavy": heavy}), file=sys.__stderr__)
"""


def _imports(argv: list[str], cwd) -> dict:
    code = PROBE % json.dumps(HEAVY)
    proc = subprocess.run([sys.executable, "-c", code, *argv], cwd=cwd, capture_output=True,
                          text=True, timeout=120)
    return json.loads(proc.stderr.strip().splitlines()[-1])


@pytest.mark.parametrize("argv", [["validate"], ["list"], ["list", "cases"],
                                  ["list", "metrics"], ["trace"], ["--help"],
                                  ["validate", "--help"]])
def test_quick_commands_import_no_heavy_module(repo_root, argv):
    got = _imports(argv, repo_root)
    assert got["rc"] == 0, got
    assert got["heavy"] == [], f"{' '.join(argv)} imported {got['heavy']}"


def test_new_imports_no_heavy_module(repo_root, tmp_path):
    from verify_builders import copy_shipped_project

    proj = copy_shipped_project(tmp_path / "proj")
    got = _imports(["--project", str(proj), "new", "requirement", "GB-FGS-099"], tmp_path)
    assert got["rc"] == 0 and (proj / "requirements" / "GB-FGS-099.yaml").is_file()
    assert got["heavy"] == []
