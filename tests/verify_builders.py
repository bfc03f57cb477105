"""Small builders for the verification tests: projects in a temp folder, fake simulators."""

from __future__ import annotations

import shutil
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def write(path: Path, text: str) -> Path:
    """Write dedented ``text`` to ``path`` (parents created)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return path


def empty_project(tmp: Path, model: str = "superbit") -> Path:
    """requirements/, verification/ and models/<model>.yaml copied from the repository."""
    (tmp / "requirements").mkdir(parents=True, exist_ok=True)
    (tmp / "verification").mkdir(parents=True, exist_ok=True)
    (tmp / "models").mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "models" / f"{model}.yaml", tmp / "models" / f"{model}.yaml")
    write(tmp / "requirements" / "_science_objectives.yaml", """
        objectives:
          - id: SCI-A-01
            title: Objective A
        """)
    return tmp


def copy_shipped_project(tmp: Path) -> Path:
    """A copy of the shipped requirements, cases and models."""
    for name in ("requirements", "verification", "models"):
        shutil.copytree(REPO / name, tmp / name)
    return tmp


def requirement(rid: str, *, metric: str = "los_residual_std", op: str = "<",
                threshold: str = "0.03 arcsec", conditions: str = "{axis: both-max}",
                parents: str = "[SCI-A-01]", statement: str = "The FGS shall hold still.",
                extra: str = "") -> str:
    return f"""\
id: {rid}
title: Requirement {rid}
statement: "{statement}"
parents: {parents}
method: analysis
criteria:
  - id: main
    metric: {metric}
    operator: "{op}"
    threshold: {threshold}
    conditions: {conditions}
{extra}"""


def sim_case(cid: str, verifies: str, *, runs: int = 3, seed: int = 1, statistic: str = "max",
             controller: str = "lqr", sensors: str = "fsc+gyro", metric: str = "los_residual_std",
             elevation: str = "null", extra: str = "", model: str = "superbit") -> str:
    return f"""\
id: {cid}
title: Case {cid}
verifies: {verifies}
scenario:
  model: {model}
  controller: {controller}
  sensors: {sensors}
  duration_s: 20.0
  elevation_deg: {elevation}
  monte_carlo: {{runs: {runs}, seed: {seed}}}
window: {{settle_s: 2.0}}
metric: {metric}
statistic: {statistic}
{extra}"""


@dataclass(frozen=True)
class FakeSignal:
    values: np.ndarray
    unit: str


@dataclass(frozen=True)
class FakeResult:
    metrics: dict
    time_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    signals: dict = field(default_factory=dict)


class FakeSimulator:
    """A :class:`~fgs_verify.campaign.mock.MockExecutor` handler that counts calls; metrics
    are a function of (controller, sensors, seed, elevation). ``executor()`` is the mock
    executor to hand to ``run_verification`` (planning, cache, products run for real)."""

    def __init__(self, std_mas=lambda kw, seed: 10.0 + seed, fail_for: str | None = None,
                 nan_for: str | None = None, window_s: float = 18.0):
        self.calls: list[dict] = []
        self.std_mas = std_mas
        self.fail_for = fail_for
        self.nan_for = nan_for
        self.window_s = window_s

    def executor(self):
        from fgs_verify.campaign.mock import MockExecutor

        return MockExecutor(self, name=type(self).__name__)

    def __call__(self, model, scenario, seed: int, store_signals: bool):
        kw = scenario.simulation_fields()
        self.calls.append({"seeds": [seed], "store_signals": store_signals, **kw})
        if self.fail_for and kw["controller"] == self.fail_for:
            raise RuntimeError("kernel diverged")
        v = float("nan") if kw["controller"] == self.nan_for else self.std_mas(kw, seed)
        m = {f"residual_{k}_mas_{a}": v for k in ("std", "rms", "p2v") for a in "xy"}
        m["residual_std_mas_x"] = v / 2.0
        m.update(exposure_window_s=self.window_s, saturated_fraction=0.0,
                 max_command_mrad_x=0.1, max_command_mrad_y=0.2,
                 field_rotation_std_arcsec=0.3)
        t = np.arange(200) * 0.1 if store_signals else np.zeros(0)
        sig = ({"residual_arcsec": FakeSignal(np.column_stack([np.sin(t), np.cos(t)]) * 0.01,
                                              "arcsec")} if store_signals else {})
        return FakeResult(m, t, sig)

    @property
    def simulations(self) -> int:
        return len(self.calls)


class MissingSimulator:
    """A simulator whose API does not exist yet: its executor's plan preparation raises
    ``ImportError`` (the cases become ``not_run``)."""

    REASON = "simulation API fgs_verify.sim.api.simulate_batch is not available (test)"

    def executor(self):
        from fgs_verify.campaign.mock import MockExecutor

        def prepare(model, scenario):
            raise ImportError(self.REASON)

        return MockExecutor(self, prepare=prepare, name="missing")

    def __call__(self, *a, **k):  # pragma: no cover - never called
        raise AssertionError("must not be called when unavailable")
