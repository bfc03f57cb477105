"""PEP 517 build backend of fgs-verify: ``setuptools.build_meta``, plus compiled kernels.

``build_wheel`` lets setuptools build the wheel, then compiles the numba kernels that
``fgs-verify run`` on the shipped project and ``fgs-verify simulate`` use, against the wheel's
own files, and adds the cache files numba wrote (``fgs_verify/<pkg>/__pycache__/*.nbi|nbc``,
where numba's in-tree locator looks after installation) to the wheel and its RECORD. So the
first run after ``pip install .`` loads the kernels instead of compiling them (same numba,
same Python and the builder's CPU; anywhere else numba finds no matching entry and compiles
at first use, as without them). numba before 0.68 stamps its cache with the sources'
modification times, which the install changes: the step is skipped with such a numba.

The compile is the package's own ``fgs_verify.sim.precompile.precompile()``, imported from the
unpacked wheel in a subprocess of this build environment's Python, with a timeout; the
dependencies it imports are asked for through ``get_requires_for_build_wheel`` with the
version ranges of ``[project] dependencies`` (so pip resolves the numba the runtime gets).
The compile cannot fail the build: without numba, on a crash or a timeout the wheel is built
without the cache and one line says why (``pip -v`` shows the backend's lines).
``FGS_VERIFY_PRECOMPILE=0`` skips the step (and its dependencies);
``FGS_VERIFY_PRECOMPILE_TIMEOUT`` (s, default 300) bounds it. Editable installs and sdists
are setuptools' own.

The compiled kernels are kept in a cache folder keyed by content (:func:`kernel_key`: the
wheel's Python sources, the numba / llvmlite / numpy / scipy versions, the Python version,
the machine, the host CPU's name and features and numba's CPU settings), so a second build
of the same sources on the same machine (``pip install .`` then ``pip install ".[test]"``,
or a reinstall) copies them instead of compiling again. The folder:
``$FGS_VERIFY_KERNEL_CACHE``, else ``$XDG_CACHE_HOME/fgs-verify/kernels`` (default
``~/.cache``); ``FGS_VERIFY_KERNEL_CACHE=0`` turns it off. The newest
:data:`KEEP_ENTRIES` entries are kept; an entry that cannot be read is compiled again.
"""

from __future__ import annotations

import base64
import csv
import hashlib
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from pathlib import Path

from setuptools import build_meta as _setuptools
from setuptools.build_meta import (  # noqa: F401 (the hooks not changed here)
    build_editable,
    build_sdist,
    get_requires_for_build_editable,
    get_requires_for_build_sdist,
    prepare_metadata_for_build_editable,
    prepare_metadata_for_build_wheel,
)

ENV_SWITCH = "FGS_VERIFY_PRECOMPILE"
ENV_TIMEOUT = "FGS_VERIFY_PRECOMPILE_TIMEOUT"
DEFAULT_TIMEOUT_S = 300.0
#: The runtime dependencies the compile imports (``fgs_verify.sim.api.prepare_scenario`` with
#: the LQR design: python-control; numba brings llvmlite, control brings matplotlib).
COMPILE_DEPENDENCIES = ("numpy", "scipy", "numba", "pydantic", "pyyaml", "control")
#: Environment variables that would send numba's cache elsewhere than the package's folders.
_CACHE_REDIRECTS = ("NUMBA_CACHE_DIR", "NUMBA_CACHE_LOCATOR_CLASSES")
ENV_KERNEL_CACHE = "FGS_VERIFY_KERNEL_CACHE"
#: Kernel-cache entries kept (one per source version x environment; ~1.5 MB each).
KEEP_ENTRIES = 4
#: numba settings that change the machine code it writes.
_NUMBA_SETTINGS = ("NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "NUMBA_OPT", "NUMBA_LOOP_VECTORIZE",
                   "NUMBA_SLP_VECTORIZE", "NUMBA_ENABLE_AVX", "NUMBA_BOUNDSCHECK",
                   "NUMBA_FASTMATH", "NUMBA_DISABLE_JIT")

