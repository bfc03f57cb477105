"""The report's document control: number, revision, title and approvers (project settings).

A project states them in ``<project>/project.yaml`` (optional; every field has a default)::

    document:
      id: GB-FGS-VR-001          # document number on the cover and every page
      revision: B                # the issue of the document
      title: GigaBIT FGS verification report
      approvers:                 # the cover's approval block (a signature column is left blank)
        - {role: Prepared, name: A. Engineer}
        - {role: Checked, name: ""}
        - {role: Approved, name: ""}
      pdf_tags: false            # true: a tagged (accessible) PDF, about 4x the bytes

:func:`load_document_settings` validates the file (a located error, exit 2, before anything
runs); :class:`DocumentSettings` defaults describe an unconfigured project. The date on the
cover is the run's date (the time these results were first rendered), not a setting.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from ..spec.base import StrictModel

#: The project settings file, relative to the project folder.
PROJECT_FILE = "project.yaml"

_ID_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9._/-]*$"


class Approver(StrictModel):
    """One row of the approval block."""

    role: str = Field(min_length=1, max_length=40, description="e.g. Prepared, Checked")
    name: str = Field("", max_length=80, description="who signs (empty: to be filled in)")


def _default_approvers() -> list[Approver]:
    return [Approver(role="Prepared"), Approver(role="Checked"), Approver(role="Approved")]


class DocumentSettings(StrictModel):
    """Document control of the verification report."""

    id: str = Field("FGS-VR-001", min_length=1, max_length=40, pattern=_ID_PATTERN,
                    description="document number: letters, digits, . _ / - (<= 40)")
    revision: str = Field("draft", min_length=1, max_length=16,
                          description="revision (issue) of the document")
    title: str = Field("GigaBIT FGS verification report", min_length=1, max_length=120)
    approvers: list[Approver] = Field(default_factory=_default_approvers, max_length=8)
    pdf_tags: bool = Field(
        False, description="tag the PDF's structure for accessibility (screen readers, "
                           "reflow). Off by default: PDF/A-2b needs no tags, and they are "
                           "most of a large report's bytes (9 of 12 MB at 682 cases)")


class ProjectSettings(StrictModel):
    """``project.yaml``: project-wide settings (the report's document control)."""

    document: DocumentSettings = Field(default_factory=DocumentSettings)


def load_document_settings(project_root: str | Path | None) -> DocumentSettings:
    """The project's document settings (defaults when ``project.yaml`` is absent); a file
    that does not validate raises a located :class:`~fgs_verify.errors.SpecError`."""
    if project_root is None:
        return DocumentSettings()
    path = Path(project_root) / PROJECT_FILE
    if not path.is_file():
        return DocumentSettings()
    from ..spec.validation import validate_document
    from ..spec.yaml_source import load_yaml

    doc = load_yaml(path)
    if doc.data is None:   # an empty file: the defaults
        return DocumentSettings()
    return validate_document(doc, ProjectSettings).document
