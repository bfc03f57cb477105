"""The wheel works away from the repository: built with ``pip wheel``, installed into a fresh
virtual environment, used from an empty folder (built-in models, ``init``, ``run``).

The fresh environment gets its third-party dependencies through a ``.pth`` line pointing at
this interpreter's site-packages (so the test needs no network and no second download of
numpy & co.); fgs-verify itself comes only from the wheel.

The wheel carries the numba kernels compiled on this machine (the build backend
``build_backend/fgs_verify_build.py`` runs ``fgs_verify.sim.precompile`` once, in the one
module-scoped build): the first run of the installed tool loads them and compiles nothing.

The built wheel is kept between sessions (``tests/session_cache.py``: ``wheel/<digest>``, with
the build's log and kernel cache), keyed by every file the build reads and by the versions of
the build tools, the compile's dependencies and the CPU (:func:`_build_key`): a session whose
sources are those of a kept build tests that build's wheel (its contents, a fresh install, the
installed tool), as it would test a wheel it built itself from the same inputs, and saves the
40-70 s of the build and its numba compile. Any change to a source, a model file or the
backend builds again; ``FGS_VERIFY_TEST_CACHE=0`` always builds. The second build of
:func:`test_a_second_build_reuses_the_kernels_the_first_compiled` runs in every session.
"""

from __future__ import annotations

import json
import os
import platform
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import venv
from pathlib import Path
from typing import NamedTuple

import pytest
from session_cache import test_cache_dir, tree_digest

REPO = Path(__file__).resolve().parents[1]
#: The build (numba's compile included) and fresh installs take a minute or more.
pytestmark = pytest.mark.slow


def _sh(cmd: list[str], cwd: Path, env: dict, timeout: float = 600) -> subprocess.CompletedProcess:
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    return proc


class Installed(NamedTuple):
    target: Path      # the fresh virtual environment
    wheel: Path
    build_log: str    # pip's verbose output of the build (the backend's own lines in it)
    base: Path        # the fixture's folder (kernels/: the build's kernel cache)


#: What would point numba's cache away from the installed package or change its CPU key.
_NUMBA_REDIRECTS = ("NUMBA_CACHE_DIR", "NUMBA_CACHE_LOCATOR_CLASSES", "NUMBA_CPU_NAME",
                    "NUMBA_CPU_FEATURES", "NUMBA_DISABLE_JIT", "NUMBA_DEBUG_CACHE")
#: What the build reads from the checkout (pyproject's package data and MANIFEST.in; the
#: example project's links point into the model, requirement, case, trade and validation
#: folders).
_BUILD_INPUTS = ("pyproject.toml", "MANIFEST.in", "README.md", "LICENSE", "build_backend",
                 "src", "models", "requirements", "verification", "trades", "validation")
#: Kept builds (the newest; one per source version and environment, ~3 MB each).
_KEEP_BUILDS = 2


def _clean_env() -> dict:
    return {k: v for k, v in os.environ.items()
            if not k.startswith("PYTHON") and k not in _NUMBA_REDIRECTS}


def _build_key() -> str:
    """Digest of the build's inputs: the checkout's files it reads, the build and compile
    tools' versions, Python, and the CPU and numba settings (the backend's own kernel key)."""
    import importlib.metadata as md

    sys.path.insert(0, str(REPO / "build_backend"))
    try:
        import fgs_verify_build
    finally:
        sys.path.remove(str(REPO / "build_backend"))
    versions = {}
    for dist in ("pip", "setuptools", "wheel", "numba", "llvmlite", "numpy", "scipy",
                 "pydantic", "pyyaml", "control"):
        try:
            versions[dist] = md.version(dist)
        except md.PackageNotFoundError:
            versions[dist] = None
    extra = json.dumps({"versions": versions, "kernels": fgs_verify_build._environment(),
                        "platform": platform.platform(), "executable": sys.executable},
                       sort_keys=True)
    return tree_digest(REPO, _BUILD_INPUTS, extra)


def _kept_build(key: str) -> Path | None:
    """The kept build of ``key`` (its folder), None when there is none or it is incomplete."""
    cache = test_cache_dir()
    entry = cache / "wheel" / key if cache is not None else None
    if entry is None or not (entry / "build.log").is_file() or not (entry / "kernels").is_dir():
        return None
    if len(list(entry.glob("fgs_verify-*.whl"))) != 1:
        return None
    os.utime(entry)                       # the most recently used
    return entry


