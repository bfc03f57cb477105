"""The robust section's Sobol chart fits a page of the PDF however many assumptions a case
has (25 in the shipped robust case made the stacked chart 18 in tall, and the PDF cut it)."""

from __future__ import annotations

import pytest

from fgs_verify.report.robust_plots import draw_sobol, sobol_size_in

#: A4 text height in the Typst template, inches (297 mm less the margins), with room to spare.
PAGE_TEXT_IN = 9.0


def _payload(n: int, panels: int = 2) -> dict:
    names = [f"assumption {i}" for i in range(n)]
    panel = {"names": names, "first": [0.1] * n, "first_conf": [0.05] * n,
             "total": [0.2] * n, "total_conf": [0.05] * n, "conf_level": 0.95}
    return {"case": "VC-X", "runs": 8 * (n + 2), "drawing": 3,
            "panels": [dict(panel, title=t) for t in
                       ("of the metric (mas)", "of the failure indicator")[:panels]]}


@pytest.mark.parametrize("n", [1, 8, 25, 60])
def test_the_chart_fits_a_page_and_names_every_assumption(n):
    p = _payload(n)
    width, height = sobol_size_in(p)
    assert width <= 7.0 and height <= PAGE_TEXT_IN
    fig = draw_sobol(p)
    assert tuple(fig.get_size_inches()) == pytest.approx((width, height))
    first, *others = fig.axes
    labels = [t.get_text() for t in first.get_yticklabels()]
    assert labels == p["panels"][0]["names"]            # top to bottom, in the record's order
    # side by side on one assumption axis: every panel spans the same rows
    assert all(ax.get_ylim() == first.get_ylim() for ax in others)
    assert len(fig.axes) == 2
