"""Reports from a results document: HTML, PDF, JUnit XML, results JSON, traceability CSV.

One view model (:mod:`.view`) feeds the HTML and PDF; JUnit, JSON and CSV read the results
document directly. :func:`write_reports` renders everything first and then moves the files
into place, so a failed render never leaves a half-written report.
"""

from .writer import OUTPUTS, render_all, write_atomically, write_reports

__all__ = ["OUTPUTS", "render_all", "write_atomically", "write_reports"]
