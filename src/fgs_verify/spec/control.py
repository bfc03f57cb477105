"""Schema of the ``control``: section of a model file — issue 4 (estimator, controllers, simulation rates).

Placeholder so the top-level schema imports; the module's owner replaces this class.
"""

from __future__ import annotations

from .base import StrictModel


class ControlSpec(StrictModel):
    """Section not defined yet."""
