"""Small, fast projects for the campaign tests (cache, executors, status, diff).

Simulation cases run 3 s of the real simulator (2 s exposure window after 1 s settling), so
a Monte Carlo of tens of seeds takes well under a second once the kernel is compiled.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from verify_builders import REPO, empty_project, requirement, sim_case, write

DURATION_S = 3.0
SETTLE_S = 1.0


def short_case(cid: str, verifies: str, **kw) -> str:
    """``verify_builders.sim_case`` shortened to :data:`DURATION_S` s (``SETTLE_S`` settle)."""
    return (sim_case(cid, verifies, **kw).replace("duration_s: 20.0", f"duration_s: {DURATION_S}")
            .replace("settle_s: 2.0", f"settle_s: {SETTLE_S}"))


def optics_case(cid: str, verifies: str, *, model: str = "superbit") -> str:
    return f"""\
id: {cid}
title: Optics case {cid}
verifies: {verifies}
scenario: {{model: {model}}}
metric: field_of_view
"""


def small_project(tmp: Path, *, runs: int = 4, second_model: bool = False) -> Path:
    """GB-FGS-010 (stability, parent SCI-A-01) <- GB-FGS-020 (window, parent GB-FGS-010),
    GB-OTA-020 (field of view); cases VC-FGS-010-01 (simulation), VC-FGS-020-01 (same
    scenario), VC-OTA-020-01 (optics). ``second_model``: a copy of superbit as
    ``other.yaml`` and a case VC-FGS-010-02 using it."""
    root = empty_project(tmp)
    write(root / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", threshold="0.3 arcsec"))
    write(root / "requirements" / "GB-FGS-020.yaml",
          requirement("GB-FGS-020", metric="exposure_window", op=">=", threshold="1.5 s",
                      conditions="{}", parents="[GB-FGS-010]",
                      statement="The window shall be long enough."))
    write(root / "requirements" / "GB-OTA-020.yaml",
          requirement("GB-OTA-020", metric="field_of_view", op=">=", threshold="0.01 deg2",
                      conditions="{}", statement="The field shall be wide."))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          short_case("VC-FGS-010-01", "[GB-FGS-010]", runs=runs))
    write(root / "verification" / "VC-FGS-020-01.yaml",
          short_case("VC-FGS-020-01", "[GB-FGS-020]", runs=runs, metric="exposure_window",
                     statistic="min"))
    write(root / "verification" / "VC-OTA-020-01.yaml",
          optics_case("VC-OTA-020-01", "[GB-OTA-020]"))
    if second_model:
        text = (REPO / "models" / "superbit.yaml").read_text(encoding="utf-8")
        (root / "models" / "other.yaml").write_text(
            text.replace("name: superbit", "name: other", 1), encoding="utf-8")
        write(root / "verification" / "VC-FGS-010-02.yaml",
              short_case("VC-FGS-010-02", "[GB-FGS-010]", model="other", runs=runs))
    return root


def edit(path: Path, old: str, new: str, count: int = 1) -> None:
    """Replace ``old`` by ``new`` in a file (``old`` must be there)."""
    text = path.read_text(encoding="utf-8")
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, count), encoding="utf-8")


def copy_tree(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    return dst


def strip_volatile(doc: dict) -> dict:
    """The results document without its timestamp (the only field allowed to differ)."""
    doc = dict(doc)
    doc.pop("generated_at", None)
    return doc