_SCRIPT = r"""
import json, os, sys
import fgs_verify
root = os.path.realpath(sys.argv[1])
if not os.path.realpath(fgs_verify.__file__).startswith(root + os.sep):
    sys.exit(f"imported fgs_verify from {fgs_verify.__file__}, not from the built wheel")
import numba
from llvmlite import binding
from numba.core import caching
if not hasattr(caching, "_hash_source_file"):
    sys.exit(f"numba {numba.__version__} keys its cache by the sources' modification times, "
             "which the install changes (by their content from numba 0.68 on)")
from fgs_verify.sim.precompile import precompile
done = precompile()
print(json.dumps({"cpu": numba.config.CPU_NAME or binding.get_host_cpu_name(),
                  "numba": numba.__version__, "done": done}))
"""


def _say(msg: str) -> None:
    print(f"fgs-verify build: {msg}", file=sys.stderr, flush=True)


def precompile_enabled() -> bool:
    return os.environ.get(ENV_SWITCH, "1").strip().lower() not in ("0", "false", "no", "off")


def _norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def compile_requirements(pyproject: str | Path = "pyproject.toml") -> list[str]:
    """The ``[project] dependencies`` entries of :data:`COMPILE_DEPENDENCIES`, as written."""
    try:
        import tomllib

        deps = tomllib.loads(Path(pyproject).read_text(encoding="utf-8"))["project"][
            "dependencies"]
    except Exception as exc:       # no tomllib (< 3.11), unreadable file: build without
        _say(f"compile dependencies not found in {pyproject} ({exc})")
        return []
    wanted = {_norm(n) for n in COMPILE_DEPENDENCIES}
    out = []
    for dep in deps:
        m = re.match(r"\s*([A-Za-z0-9][A-Za-z0-9._-]*)", dep)
        if m and _norm(m.group(1)) in wanted:
            out.append(dep.strip())
    return out


class PrecompileFailed(Exception):
    """The compile step did not give cache files (the wheel is built without them)."""


def get_requires_for_build_wheel(config_settings=None):
    reqs = list(_setuptools.get_requires_for_build_wheel(config_settings))
    if precompile_enabled():
        reqs += compile_requirements()
    return reqs


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    name = _setuptools.build_wheel(wheel_directory, config_settings, metadata_directory)
    if not precompile_enabled():
        _say(f"numba kernels not precompiled ({ENV_SWITCH}=0): the first run compiles them")
        return name
    try:
        add_compiled_kernels(Path(wheel_directory) / name)
    except Exception as exc:  # never fail the build for an optimisation
        why = str(exc) if isinstance(exc, PrecompileFailed) else f"{type(exc).__name__}: {exc}"
        _say(f"numba kernels not precompiled ({why}); the wheel works, its first run "
             "compiles them")
    return name


def _timeout_s() -> float:
    raw = os.environ.get(ENV_TIMEOUT, "")
    try:
        return float(raw) if raw.strip() else DEFAULT_TIMEOUT_S
    except ValueError:
        return DEFAULT_TIMEOUT_S


