"""P, PID and LQR control of the FSM, each compiled to one discrete form for the kernel."""

from .build import CONTROLLERS, build_controller
from .discrete import DiscreteController, null_controller
from .lqr import SIGN_NOTE

__all__ = [
           "CONTROLLERS",
           "SIGN_NOTE",
           "DiscreteController",
           "build_controller",
           "null_controller",
]
