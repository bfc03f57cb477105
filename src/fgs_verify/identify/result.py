"""What an identification returns: :class:`Identified` values and :class:`IdentificationError`."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import BuildError

#: Two-sided 95 % normal quantile (the intervals are 95 %).
Z95 = 1.959963984540054


class IdentificationError(BuildError):
    """A record that cannot inform a parameter (too short, uninformative, no convergence).

    The message names the file and the reason; the CLI exits 2 and writes nothing."""


#: The optional libraries identification uses (the ``identify`` extra).
INSTALL_HINT = "pip install 'fgs-verify[identify]'"


def optional_module(name: str):
    """``importlib.import_module(name)``, or :class:`IdentificationError` naming the install
    command (exit 2, nothing written) when the ``identify`` extra is not installed."""
    import importlib

    try:
        return importlib.import_module(name)
    except ImportError:
        raise IdentificationError(f"identification needs {name.split('.')[0]}, which is not "
                                  f"installed: {INSTALL_HINT}") from None


@dataclass(frozen=True)
class Source:
    """A telemetry file an identification used: its name, the digest of its bytes
    (``sha256:<hex>``, the one digest format: ``campaign.fingerprint.file_digest``, which
    this layer cannot import) and whether it is synthetic."""

    file: str
    sha256: str
    synthetic: bool

    @classmethod
    def of(cls, path: str | Path, synthetic: bool) -> Source:
        h = hashlib.sha256()
        with Path(path).open("rb") as fh:
            for chunk in iter(lambda: fh.read(1 << 20), b""):
                h.update(chunk)
        return cls(file=Path(path).name, sha256="sha256:" + h.hexdigest(),
                   synthetic=bool(synthetic))


@dataclass(frozen=True)
class Identified:
    """One identified parameter.

    ``path``: the dotted ``--set`` path of the model field (``fsm.damping_ratio.x``), or a
    name under ``identified.`` when the model has no such field (``written`` False, e.g. the
    FSM delay); ``value`` in ``unit`` (the model field's unit); ``interval`` the 95 %
    interval; ``method`` how; ``quality`` the fit figures (fit %, Ljung-Box p, ...)."""

    path: str
    value: float
    unit: str
    interval: tuple[float, float]
    method: str
    quality: dict[str, float | str] = field(default_factory=dict)
    source: Source | None = None
    written: bool = True
    note: str = ""

    def with_source(self, source: Source) -> Identified:
        return Identified(self.path, self.value, self.unit, self.interval, self.method,
                          dict(self.quality), source, self.written, self.note)

    def to_json(self) -> dict:
        d = {"path": self.path, "value": self.value, "unit": self.unit,
             "interval_95": list(self.interval), "method": self.method,
             "quality": dict(self.quality), "written_to_model": self.written}
        if self.source is not None:
            d["source"] = {"file": self.source.file, "sha256": self.source.sha256,
                           "synthetic": self.source.synthetic}
        if self.note:
            d["note"] = self.note
        return d


def normal_interval(value: float, std: float, lo: float = -float("inf"),
                    hi: float = float("inf")) -> tuple[float, float]:
    """``value +- 1.96 std`` clipped to ``[lo, hi]`` (a parameter's physical range)."""
    return (max(lo, value - Z95 * std), min(hi, value + Z95 * std))


__all__ = ["Z95", "IdentificationError", "Identified", "Source", "normal_interval"]
