"""The results document (``results.json``) as a typed model, and its published schema.

::

    doc = ResultsDocument.model_validate(results)      # typed access: doc.cases[0].verdict
    check_results(results)                              # validate, return the same dict
    doc.as_json()                                       # back to the JSON values (a dict)
    results_schema()                                    # JSON Schema (``fgs-verify schema``)

A ``results.json`` on disk is read through :func:`fgs_verify.trace.reading.load_results`
(size bound, UTF-8, strict JSON types, finite numbers, schema 1 upgraded) and nowhere else.

``verify.results.build_results`` assembles the document as plain JSON values and checks it
here before anything is written, so a field added without being declared, or a value of the
wrong type, fails the run's own tests instead of a reader's. Every level that this project
defines is closed (``extra="forbid"``); what another room owns and describes itself — a
criterion's statistics, the PSD cross-check, evidence curves, the consistency analysis,
the inputs' validated contents — is an open JSON value here.

Validation never rewrites the document: readers get the dict they were given (so
``results.json`` stays byte-for-byte what the builder made); :class:`ResultsDocument`
instances are for typed reading (``status``, ``diff``, ``report``), and
:meth:`ResultsDocument.as_json` gives back the same JSON values.

Schema 3 (this one) keeps each distinct PSD cross-check spectrum once (``spectra``, named by
``cases[].cross_check[].spectrum``, :mod:`.spectra`) and records the inputs' long texts by
digest (``inputs[].content``, :func:`.inputs.condensed`); schema 2 repeated both, and is
upgraded on read. Schema 2 and later write every digest as ``sha256:<hex>``
(:data:`Digest`); schema 1 wrote the file digests (``provenance.files``,
``requirements[].sha256``, ``cases[].sha256`` and ``model_sha256``) as bare hex and is
upgraded on read too. Every number this project
types must be finite (``NaN`` / ``inf`` are refused; the writer puts ``null`` for them,
and only the fields typed ``... | None`` may be null).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

SCHEMA = "fgs-verify/results"
SCHEMA_VERSION = 3

Verdict = Literal["pass", "fail", "inconclusive", "error", "not_run"]
Status = Literal["verified", "failed", "partial", "not_verified"]
RunStatus = Literal["ok", "not_run", "inconclusive", "error"]
Json = Any
#: A file or content digest, the one format: ``sha256:`` and 64 lowercase hex digits.
Digest = Annotated[str, Field(pattern=r"^sha256:[0-9a-f]{64}$")]


class _Closed(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Git(_Closed):
    commit: str = Field(description="commit of the repository holding the project, or 'unknown'")
    dirty: bool | None = Field(description="uncommitted changes (None: not a git checkout)")


class SimulationCode(_Closed):
    """The code identity of the simulations (``campaign.fingerprint.code_identity``)."""

    version: str
    source_digest: Digest
    environment: dict[str, Json] = Field(description="python, numpy, scipy, numba, llvmlite "
                                                     "versions, machine, CPU target")


class Provenance(_Closed):
    """What made the document: versions, options, the input files' byte digests."""

    git: Git
    package_version: str
    python: str
    numpy: str
    options: dict[str, Json] = Field(description="run options: only, max_runs, overrides")
    files: dict[str, Digest] = Field(description="project-relative path -> sha256:<hex> of "
                                                 "the file's bytes")
    simulation_code: SimulationCode = Field(description="code identity of the simulations "
                                                        "(version, source digest, numeric "
                                                        "environment)")
    cache_notes: list[str] | None = None
    render_notes: list[str] | None = None


class Summary(_Closed):
    requirements: dict[Status, int]
    cases: dict[Verdict, int]
    simulations: int
    scenarios: int
    exit_code: int = Field(description="0 when every requirement in the run is verified, "
                                       "else 1")


class Objective(_Closed):
    id: str
    title: str
    statement: str
    parents: list[str]


class Criterion(_Closed):
    id: str
    description: str
    metric: str
    operator: str
    threshold: str = Field(description="the threshold as the requirement wrote it, with unit")
    conditions: dict[str, Json]
    status: Status
    terms: dict[str, Json] = Field(description="stated pointing index / statistical fields")
    cases: list[str]


class Requirement(_Closed):
    id: str
    title: str
    statement: str
    rationale: str | None
    source: str | None
    parents: list[str]
    method: str
    spec_status: str | None
    tags: list[str]
    notes: str | None
    status: Status
    criteria: list[Criterion]
    cases: list[str]
    file: str
    sha256: Digest


class MarginInUnit(_Closed):
    value: float
    unit: str


class Check(_Closed):
    requirement: str
    criterion: str
    operator: str
    threshold: float = Field(description="in the case's unit")
    threshold_text: str
    verdict: Verdict
    margin: float | None
    margin_pct: float | None
    margin_in_threshold_unit: MarginInUnit | None
    value: float | None = None
    statistics: dict[str, Json] | None = None


