"""Public simulation API: a model + a :class:`~.scenario.Scenario` -> :class:`SimResult`.

::

    sc = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=310)
    simulate_scenario(model, sc, seed=1)       # or simulate_scenario(model, seed=1, **fields)
    plan = prepare_scenario(model, sc); run_plan(plan, seed)

Many seeds of a scenario run through the campaign executors and the result cache
(:func:`fgs_verify.api.simulate_batch`), not here.

The run length is ``duration_s``; metrics cover the exposure window
``[settle_s, duration_s]`` (``settle_s`` defaults to the model's ``control.settle_s``).
Everything deterministic (plant, controller, estimator, the jitter filters, the gyro grid) is
built once by :func:`prepare_scenario` (memoised on the model content and the scenario
arguments, so callers that ask per batch of seeds get the same plan); each seed then only
draws its random inputs and runs the kernel. A :class:`ScenarioPlan` pickles small (its
per-tick grids are rebuilt where it is used), so executors build it once in the parent and
call :func:`run_plan` in their workers.
"""

from __future__ import annotations

import dataclasses
import hashlib
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from ..control import CONTROLLERS, DiscreteController, build_controller
from ..disturbance.jitter import JitterModel, jitter_from_model, jitter_model
from ..errors import BuildError, SimulationError
from ..estimation import EstimatorDesign, design_estimator
from ..estimation.design import bias_walk_equivalent
from ..plant.fsm import DiscreteFsm, build_fsm
from ..seeds import RandomStreams, random_streams
from ..spec import LoadedModel, ModelSpec
from ..spec.limits import MAX_DURATION_S, run_length_problem  # noqa: F401 (re-exported)
from ..units import MAS_PER_ARCSEC, rad_to_mrad
from .allocator import keep_freed_memory
from .inputs import Disturbance, SensorTiming, draw_sensor_inputs, sensor_timing
from .kernel import SENSOR_MODES
from .loop import run_loop
from .result import Signal, SimResult
from .scenario import Scenario


# MAX_DURATION_S (s) and the tick limit are shared with validation: spec/limits.py


@dataclass(frozen=True)
class ScenarioPlan:
    """Everything about a scenario that does not depend on the seed."""

    spec: ModelSpec
    controller: DiscreteController
    estimator: EstimatorDesign | None
    dfsm: DiscreteFsm
    jacobian_arcsec_per_rad: tuple[float, float]
    sensors: str
    duration_s: float
    settle_s: float
    elevation_deg: float | None
    disturbance: str
    warnings: tuple[str, ...]
    #: the jitter generator's seed-independent part (synthetic disturbance), from ``spec``
    jitter: JitterModel | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # derived here, so ``dataclasses.replace(plan, ...)`` keeps it consistent
        jm = (jitter_model(self.spec.disturbance, float(self.base_rate_hz))
              if self.disturbance == "synthetic" else None)
        object.__setattr__(self, "jitter", jm)

    @cached_property
    def sensor_timing(self) -> SensorTiming | None:
        """The gyro grid of the run (fsc+gyro), built on first use in each process."""
        if self.sensors != "fsc+gyro":
            return None
        return sensor_timing(self.spec.sensors, self.n_ticks, self.base_rate_hz)

    def __getstate__(self) -> dict:
        # per-tick grids stay behind: a worker rebuilds them once (cheaper than shipping)
        state = dict(self.__dict__)
        state.pop("sensor_timing", None)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

    @property
    def base_rate_hz(self) -> int:
        return self.spec.control.base_rate_hz

    @property
    def n_ticks(self) -> int:
        """Ticks k = 0..N-1 with N = round(duration_s * base_rate) + 1."""
        return round(self.duration_s * self.base_rate_hz) + 1

    @property
    def window_start_tick(self) -> int:
        return int(np.ceil(self.settle_s * self.base_rate_hz - 1e-9))


def _spec_of(model: LoadedModel | ModelSpec) -> ModelSpec:
    spec = model.spec if isinstance(model, LoadedModel) else model
    missing = [s for s in ("control", "sensors", "disturbance") if getattr(spec, s) is None]
    if missing:
        raise BuildError(f"model {spec.name!r} has no {', '.join(missing)} section(s); "
                         "the simulator needs control, sensors and disturbance")
    return spec