def _keep_build(key: str, wheel: Path, log: str, kernels: Path) -> None:
    """Keep a build (a temporary folder renamed into place, so a concurrent session sees it
    whole or not at all), then only the newest :data:`_KEEP_BUILDS`; failures only cost the
    next session a build."""
    cache = test_cache_dir()
    if cache is None:
        return
    root = cache / "wheel"
    try:
        root.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=root))
        shutil.copy2(wheel, tmp / wheel.name)
        shutil.copytree(kernels, tmp / "kernels")
        (tmp / "build.log").write_text(log, encoding="utf-8")
        try:
            tmp.rename(root / key)
        except OSError:                   # another session kept the same build first
            shutil.rmtree(tmp, ignore_errors=True)
        entries = sorted((p for p in root.iterdir() if not p.name.startswith(".")),
                         key=lambda p: p.stat().st_mtime, reverse=True)
        for old in entries[_KEEP_BUILDS:]:
            shutil.rmtree(old, ignore_errors=True)
    except OSError:
        pass


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    base = tmp_path_factory.mktemp("wheel")
    dist = base / "dist"
    key = _build_key()
    kept = _kept_build(key)
    if kept is not None:                   # the same inputs were built by an earlier session
        dist.mkdir()
        (kept_wheel,) = kept.glob("fgs_verify-*.whl")
        wheel = Path(shutil.copy2(kept_wheel, dist))
        shutil.copytree(kept / "kernels", base / "kernels")
        log = (kept / "build.log").read_text(encoding="utf-8")
    else:
        env = {**_clean_env(), "FGS_VERIFY_PRECOMPILE": "1",
               "FGS_VERIFY_KERNEL_CACHE": str(base / "kernels")}   # not the user's cache
        built = _sh([sys.executable, "-m", "pip", "wheel", "--no-deps",
                     "-v", "-w", str(dist), str(REPO)], base, env)
        assert built.returncode == 0, built.stderr[-5000:]
        (wheel,) = dist.glob("fgs_verify-*.whl")
        log = built.stdout + built.stderr
        if "fgs-verify build: added the numba kernels compiled for this CPU" in log:
            _keep_build(key, wheel, log, base / "kernels")   # only a build that compiled
    env = _clean_env()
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
    return Installed(target, wheel, log, base)


def test_wheel_carries_the_example_project(installed):
    import zipfile

    names = set(zipfile.ZipFile(installed.wheel).namelist())
    for rel in ("models/gigabit.yaml", "models/superbit.yaml", "requirements/GB-FGS-010.yaml",
                "verification/VC-FGS-010-01.yaml"):
        assert f"fgs_verify/example_project/{rel}" in names, rel
    assert not any(n.startswith("fgs_verify/example_project/") and "__pycache__" in n
                   for n in names)


def test_installed_tool_works_from_an_empty_folder(installed, tmp_path):
    target = installed.target
    fgs = str(target / "bin" / "fgs-verify")
    # as on a CPU other than the builder's: the shipped kernels do not match, so numba
    # compiles at first use and adds its entries next to them (no error, no warning)
    env = {**_clean_env(), "NUMBA_CPU_NAME": "generic"}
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
    assert "Warning" not in sim.stderr, sim.stderr

    made = _sh([fgs, "init", "proj"], empty, env)
    assert made.returncode == 0, made.stderr
    assert (empty / "proj" / "models" / "gigabit.yaml").is_file()
    assert "reports/" in (empty / "proj" / ".gitignore").read_text()
    again = _sh([fgs, "init", "proj"], empty, env)
    assert again.returncode == 2 and "not empty" in again.stderr
    # the initialised project's run: test_wheel_ships_the_kernels_and_a_first_run_compiles_
    # nothing (one shipped run for both tests: ~20 CPU-s, issue 26)


