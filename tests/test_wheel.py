"""The wheel works away from the repository: built with ``pip wheel``, installed into a fresh
virtual environment, used from an empty folder (built-in models, ``init``, ``run``).

The fresh environment gets its third-party dependencies through a ``.pth`` line pointing at
this interpreter's site-packages (so the test needs no network and no second download of
numpy & co.); fgs-verify itself comes only from the wheel.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def _sh(cmd: list[str], cwd: Path, env: dict, timeout: float = 600) -> subprocess.CompletedProcess:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    return proc


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    base = tmp_path_factory.mktemp("wheel")
    dist = base / "dist"
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    built = _sh([sys.executable, "-m", "pip", "wheel", "--no-deps",
                 "-q", "-w", str(dist), str(REPO)], base, env)
    assert built.returncode == 0, built.stderr
    (wheel,) = dist.glob("fgs_verify-*.whl")
    target = base / "venv"
    venv.EnvBuilder(with_pip=False).create(target)
    py = target / "bin" / "python"
    site = Path(_sh([str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                    base, env).stdout.strip())
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    # --ignore-installed: the .pth line also shows this interpreter's own fgs-verify (a plain
    # install in CI), which pip must neither take as installed nor uninstall
    inst = _sh([sys.executable, "-m", "pip", "--python", str(py), "install", "--no-deps",
                "--ignore-installed", "-q", str(wheel)], base, env)
    assert inst.returncode == 0, inst.stderr
    where = _sh([str(py), "-c", "import fgs_verify; print(fgs_verify.__file__)"], base, env)
    assert where.stdout.strip().startswith(str(target)), where.stdout   # the wheel's copy
    return target, wheel


def test_wheel_carries_the_example_project(installed):
    import zipfile

    _, wheel = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    for rel in ("models/gigabit.yaml", "models/superbit.yaml", "requirements/GB-FGS-010.yaml",
                "verification/VC-FGS-010-01.yaml"):
        assert f"fgs_verify/example_project/{rel}" in names, rel
    assert not any(n.startswith("fgs_verify/example_project/") and "__pycache__" in n
                   for n in names)


def test_installed_tool_works_from_an_empty_folder(installed, tmp_path):
    target, _ = installed
    fgs = str(target / "bin" / "fgs-verify")
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "numba-cache")
    empty = tmp_path / "empty"
    empty.mkdir()

    shown = _sh([fgs, "model", "show", "superbit", "--json"], empty, env)
    assert shown.returncode == 0, shown.stderr
    assert "built-in superbit" in shown.stderr
    j = json.loads(shown.stdout)["los_jacobian_m_per_rad"]
    assert abs(j[0][0] - 0.337915) < 1e-6 and abs(j[1][1] - 0.220074) < 1e-6

    sim = _sh([fgs, "simulate", "--model", "superbit", "--sensors", "ideal", "--duration", "20",
               "--seed", "3", "--json"], empty, env)
    assert sim.returncode == 0, sim.stderr
    assert json.loads(sim.stdout)["residual_std_mas"]["x"] > 0

    made = _sh([fgs, "init", "proj"], empty, env)
    assert made.returncode == 0, made.stderr
    assert (empty / "proj" / "models" / "gigabit.yaml").is_file()
    assert "reports/" in (empty / "proj" / ".gitignore").read_text()
    again = _sh([fgs, "init", "proj"], empty, env)
    assert again.returncode == 2 and "not empty" in again.stderr

    ran = _sh([fgs, "--project", "proj", "run", "--quick", "--no-progress", "--out", "out",
               "--format", "json", "junit"], empty, env)
    assert ran.returncode in (0, 1), ran.stderr
    res = json.loads((empty / "out" / "results.json").read_text())
    shipped = sorted(p.stem for p in (REPO / "requirements").glob("GB-*.yaml"))
    assert sorted(r["id"] for r in res["requirements"]) == shipped
    assert not any(c["verdict"] == "error" for c in res["cases"]), \
        [(c["id"], c["reason"]) for c in res["cases"] if c["verdict"] == "error"]
    assert all(c["model_file"] == "models/gigabit.yaml" for c in res["cases"])
