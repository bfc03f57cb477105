"""Compare two ``results.json`` files bit for bit, apart from what may differ between runs.

::

    python benchmarks/compare_results.py BASE/results.json NEW/results.json
    python benchmarks/compare_results.py --run BASE_SRC NEW_SRC PROJECT   # run both, compare
    python benchmarks/compare_results.py --digest-format BASE/results.json NEW/results.json

Ignored: ``generated_at``, ``provenance.git`` (commit, dirty flag), ``provenance.simulation_code``
(a digest of the source files: different code by construction), ``provenance.render_notes``
and ``provenance.cache_notes``. Everything else — every value, every float's bits (JSON
floats are written by ``repr``, which round-trips), key order included — must be equal.
Exit 0 when equal, 1 with the differing paths otherwise.

``--digest-format``: BASE is a schema-1 document (before the one digest format, 320f10e)
and NEW a schema-2 one; BASE is first given exactly the format change
(:func:`digest_format_change`: ``schema_version`` 2, the bare hex file digests of
``provenance.files``, ``requirements[].sha256``, ``cases[].sha256`` and
``cases[].model_sha256`` prefixed ``sha256:``), so any other difference is reported.

``--run`` runs ``fgs-verify run --no-cache --format json`` of PROJECT with each source tree
first on ``PYTHONPATH`` on every executor (serial, processes x2, dask x2 when installed)
and compares each against the base's serial run.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

IGNORED_PROVENANCE = ("git", "simulation_code", "render_notes", "cache_notes")


def comparable(doc: dict) -> dict:
    """``doc`` without the fields that may differ between equal runs (module docstring)."""
    out = {k: v for k, v in doc.items() if k != "generated_at"}
    out["provenance"] = {k: v for k, v in doc.get("provenance", {}).items()
                         if k not in IGNORED_PROVENANCE}
    return out


def digest_format_change(old: dict) -> dict:
    """A schema-1 document with exactly the schema-2 digest-format change applied (module
    docstring), written out field by field rather than by fgs-verify's own upgrade."""
    new = json.loads(json.dumps(old))
    assert new["schema_version"] == 1, "BASE is not a schema-1 document"
    new["schema_version"] = 2
    prov = new["provenance"]
    prov["files"] = {k: "sha256:" + v for k, v in prov["files"].items()}
    for r in new["requirements"]:
        r["sha256"] = "sha256:" + r["sha256"]
    for c in new["cases"]:
        c["sha256"] = "sha256:" + c["sha256"]
        if c["model_sha256"] is not None:
            c["model_sha256"] = "sha256:" + c["model_sha256"]
    return new


def differences(a, b, path: str = "") -> list[str]:
    """Paths where ``a`` and ``b`` differ (type, keys and key order, values)."""
    if type(a) is not type(b):
        return [f"{path or '.'}: {type(a).__name__} vs {type(b).__name__}"]
    if isinstance(a, dict):
        if list(a) != list(b):
            return [f"{path or '.'}: keys {sorted(set(a) ^ set(b)) or 'in another order'}"]
        return [d for k in a for d in differences(a[k], b[k], f"{path}.{k}")]
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{path}: {len(a)} vs {len(b)} items"]
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in differences(x, y, f"{path}[{i}]")]
    if isinstance(a, float) and a != a and b != b:   # NaN == NaN here
        return []
    return [] if a == b else [f"{path}: {a!r} vs {b!r}"]


def compare_files(base: Path, new: Path, digest_format: bool = False) -> list[str]:
    def load(p: Path) -> dict:
        return json.loads(p.read_text(encoding="utf-8"))

    old = load(base)
    if digest_format:
        old = digest_format_change(old)
    return differences(comparable(old), comparable(load(new)))


def _run(src: str, project: str, out: Path, executor: str, jobs: int) -> Path:
    env = {**os.environ, "PYTHONPATH": src, "FGS_VERIFY_RENDER_WORKER": "0"}
    cmd = [sys.executable, "-m", "fgs_verify", "run", "--project", project, "--no-cache",
           "--format", "json", "--no-progress", "--out", str(out), "--executor", executor,
           "--jobs", str(jobs)]
    subprocess.run(cmd, env=env, check=False, capture_output=True)
    return out / "results.json"


def main(argv: list[str]) -> int:
    if argv[:1] == ["--run"]:
        base_src, new_src, project = argv[1:4]
        executors = [("serial", 1), ("processes", 2)]
        import importlib.util

        if importlib.util.find_spec("distributed") is not None:
            executors.append(("dask", 2))
        bad = 0
        with tempfile.TemporaryDirectory() as tmp:
            ref = _run(base_src, project, Path(tmp) / "base-serial", "serial", 1)
            for kind, jobs in executors:
                for name, src in (("base", base_src), ("new", new_src)):
                    if name == "base" and kind == "serial":
                        continue
                    got = _run(src, project, Path(tmp) / f"{name}-{kind}", kind, jobs)
                    diffs = compare_files(ref, got)
                    print(f"{name} {kind} x{jobs}: "
                          + ("identical" if not diffs else f"{len(diffs)} differences"))
                    for d in diffs[:20]:
                        print(f"    {d}")
                    bad += bool(diffs)
        return 1 if bad else 0
    digest_format = argv[:1] == ["--digest-format"]
    if digest_format:
        argv = argv[1:]
    diffs = compare_files(Path(argv[0]), Path(argv[1]), digest_format)
    for d in diffs[:50]:
        print(d)
    print("identical" if not diffs else f"{len(diffs)} differences")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
