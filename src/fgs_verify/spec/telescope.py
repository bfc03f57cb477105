"""Schema of the ``telescope``: section of a model file — issue 6 (optical design for GB-OTA).

Placeholder so the top-level schema imports; the module's owner replaces this class.
"""

from __future__ import annotations

from .base import StrictModel


class TelescopeSpec(StrictModel):
    """Section not defined yet."""
