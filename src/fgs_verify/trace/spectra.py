"""The residual spectra of the PSD cross-checks, stored once in ``results.json``.

A statistical RPE case's cross-check (``cases[].cross_check[]``) carries the mean binned
residual PSD it was computed from, for the report's figure. Cases that share a scenario
and a window share that spectrum exactly (the PSD runs are the scenario's), so a project of
many such cases repeated the same series in every case (issue 25: 1.0 MB of 10.6 MB at 682
cases). Schema 3 keeps each distinct spectrum once, in the document's ``spectra`` list, and
a cross-check names its spectrum::

    spectra = share_spectra(cases)        # in place: cross_check[] gets "spectrum": "PSD-01"
    case = with_spectra(case, by_id)      # a copy with f_hz / psd_arcsec2_per_hz back inline

Equal series (the same numbers, already rounded to 6 significant digits by the builder) get
one id; ids count from ``PSD-01`` in the order of first use, so the same results give the
same document.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping

#: The series fields a cross-check entry moves into a shared spectrum.
SERIES = ("f_hz", "psd_arcsec2_per_hz")


def share_spectra(cases: Iterable[dict]) -> list[dict]:
    """Move every cross-check's series into shared spectra, in place: each entry with
    ``f_hz`` loses :data:`SERIES` and gains ``spectrum`` (an id of the returned list).
    Returns ``[{"id", "unit", "f_hz", "psd_arcsec2_per_hz"}]`` (``psd_arcsec2_per_hz``:
    one row per frequency, columns x, y; ``unit`` of the angle, arcsec)."""
    spectra: list[dict] = []
    ids: dict[str, str] = {}
    for case in cases:
        for entry in case.get("cross_check") or ():
            if not isinstance(entry, dict) or entry.get("f_hz") is None:
                continue
            series = {k: entry.pop(k, None) for k in SERIES}
            unit = entry.get("unit", "arcsec")
            key = json.dumps([unit, series["f_hz"], series["psd_arcsec2_per_hz"]])
            if key not in ids:
                ids[key] = f"PSD-{len(ids) + 1:02d}"
                spectra.append({"id": ids[key], "unit": unit, **series})
            entry["spectrum"] = ids[key]
    return spectra


def spectra_by_id(results: Mapping) -> dict[str, dict]:
    """``{id: spectrum}`` of a results document (empty for one without spectra)."""
    return {s["id"]: s for s in results.get("spectra") or ()}


def with_spectra(case: dict, spectra: Mapping[str, dict]) -> dict:
    """``case`` with each cross-check's named spectrum inline again (a shallow copy; the
    case itself when nothing is named). An entry whose spectrum is missing stays without
    series (its figure is not drawn)."""
    checks = case.get("cross_check") or []
    if not any(isinstance(e, dict) and "spectrum" in e for e in checks):
        return case
    inline = []
    for e in checks:
        s = spectra.get(e.get("spectrum")) if isinstance(e, dict) else None
        inline.append({**e, **{k: s[k] for k in SERIES}} if s else e)
    return {**case, "cross_check": inline}
