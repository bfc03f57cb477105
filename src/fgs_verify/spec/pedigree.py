"""Schema of the ``pedigree:`` section of a model file: where each parameter comes from.

Every model parameter has a pedigree (NASA-STD-7009A "input pedigree"): ``paper`` (the
source paper), ``datasheet`` (a vendor's figure), ``assumption`` (a modelling choice) or
``identified`` (fitted to measured data by ``fgs-verify identify``, with the source file,
its sha256, the method, the 95 % interval, the fit quality and the date). ``parameters``
maps a dotted ``--set`` path (``fsm.damping_ratio`` covers ``fsm.damping_ratio.x`` and
``.y``; the longest matching prefix wins) to its record; parameters not listed have the
``default`` pedigree.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from .base import StrictModel, ranged

PedigreeKind = Literal["paper", "datasheet", "assumption", "identified"]


class ParameterPedigree(StrictModel):
    """One parameter's (or one subtree's) pedigree."""

    pedigree: PedigreeKind
    source: str = Field("", description="paper section / table, datasheet, or the telemetry "
                                        "file (path relative to the model file)")
    sha256: str | None = Field(None, pattern=r"^(sha256:)?[0-9a-f]{64}$",
                               description="digest of the source file (identified): "
                                           "sha256:<hex>, or the bare hex an older "
                                           "identify wrote")
    synthetic: bool | None = Field(None, description="the source file says synthetic: true")
    method: str = ""
    interval_95: list[ranged(-1.0e15, 1.0e15, "the parameter's unit (field unit)",
                             "bound of the 95 % interval")] | None = Field(
        None, min_length=2, max_length=2)
    unit: str = ""
    quality: dict[str, Any] = Field(default_factory=dict)
    date: str | None = None


class PedigreeSpec(StrictModel):
    """The model's parameter pedigrees (module docstring)."""

    default: PedigreeKind = "assumption"
    parameters: dict[str, ParameterPedigree] = Field(default_factory=dict)

    def of(self, path: str) -> ParameterPedigree:
        """The record that covers ``path`` (longest matching prefix), else the default."""
        best, best_len = None, -1
        for key, rec in self.parameters.items():
            if (path == key or path.startswith(key + ".")) and len(key) > best_len:
                best, best_len = rec, len(key)
        return best if best is not None else ParameterPedigree(pedigree=self.default)


def identified_sources(spec) -> list[dict]:
    """The distinct source files of the model's identified parameters: file (as recorded,
    relative to the model file), sha256, synthetic, and the parameters they gave."""
    by: dict[tuple, list[str]] = {}
    for path, rec in spec.pedigree.parameters.items():
        if rec.pedigree == "identified" and rec.sha256:
            by.setdefault((rec.source, rec.sha256, bool(rec.synthetic)), []).append(path)
    return [{"file": f, "sha256": h, "synthetic": s, "parameters": sorted(ps)}
            for (f, h, s), ps in sorted(by.items())]


__all__ = ["ParameterPedigree", "PedigreeKind", "PedigreeSpec", "identified_sources"]
