"""The kernels the wheel ships (``fgs_verify.sim.precompile``, run by the build backend
``build_backend/fgs_verify_build.py``): every variant the shipped project and ``simulate``'s
defaults use, compiled with the build dependencies the backend asks for."""

from __future__ import annotations

import importlib.metadata as md
import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import yaml

from fgs_verify.builtin_project import (builtin_model_names, builtin_model_path,
                                        example_project_dir)
from fgs_verify.sim.precompile import VARIANTS
from fgs_verify.spec import load_model
from fgs_verify.verify.builtin import default_registry
from fgs_verify.verify.planning import plan_cases, select_cases
from fgs_verify.verify.project import load_project

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "build_backend"))
import fgs_verify_build  # noqa: E402  (the in-tree build backend)


def _shipped_variants() -> set[tuple[str, str]]:
    """(controller, sensors) of every simulation the shipped project's cases plan, of its
    FGS-on validation cases (read from their files), and of
    ``fgs-verify simulate --model NAME`` with its defaults for each built-in model."""
    project = load_project(example_project_dir())
    assert not [i for i in project.issues if i.severity == "error"], project.issues
    _, scenarios = plan_cases(project, default_registry(), select_cases(project, None), None)
    assert scenarios, "the shipped project simulates nothing?"
    used = {(key.controller, key.sensors) for key in scenarios}
    for path in sorted((example_project_dir() / "validation").glob("*.yaml")):
        config = yaml.safe_load(path.read_text(encoding="utf-8")).get("configuration") or {}
        if config.get("fgs") == "on":   # a closed loop under the record's configuration
            used.add((config["controller"], config["sensors"]))
    for name in builtin_model_names():
        control = load_model(builtin_model_path(name)).spec.control
        used.add((control.default_controller, control.default_sensors))
    return used


def test_precompile_covers_every_variant_the_shipped_project_uses():
    missing = _shipped_variants() - set(VARIANTS)
    assert not missing, f"add {sorted(missing)} to fgs_verify.sim.precompile.VARIANTS"


def _runtime_dependencies() -> dict[str, str]:
    deps = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["dependencies"]
    return {re.sub(r"[-_.]+", "-", re.match(r"[A-Za-z0-9._-]+", d).group(0)).lower(): d
            for d in deps}


def test_build_asks_for_the_runtime_ranges_of_the_compile_dependencies():
    runtime = _runtime_dependencies()
    asked = fgs_verify_build.compile_requirements(REPO / "pyproject.toml")
    wanted = [re.sub(r"[-_.]+", "-", n).lower() for n in fgs_verify_build.COMPILE_DEPENDENCIES]
    assert sorted(asked) == sorted(runtime[n] for n in wanted)   # the same ranges, no pins


def _closure(names) -> set[str]:
    """The distributions ``names`` need, transitively (extras left out)."""
    seen, todo = set(), [re.sub(r"[-_.]+", "-", n).lower() for n in names]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        try:
            reqs = md.requires(name) or []
        except md.PackageNotFoundError:
            continue
        for r in reqs:
            if "extra ==" in r:
                continue
            todo.append(re.sub(r"[-_.]+", "-", re.match(r"[A-Za-z0-9._-]+", r).group(0)).lower())
    return seen


_HIDE_OTHERS = r"""
import importlib.metadata as md, json, sys
allowed = set(json.loads(sys.argv[1]))
norm = lambda n: n.replace("_", "-").replace(".", "-").lower()
hidden = {m for m, dists in md.packages_distributions().items()
          if not {norm(d) for d in dists} & allowed}

class Hide:   # as if only the build environment's distributions were installed
    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in hidden:
            raise ModuleNotFoundError(f"No module named {name!r} (hidden)", name=name)

sys.meta_path.insert(0, Hide())
from fgs_verify.sim.precompile import precompile
print(precompile())
"""