#: Prepared scenarios kept by :func:`prepare_scenario` (least recently used dropped first).
PLAN_CACHE_SIZE = 16
_PLANS: OrderedDict[str, ScenarioPlan] = OrderedDict()
_PLANS_LOCK = threading.Lock()


def _plan_key(spec: ModelSpec, args: tuple) -> str:
    """SHA-256 of the model's canonical JSON (a frozen, validated spec) and the arguments."""
    h = hashlib.sha256(spec.model_dump_json().encode())
    h.update(repr(args).encode())
    return h.hexdigest()


def scenario_of(scenario: Scenario | None, fields: dict) -> Scenario:
    """``scenario``, or one made of ``fields`` (its field names as keywords), not both."""
    if scenario is None:
        return Scenario(**fields)
    if fields:
        raise TypeError(f"give a Scenario or its fields, not both ({', '.join(fields)})")
    if not isinstance(scenario, Scenario):
        raise TypeError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    return scenario


def prepare_scenario(model: LoadedModel | ModelSpec, scenario: Scenario | None = None, *,
                     use_cache: bool = True, **fields) -> ScenarioPlan:
    """Build plant, controller and estimator for ``scenario`` (or a :class:`Scenario` of
    ``fields``), simulating ``model`` (which already carries ``scenario.overrides``).

    Memoised: the same model content and simulation fields return the same (immutable) plan
    from a small LRU of :data:`PLAN_CACHE_SIZE` entries, so preparing per batch of seeds
    costs a hash, not a design. ``use_cache=False`` (no on-disk LQR cache) always builds anew.
    """
    sc = scenario_of(scenario, fields)
    spec = _spec_of(model)
    try:  # one key for 310, 310.0 and np.float64(310.0) (the Scenario made them floats)
        key = _plan_key(spec, tuple(sc.simulation_fields().values()))
    except (TypeError, ValueError):
        key = None       # not numbers: _prepare says what is wrong
    if not use_cache or key is None:
        return _prepare(spec, sc, use_cache=use_cache)
    with _PLANS_LOCK:
        plan = _PLANS.get(key)
        if plan is not None:
            _PLANS.move_to_end(key)
            return plan
    plan = _prepare(spec, sc, use_cache=True)
    with _PLANS_LOCK:
        _PLANS[key] = plan
        while len(_PLANS) > PLAN_CACHE_SIZE:
            _PLANS.popitem(last=False)
    return plan


def _prepare(spec: ModelSpec, sc: Scenario, *, use_cache: bool) -> ScenarioPlan:
    from ..optics.los import build_los_model

    controller, sensors, duration_s = sc.controller, sc.sensors, sc.duration_s
    elevation_deg, disturbance, settle_s = sc.elevation_deg, sc.disturbance, sc.settle_s

    if controller not in CONTROLLERS:
        raise BuildError(f"unknown controller {controller!r}; choose one of "
                         f"{', '.join(CONTROLLERS)}")
    if sensors not in SENSOR_MODES:
        raise BuildError(f"unknown sensor mode {sensors!r}; choose one of "
                         f"{', '.join(SENSOR_MODES)}")
    if not (isinstance(duration_s, float) and np.isfinite(duration_s) and duration_s > 0):
        raise BuildError(f"duration_s must be > 0, got {duration_s!r}")
    too_long = run_length_problem(duration_s, spec.control.base_rate_hz)
    if too_long:
        raise BuildError(f"{too_long} (memory grows with duration x base rate); split the "
                         "run or use a shorter window")
    if elevation_deg is not None and not (isinstance(elevation_deg, float)
                                          and np.isfinite(elevation_deg)
                                          and 0.0 <= elevation_deg <= 90.0):
        raise BuildError(f"elevation_deg must be within [0, 90] deg, got {elevation_deg!r}")
    ctl = spec.control
    settle = ctl.settle_s if settle_s is None else float(settle_s)
    if not 0.0 <= settle < duration_s:
        raise BuildError(f"settle_s = {settle} s must lie in [0, duration_s = {duration_s} s)")
    jac = np.diag(build_los_model(spec.los).jacobian_arcsec_per_rad())
    jtuple = (float(jac[0]), float(jac[1]))
    fsm = build_fsm(spec.fsm, jtuple)
    ctrl = build_controller(controller, ctl, fsm, jtuple, use_cache=use_cache)
    est = None
    if sensors == "fsc+gyro":
        g, f = spec.sensors.gyro, spec.sensors.fsc
        est = design_estimator(
            ctl.estimator, arw_arcsec_per_sqrt_s=g.arw_arcsec_per_sqrt_s,
            bias_walk_arcsec_per_s_per_sqrt_s=bias_walk_equivalent(
                g.bias_instability_arcsec_per_s, g.bias_correlation_time_s,
                g.rate_random_walk_arcsec_per_s_per_sqrt_s),
            centroid_sigmas_arcsec=tuple(c.centroid_noise_arcsec for c in f.cameras),
            quantum_arcsec=f.quantum_arcsec)
    warnings = tuple(ctrl.notes)
    if sensors == "ideal":
        warnings += ("sensors 'ideal': the controller sees the true centroid at the control "
                     "rate (the paper's MIL); no FSC latency, noise or quantisation",)
    if elevation_deg is not None and disturbance != "synthetic":
        warnings += ("elevation_deg is ignored for replayed telemetry",)
    return ScenarioPlan(spec, ctrl, est, fsm.discretize(1.0 / ctl.base_rate_hz), jtuple,
                        sensors, float(duration_s), settle,
                        None if disturbance != "synthetic" else elevation_deg, disturbance,
                        warnings)


