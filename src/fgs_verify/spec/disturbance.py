"""Schema of the ``disturbance``: section of a model file — issue 3 (balloon jitter generator).

Placeholder so the top-level schema imports; the module's owner replaces this class.
"""

from __future__ import annotations

from .base import StrictModel


class DisturbanceSpec(StrictModel):
    """Section not defined yet."""
