"""A small, self-contained project for the trade tests: the shipped GigaBIT model, one
GB-FGS-010-style requirement and a short version of its verdict case (so a trade point is
a few short simulations), and the shipped trade files."""

from __future__ import annotations

import shutil
import textwrap
from pathlib import Path

from verify_builders import REPO, write

CASE_ID = "VC-FGS-010-01"


def trade_project(tmp: Path, *, duration_s: float = 40.0, settle_s: float = 10.0,
                  threshold: str = "30 mas", seed: int = 1000) -> Path:
    """A project under ``tmp`` whose verdict case simulates ``duration_s`` seconds."""
    (tmp / "models").mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "models" / "gigabit.yaml", tmp / "models" / "gigabit.yaml")
    shutil.copytree(REPO / "trades", tmp / "trades")
    write(tmp / "requirements" / "_science_objectives.yaml", """
        objectives:
          - id: SCI-A-01
            title: Objective A
        """)
    set_threshold(tmp, threshold)
    write(tmp / "verification" / f"{CASE_ID}.yaml", f"""
        id: {CASE_ID}
        title: LOS stability, LQR with FSC + gyro (short)
        verifies: [GB-FGS-010]
        scenario:
          model: gigabit
          controller: lqr
          sensors: fsc+gyro
          duration_s: {duration_s}
          monte_carlo: {{runs: 3, seed: {seed}}}
        window: {{settle_s: {settle_s}}}
        metric: los_residual_std
        statistic: p95
        """)
    return tmp


def set_threshold(root: Path, threshold: str) -> None:
    """(Re)write the requirement GB-FGS-010 with ``threshold``."""
    write(root / "requirements" / "GB-FGS-010.yaml", f"""
        id: GB-FGS-010
        title: LOS stability
        statement: The FGS shall hold the LOS to {threshold} in both axes.
        parents: [SCI-A-01]
        method: analysis
        criteria:
          - id: rms-both-axes
            metric: los_residual_std
            operator: "<"
            threshold: {threshold}
            conditions: {{axis: both-max}}
        """)


def write_trade(root: Path, name: str, body: str) -> Path:
    """``trades/<name>.yaml`` with ``name:`` and ``body`` (YAML, dedented)."""
    return write(root / "trades" / f"{name}.yaml",
                 f"name: {name}\n" + textwrap.dedent(body).lstrip("\n"))