def draw_disturbance(plan: ScenarioPlan, seed: int,
                     streams: RandomStreams | None = None) -> Disturbance:
    """The disturbance of one run: synthetic (stream ``jitter`` of ``streams``, default
    ``random_streams(seed)``; with fsc+gyro also at the plan's gyro times, interpolated in
    the same pass) or replayed telemetry."""
    n, rate = plan.n_ticks, plan.base_rate_hz
    if plan.disturbance == "synthetic":
        streams = random_streams(seed) if streams is None else streams
        timing = plan.sensor_timing
        jit = jitter_from_model(plan.jitter, duration_s=plan.duration_s,
                                elevation_deg=plan.elevation_deg, rng=streams["jitter"],
                                points=None if timing is None else timing.interp)
        if jit.focal_plane_arcsec.shape[0] != n:
            raise SimulationError(f"jitter has {jit.focal_plane_arcsec.shape[0]} samples, "
                                  f"expected {n}")
        return Disturbance(jit.focal_plane_arcsec, jit.elevation_deg, "synthetic", jit,
                           jit.at_points_arcsec)
    path = Path(plan.disturbance)
    try:
        from ..disturbance.telemetry import read_telemetry, replay_focal_plane_arcsec
    except ImportError as exc:
        raise BuildError(f"{path}: telemetry replay is not available in this build "
                         f"({exc})") from None
    load = read_telemetry(path)
    d = replay_focal_plane_arcsec(load.telemetry, np.arange(n) / rate)
    return Disturbance(np.ascontiguousarray(d, dtype=float), None, str(path))