def _check_shipped_results(out: Path) -> None:
    """The results of a run of an initialised shipped project: every shipped requirement, no
    case in error, every case on the project's copy of the GigaBIT model."""
    res = json.loads((out / "results.json").read_text())
    shipped = sorted(p.stem for p in (REPO / "requirements").glob("GB-*.yaml"))
    assert sorted(r["id"] for r in res["requirements"]) == shipped
    assert not any(c["verdict"] == "error" for c in res["cases"]), \
        [(c["id"], c["reason"]) for c in res["cases"] if c["verdict"] == "error"]
    assert all(c["model_file"] == "models/gigabit.yaml" for c in res["cases"])


def _cache_log(out: str, what: str) -> list[str]:
    """numba's ``NUMBA_DEBUG_CACHE`` lines ``[cache] data <what> ...`` about fgs_verify."""
    return [x for x in out.splitlines()
            if x.startswith(f"[cache] data {what}") and "fgs_verify" in x]


def test_wheel_ships_the_kernels_and_a_first_run_compiles_nothing(installed, tmp_path):
    import base64
    import csv
    import hashlib
    import io
    import zipfile

    target, wheel, log, _ = installed
    assert "fgs-verify build: added the numba kernels compiled for this CPU" in log, log[-3000:]
    zf = zipfile.ZipFile(wheel)
    kernels = [n for n in zf.namelist() if n.endswith((".nbi", ".nbc"))]
    assert any(n.startswith("fgs_verify/sim/__pycache__/kernel.") for n in kernels), kernels
    assert all(n.startswith("fgs_verify/") and "/__pycache__/" in n for n in kernels)
    record = next(n for n in zf.namelist() if n.endswith(".dist-info/RECORD"))
    rows = {r[0]: r[1:] for r in csv.reader(io.StringIO(zf.read(record).decode())) if r}
    assert set(rows) == set(zf.namelist())
    for name in kernels:                      # RECORD lists them with their hash and size
        data = zf.read(name)
        digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=")
        assert rows[name] == [f"sha256={digest.decode()}", str(len(data))], name

    fgs = str(target / "bin" / "fgs-verify")
    env = {**_clean_env(), "NUMBA_DEBUG_CACHE": "1"}   # numba's cache: the installed package
    work = tmp_path / "first"
    work.mkdir()
    sim = _sh([fgs, "simulate", "--model", "superbit", "--json"], work, env)   # the defaults
    assert sim.returncode == 0, sim.stderr
    assert _cache_log(sim.stdout, "loaded"), sim.stdout[-3000:]
    assert all(str(target) in x for x in _cache_log(sim.stdout, "loaded"))
    assert not _cache_log(sim.stdout, "saved"), _cache_log(sim.stdout, "saved")

    made = _sh([fgs, "init", "proj"], work, env)
    assert made.returncode == 0, made.stderr
    # --jobs 2: the runs in worker processes, which get the plans pickled (writeable arrays:
    # other numba signatures than the read-only ones of a plan made in-process)
    ran = _sh([fgs, "--project", "proj", "run", "--quick", "--jobs", "2", "--no-progress",
               "--no-cache", "--out", "out", "--format", "json", "junit"], work, env)
    assert ran.returncode in (0, 1), ran.stderr
    assert _cache_log(ran.stdout, "loaded"), ran.stdout[-3000:]
    assert not _cache_log(ran.stdout, "saved"), _cache_log(ran.stdout, "saved")
    _check_shipped_results(work / "out")


def test_a_second_build_reuses_the_kernels_the_first_compiled(installed, tmp_path):
    """The README's two set-up commands build the wheel twice: the second takes the kernels
    from the kernel cache (same sources, numba, Python and CPU) instead of compiling."""
    import zipfile

    env = {**_clean_env(), "FGS_VERIFY_PRECOMPILE": "1",
           "FGS_VERIFY_KERNEL_CACHE": str(installed.base / "kernels")}
    built = _sh([sys.executable, "-m", "pip", "wheel", "--no-deps", "-v", "-w",
                 str(tmp_path), str(REPO)], tmp_path, env)
    assert built.returncode == 0, built.stderr[-5000:]
    log = built.stdout + built.stderr
    assert "by an earlier build of the same sources" in log, log[-3000:]
    (again,) = tmp_path.glob("fgs_verify-*.whl")

    def kernels(wheel):
        with zipfile.ZipFile(wheel) as zf:
            return {n: zf.read(n) for n in zf.namelist() if n.endswith((".nbi", ".nbc"))}

    assert kernels(again) and kernels(again) == kernels(installed.wheel)