def _compile(root: Path) -> dict:
    """Run the precompile on the package unpacked in ``root``; its JSON summary."""
    env = {k: v for k, v in os.environ.items() if k not in _CACHE_REDIRECTS}
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(root), env.get("PYTHONPATH")) if p)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    env["FGS_VERIFY_CACHE_DIR"] = str(root / ".fgs-verify-cache")   # nothing in the user's
    timeout = _timeout_s()
    try:
        proc = subprocess.run([sys.executable, "-c", _SCRIPT, str(root)], cwd=root, env=env,
                              capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        raise PrecompileFailed(f"timed out after {timeout:g} s ({ENV_TIMEOUT})") from None
    if proc.returncode != 0:
        lines = [x for x in (proc.stderr or proc.stdout).strip().splitlines() if x.strip()]
        raise PrecompileFailed(lines[-1].strip() if lines else f"exit {proc.returncode}")
    try:
        return json.loads(proc.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        raise PrecompileFailed(f"unexpected output {proc.stdout[-200:]!r}") from None


def _record_hash(data: bytes) -> str:
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=")
    return "sha256=" + digest.decode("ascii")


def kernel_cache_dir() -> Path | None:
    """Where compiled kernels are kept between builds (None: turned off)."""
    raw = os.environ.get(ENV_KERNEL_CACHE, "").strip()
    if raw.lower() in ("0", "false", "no", "off"):
        return None
    if raw:
        return Path(raw)
    base = os.environ.get("XDG_CACHE_HOME", "").strip() or str(Path.home() / ".cache")
    return Path(base) / "fgs-verify" / "kernels"


def _environment() -> dict:
    """What besides the sources decides numba's machine code (see the module docstring)."""
    import importlib.metadata as md
    import platform

    env: dict = {"python": sys.version, "machine": platform.machine(),
                 "settings": {k: os.environ.get(k) for k in _NUMBA_SETTINGS}}
    for dist in ("numba", "llvmlite", "numpy", "scipy"):
        try:
            env[dist] = md.version(dist)
        except md.PackageNotFoundError:
            env[dist] = None
    try:
        from llvmlite import binding

        env["cpu"] = binding.get_host_cpu_name()
        env["cpu_features"] = binding.get_host_cpu_features().flatten()
    except Exception as exc:   # no llvmlite: the compile cannot run either
        env["cpu"] = f"unknown ({type(exc).__name__})"
    return env


def kernel_key(wheel: Path, environment: dict | None = None) -> str:
    """sha256 of the wheel's ``fgs_verify/**.py`` (name and bytes), the compile script and
    ``environment`` (default :func:`_environment`)."""
    h = hashlib.sha256()
    with zipfile.ZipFile(wheel) as zf:
        for name in sorted(n for n in zf.namelist()
                           if n.startswith("fgs_verify/") and n.endswith(".py")):
            data = zf.read(name)
            h.update(f"{name}\0{len(data)}\0".encode())
            h.update(data)
    h.update(_SCRIPT.encode())
    h.update(json.dumps(environment if environment is not None else _environment(),
                        sort_keys=True).encode())
    return h.hexdigest()


def _cached_kernels(folder: Path) -> tuple[dict[str, bytes], dict] | None:
    try:
        summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
        files = folder / "files"
        added = {p.relative_to(files).as_posix(): p.read_bytes()
                 for p in sorted(files.rglob("*")) if p.is_file()}
    except (OSError, ValueError):
        return None
    if not added or set(added) != set(summary.get("files", [])):
        return None
    os.utime(folder)   # most recently used
    return added, summary


def _keep_kernels(root: Path, key: str, added: dict[str, bytes], summary: dict) -> None:
    """Store ``added`` under ``root/key`` (a temporary folder renamed into place), then keep
    the newest :data:`KEEP_ENTRIES` entries. Failures only cost the next build a compile."""
    try:
        root.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=root))
        for name, data in added.items():
            target = tmp / "files" / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        (tmp / "summary.json").write_text(json.dumps({**summary, "files": sorted(added)}),
                                          encoding="utf-8")
        try:
            os.replace(tmp, root / key)
        except OSError:          # another build stored it meanwhile
            shutil.rmtree(tmp, ignore_errors=True)
        entries = sorted((p for p in root.iterdir() if p.is_dir() and len(p.name) == 64),
                         key=lambda p: p.stat().st_mtime, reverse=True)
        for old in entries[KEEP_ENTRIES:]:
            shutil.rmtree(old, ignore_errors=True)
    except OSError as exc:
        _say(f"compiled kernels not kept in {root} ({exc})")