def run_plan(plan: ScenarioPlan, seed: int, *, store_signals: bool = True,
             record_estimator: bool = False) -> SimResult:
    """One seed of a prepared scenario."""
    keep_freed_memory()  # the next run reuses this run's arrays (see sim/allocator.py)
    streams = random_streams(seed)
    dist = draw_disturbance(plan, seed, streams)
    d = dist.focal_plane_arcsec
    inputs = None
    if plan.sensors != "ideal":
        inputs = draw_sensor_inputs(plan.spec.sensors, d, base_rate_hz=plan.base_rate_hz,
                                    streams=streams, with_gyro=plan.sensors == "fsc+gyro",
                                    timing=plan.sensor_timing,
                                    at_gyro_arcsec=dist.at_gyro_arcsec)
    k0 = plan.window_start_tick
    out = run_loop(plan.dfsm, plan.controller, d, sensors=plan.sensors,
                   ticks_per_control=plan.spec.control.ticks_per_control, inputs=inputs,
                   estimator=plan.estimator, record_estimator=record_estimator,
                   store=store_signals, window_start_tick=k0)
    win = out.window
    metrics: dict[str, float] = {}
    for i, ax in enumerate("xy"):
        metrics[f"residual_std_mas_{ax}"] = float(win.std_arcsec[i] * MAS_PER_ARCSEC)
        metrics[f"residual_rms_mas_{ax}"] = float(win.rms_arcsec[i] * MAS_PER_ARCSEC)
        metrics[f"residual_p2v_mas_{ax}"] = float(win.p2v_arcsec[i] * MAS_PER_ARCSEC)
        metrics[f"residual_mean_mas_{ax}"] = float(win.mean_arcsec[i] * MAS_PER_ARCSEC)
        metrics[f"input_std_mas_{ax}"] = float(win.input_std_arcsec[i] * MAS_PER_ARCSEC)
        metrics[f"input_rms_mas_{ax}"] = float(win.input_rms_arcsec[i] * MAS_PER_ARCSEC)
        metrics[f"max_command_mrad_{ax}"] = float(rad_to_mrad(win.max_abs_command_rad[i]))
    metrics["saturated_fraction"] = out.saturated_updates / max(out.controller_updates, 1)
    metrics["exposure_window_s"] = max(win.n_ticks - 1, 0) / plan.base_rate_hz
    metrics["field_rotation_std_arcsec"] = dist.field_rotation_std_arcsec(k0)
    metrics["fsc_frames_used"] = float(out.frames_used)
    signals: dict[str, Signal] = {}
    frames: dict[str, Signal] = {}
    time_s = np.zeros(0)
    if store_signals:
        time_s = np.arange(plan.n_ticks) / plan.base_rate_hz
        signals = {
            "residual_arcsec": Signal(out.residual_arcsec, "arcsec",
                                      "residual centroid on the focal plane, FGS on"),
            "input_arcsec": Signal(np.asarray(d), "arcsec", "input jitter, FGS off"),
            "command_mrad": Signal(rad_to_mrad(out.command_rad), "mrad",
                                   "saturated FSM command (theta, phi)"),
            "estimate_arcsec": Signal(out.estimate_arcsec, "arcsec",
                                      "centroid error the controller used"),
        }
        if inputs is not None and inputs.frame_delivery.size:
            frames = {"delivery_s": Signal(inputs.frame_delivery / plan.base_rate_hz, "s"),
                      "centroid_arcsec": Signal(out.frames_arcsec, "arcsec",
                                                "FSC centroid as delivered (camera mean)")}
    if record_estimator and out.estimator_trace.size:
        frames["estimator_trace"] = Signal(out.estimator_trace, "arcsec, arcsec/s, variances",
                                           "[d, b, P_dd, P_db, P_bb] per gyro sample")
        frames["gyro_time_s"] = Signal(inputs.gyro_time_s, "s")
        frames["gyro_bias_arcsec_per_s"] = Signal(inputs.gyro_bias_arcsec_per_s, "arcsec/s")
    return SimResult(model=plan.spec.name, controller=plan.controller.name,
                     sensors=plan.sensors, seed=int(seed), duration_s=plan.duration_s,
                     settle_s=plan.settle_s, elevation_deg=dist.elevation_deg,
                     disturbance=dist.source, base_rate_hz=plan.base_rate_hz,
                     controller_rate_hz=plan.spec.control.controller_rate_hz,
                     metrics=metrics, time_s=time_s, signals=signals, frames=frames,
                     warnings=plan.warnings)


def simulate_scenario(model: LoadedModel | ModelSpec, scenario: Scenario | None = None, *,
                      seed: int, store_signals: bool = True, **fields) -> SimResult:
    """Run one closed-loop scenario: ``scenario`` (or a :class:`Scenario` of ``fields``:
    ``controller``, ``sensors``, ``duration_s``, ``settle_s``, ``elevation_deg``,
    ``disturbance``) for ``seed`` (non-negative int; all randomness derives from it).
    ``store_signals=False`` skips the per-tick signals (metrics are identical)."""
    return run_plan(prepare_scenario(model, scenario_of(scenario, fields)), seed,
                    store_signals=store_signals)


def warm_copy(plan: ScenarioPlan) -> ScenarioPlan:
    """A short synthetic copy of ``plan`` (settle + 1 s): running it compiles, or loads from
    numba's cache, every compiled function ``plan``'s runs use (same types, small arrays),
    e.g. in a parent process before it forks its workers."""
    return dataclasses.replace(plan, duration_s=min(plan.duration_s, plan.settle_s + 1.0),
                               disturbance="synthetic")