class Run(_Closed):
    seed: int | None
    elevation_deg: float | None
    value: float | None
    status: RunStatus
    reason: str


class Case(_Closed):
    """One verification case: its value in ``unit``, the binding check, its runs."""

    id: str
    title: str
    description: str | None
    verifies: list[str]
    links: list[str]
    metric: str
    unit: str
    statistic: str
    conditions: dict[str, Json]
    value: float | None
    verdict: Verdict
    reason: str
    threshold: float | None
    threshold_text: str | None
    operator: str | None
    margin: float | None
    margin_pct: float | None
    uncertainty: float
    role: str
    checks: list[Check]
    statistics: dict[str, Json] | None
    window_values: list[float]
    cross_check: list[dict[str, Json]] | None
    runs: list[Run]
    seeds: list[int]
    scenario: dict[str, Json] = Field(description="the case file's scenario block")
    window: dict[str, Json]
    scenario_ids: list[str]
    assumptions: list[str]
    tags: list[str]
    evidence: dict[str, Json] | None
    file: str
    sha256: Digest
    model_file: str | None
    model_sha256: Digest | None


class Scenario(_Closed):
    """One simulated scenario (``S01`` ...): its fields, seeds and first run's evidence."""

    id: str
    label: str
    model_file: str
    controller: str
    sensors: str
    disturbance: str
    duration_s: float
    settle_s: float | None
    elevation_deg: float | None
    seeds: list[int]
    simulations: int
    evidence: dict[str, Json] | None
    status: str


class MatrixRow(_Closed):
    requirement: str
    requirement_status: Status
    criterion: str
    case: str | None
    role: str | None
    verdict: Verdict | None
    value: float | None
    unit: str | None
    operator: str
    threshold: str
    margin: float | None
    margin_pct: float | None


class InputRecord(_Closed):
    kind: Literal["requirement", "objectives", "case", "model", "telemetry"]
    digest: Digest = Field(description="sha256: of the validated canonical content "
                                       "(telemetry: of the bytes)")
    content: Json = Field(description="the validated content, texts longer than 32 "
                                      "characters by digest (None for telemetry)")


class Spectrum(_Closed):
    """A PSD cross-check's mean binned residual spectrum, shared by the cases naming it."""

    id: str = Field(pattern=r"^PSD-\d{2,}$")
    unit: str = Field(description="angle unit of the PSD (arcsec: PSD in arcsec^2/Hz)")
    f_hz: list[float] = Field(description="bin frequencies, Hz")
    psd_arcsec2_per_hz: list[list[float]] = Field(description="one row per frequency: "
                                                              "x, y")


class ResultsDocument(_Closed):
    """``results.json``: the one document every report, ``status`` and ``diff`` read."""

    schema_: Literal["fgs-verify/results"] = Field(alias="schema")
    schema_version: Literal[3]
    generated_at: str = Field(description="UTC, ISO 8601 to the second (the only timestamp)")
    provenance: Provenance
    summary: Summary
    objectives: list[Objective]
    requirements: list[Requirement]
    cases: list[Case]
    scenarios: list[Scenario]
    spectra: list[Spectrum] | None = Field(
        None, description="each distinct PSD cross-check spectrum once "
                          "(cases[].cross_check[].spectrum names one)")
    matrix: list[MatrixRow]
    models: list[dict[str, Json]] = Field(description="each model's named readings, "
                                                      "assumptions and warnings")
    consistency: list[dict[str, Json]] = Field(description="the jitter budget per model")
    inputs: dict[str, InputRecord] = Field(description="project-relative path -> validated "
                                                       "content and its digest")
    validation_cases: list[dict[str, Json]] | None = Field(
        None, description="model validation cases (method: validation): each metric's "
                          "simulated and measured values, E = S - D, u_val, tolerance, verdict")
    credibility: dict[str, Json] | None = Field(
        None, description="per requirement: the model it rests on, its parameters' pedigree, "
                          "the validation covering it, NASA-STD-7009A-style factors")

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True,
                              allow_inf_nan=False)

    def as_json(self) -> dict:
        """The document as JSON values again (what was read: fields left out stay out)."""
        return self.model_dump(mode="json", by_alias=True, exclude_unset=True)


def check_results(doc: dict) -> dict:
    """``doc`` itself after validating it as a :class:`ResultsDocument` (pydantic's
    ``ValidationError`` names the field otherwise)."""
    ResultsDocument.model_validate(doc)
    return doc


def results_schema() -> dict:
    """The JSON Schema of ``results.json`` (``fgs-verify schema results``)."""
    return ResultsDocument.model_json_schema(mode="validation", by_alias=True)