def add_compiled_kernels(wheel: Path) -> list[str]:
    """Compile the kernels against ``wheel``'s files (or take them from the kernel cache,
    :func:`kernel_key`) and add numba's cache files to it."""
    t0 = time.monotonic()
    root = kernel_cache_dir()
    key = kernel_key(wheel) if root is not None else ""
    hit = _cached_kernels(root / key) if root is not None else None
    if hit is not None:
        added, summary = hit
        _rewrite_wheel(wheel, added)
        _say(f"added the numba kernels compiled for this CPU ({summary['cpu']}, numba "
             f"{summary['numba']}) by an earlier build of the same sources, from {root} "
             f"({ENV_KERNEL_CACHE}=0 compiles them again): {len(added)} files, in "
             f"{time.monotonic() - t0:.1f} s")
        return sorted(added)
    tmp = Path(tempfile.mkdtemp(prefix="fgs-verify-precompile-"))
    try:
        with zipfile.ZipFile(wheel) as zf:
            members = [i for i in zf.infolist() if i.filename.startswith("fgs_verify/")]
            zf.extractall(tmp, members=members)
        summary = _compile(tmp)
        cache_files = sorted(p for p in (tmp / "fgs_verify").rglob("*")
                             if p.suffix in (".nbi", ".nbc") and p.parent.name == "__pycache__")
        if not cache_files:
            raise PrecompileFailed("numba wrote no cache files")
        added = {p.relative_to(tmp).as_posix(): p.read_bytes() for p in cache_files}
        _rewrite_wheel(wheel, added)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    if root is not None:
        _keep_kernels(root, key, added, summary)
    size = sum(len(b) for b in added.values())
    _say(f"added the numba kernels compiled for this CPU ({summary['cpu']}, numba "
         f"{summary['numba']}; {', '.join(summary['done'])}): {len(added)} files, "
         f"{size / 1e6:.1f} MB, in {time.monotonic() - t0:.0f} s")
    return sorted(added)


def _rewrite_wheel(wheel: Path, added: dict[str, bytes]) -> None:
    """Write ``wheel`` again with ``added`` (archive name -> bytes) and their RECORD lines."""
    tmp = wheel.with_name(wheel.name + ".tmp")
    try:
        _copy_with(wheel, tmp, added)
        os.replace(tmp, wheel)
    finally:
        tmp.unlink(missing_ok=True)


def _copy_with(wheel: Path, tmp: Path, added: dict[str, bytes]) -> None:
    with zipfile.ZipFile(wheel) as zin, \
            zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zout:
        infos = zin.infolist()
        record_name = next(i.filename for i in infos if i.filename.endswith(".dist-info/RECORD"))
        clash = set(added) & {i.filename for i in infos}
        if clash:
            raise PrecompileFailed(f"the wheel already has {sorted(clash)[0]}")
        stamp = next((i.date_time for i in infos if i.filename == "fgs_verify/__init__.py"),
                     (1980, 1, 1, 0, 0, 0))
        dist_info = [i for i in infos if ".dist-info/" in i.filename]
        for info in infos:
            if info not in dist_info:
                zout.writestr(info, zin.read(info))
        for arcname, data in added.items():
            zi = zipfile.ZipInfo(arcname, date_time=stamp)
            zi.external_attr = 0o644 << 16
            zi.compress_type = zipfile.ZIP_DEFLATED
            zout.writestr(zi, data)
        for info in dist_info:
            if info.filename != record_name:
                zout.writestr(info, zin.read(info))
        rows = [r for r in csv.reader(io.StringIO(zin.read(record_name).decode("utf-8"))) if r]
        own = [r for r in rows if r[0] == record_name]
        rows = [r for r in rows if r[0] != record_name]
        rows += [[n, _record_hash(d), str(len(d))] for n, d in added.items()]
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerows(rows + (own or [[record_name, "", ""]]))
        zout.writestr(zin.getinfo(record_name), buf.getvalue().encode("utf-8"))