def test_precompile_needs_only_the_build_dependencies():
    """The compile step runs with only what the isolated build environment holds (the
    backend's COMPILE_DEPENDENCIES, what they need, setuptools and wheel): everything else
    installed here is hidden from it. Else the wheel would silently ship no kernels."""
    allowed = _closure([*fgs_verify_build.COMPILE_DEPENDENCIES, "setuptools", "wheel"])
    allowed |= {"fgs-verify"}
    proc = subprocess.run([sys.executable, "-c", _HIDE_OTHERS, json.dumps(sorted(allowed))],
                          capture_output=True, text=True, timeout=600, check=False)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "gigabit/lqr/fsc+gyro" in proc.stdout


def _fake_wheel(path: Path, kernel_source: str = "x = 1\n") -> Path:
    import zipfile

    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("fgs_verify/__init__.py", "")
        zf.writestr("fgs_verify/sim/kernel.py", kernel_source)
        zf.writestr("fgs_verify-0.1.0.dist-info/WHEEL", "Wheel-Version: 1.0\n")
        zf.writestr("fgs_verify-0.1.0.dist-info/RECORD", "")
    return path


def _kernels(wheel: Path) -> dict[str, bytes]:
    import zipfile

    with zipfile.ZipFile(wheel) as zf:
        return {n: zf.read(n) for n in zf.namelist() if n.endswith((".nbi", ".nbc"))}


def test_a_second_build_of_the_same_sources_reuses_the_compiled_kernels(tmp_path, monkeypatch):
    """pip install . then pip install ".[test]": the second build copies the kernels the
    first compiled (keyed by the sources and the environment) instead of compiling again."""
    import os
    import shutil

    compiles = []

    def fake_compile(root: Path) -> dict:          # what numba's cache writes, per call
        folder = root / "fgs_verify" / "sim" / "__pycache__"
        folder.mkdir(parents=True)
        blob = os.urandom(64)
        (folder / "kernel.run-1.py311.nbi").write_bytes(blob[:16])
        (folder / "kernel.run-1.py311.1.nbc").write_bytes(blob)
        compiles.append(root)
        return {"cpu": "test-cpu", "numba": "0.0", "done": ["lqr/fsc+gyro"]}

    monkeypatch.setattr(fgs_verify_build, "_compile", fake_compile)
    monkeypatch.setenv(fgs_verify_build.ENV_KERNEL_CACHE, str(tmp_path / "kernels"))
    source = _fake_wheel(tmp_path / "src.whl")

    def build(name: str, src: Path = source) -> dict[str, bytes]:
        wheel = shutil.copy(src, tmp_path / name)
        fgs_verify_build.add_compiled_kernels(Path(wheel))
        return _kernels(Path(wheel))

    first = build("a.whl")
    assert len(compiles) == 1 and len(first) == 2
    second = build("b.whl")
    assert len(compiles) == 1 and second == first            # copied, not compiled
    changed = build("c.whl", _fake_wheel(tmp_path / "src2.whl", "x = 2\n"))
    assert len(compiles) == 2 and changed != first           # other sources: compiled
    # another numba or CPU is another key
    env = fgs_verify_build._environment()
    assert fgs_verify_build.kernel_key(source, env) == fgs_verify_build.kernel_key(source, env)
    for field, value in (("numba", "9.9"), ("cpu", "other"), ("python", "3.99")):
        assert fgs_verify_build.kernel_key(source, {**env, field: value}) != \
            fgs_verify_build.kernel_key(source, env)
    # a damaged entry is compiled again, and the switch turns the cache off
    entry = tmp_path / "kernels" / fgs_verify_build.kernel_key(source)
    next((entry / "files").rglob("*.nbc")).unlink()
    build("d.whl")
    assert len(compiles) == 3
    monkeypatch.setenv(fgs_verify_build.ENV_KERNEL_CACHE, "0")
    build("e.whl")
    assert len(compiles) == 4
