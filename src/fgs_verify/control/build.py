"""Build the named controller of a model for the simulation's time base."""

from __future__ import annotations

from ..errors import BuildError
from ..plant.fsm import FsmModel
from ..spec.control import ControlSpec
from .discrete import DiscreteController
from .lqr import design_lqr
from .p import design_p
from .pid import design_pid

CONTROLLERS = ("p", "pid", "lqr")


def build_controller(name: str, control: ControlSpec, fsm: FsmModel,
                     jacobian_arcsec_per_rad: tuple[float, float], *,
                     use_cache: bool = True) -> DiscreteController:
    """Compile controller ``name`` ("p" | "pid" | "lqr") at ``control.controller_rate_hz``.

    ``fsm`` is the continuous plant (its ``c`` must use the same arcsec/rad sensitivities);
    every controller saturates at ``fsm.command_limit_rad``.
    """
    ts_s = 1.0 / control.controller_rate_hz
    if name == "p":
        return design_p(control.p, jacobian_arcsec_per_rad, ts_s, fsm.command_limit_rad)
    if name == "pid":
        return design_pid(control.pid, jacobian_arcsec_per_rad, ts_s, fsm.command_limit_rad)
    if name == "lqr":
        return design_lqr(control.lqr, fsm.discretize(ts_s, with_delay=False),
                          jacobian_arcsec_per_rad,
                          use_cache=use_cache)
    raise BuildError(f"unknown controller {name!r}; choose one of {', '.join(CONTROLLERS)}")
