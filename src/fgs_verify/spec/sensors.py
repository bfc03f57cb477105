"""Schema of the ``sensors``: section of a model file — issue 3 (FSC and gyro models).

Placeholder so the top-level schema imports; the module's owner replaces this class.
"""

from __future__ import annotations

from .base import StrictModel


class SensorsSpec(StrictModel):
    """Section not defined yet."""
