"""Fuzz of the spec loader: whatever the text, only the project's own error comes out.

``parse_yaml_text`` followed by ``validate_document`` against :class:`RequirementSpec`,
:class:`CaseSpec` and :class:`ModelSpec` must either succeed or raise
:class:`~fgs_verify.errors.SpecError` whose issues are each one located line; never another
exception (IndexError, RecursionError, MemoryError, ...). The texts mix valid spec
structures (the shipped files and generated documents with the schemas' field names),
random scalars, YAML tags, anchors and aliases, deep nesting and control characters.

The suite runs a few hundred examples. A nightly-size run sets the number of examples with
the environment variable ``FGS_VERIFY_FUZZ_EXAMPLES``::

    FGS_VERIFY_FUZZ_EXAMPLES=10000 python -m pytest -q tests/test_spec_fuzz.py
"""

from __future__ import annotations

import os
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fgs_verify.errors import SpecError
from fgs_verify.spec.model import ModelSpec
from fgs_verify.spec.validation import validate_document
from fgs_verify.spec.yaml_source import parse_yaml_text
from fgs_verify.verify.schema import CaseSpec, RequirementSpec

REPO = Path(__file__).resolve().parents[1]
SCHEMAS = (RequirementSpec, CaseSpec, ModelSpec)

settings.register_profile(
    "fgs-verify-fuzz",
    max_examples=int(os.environ.get("FGS_VERIFY_FUZZ_EXAMPLES", "300")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
FUZZ = settings.get_profile("fgs-verify-fuzz")

SEEDS = [(REPO / p).read_text(encoding="utf-8") for p in (
    "models/superbit.yaml", "requirements/GB-OTA-050.yaml", "verification/VC-FGS-010-01.yaml",
    "requirements/_science_objectives.yaml")]


def _field_names(model, seen=None) -> set[str]:
    """Every field name reachable from a pydantic model (keys the generated docs use)."""
    seen = set() if seen is None else seen
    if model in seen:
        return set()
    seen.add(model)
    names: set[str] = set()
    for name, info in model.model_fields.items():
        names.add(name)
        for sub in _models_in(info.annotation):
            names |= _field_names(sub, seen)
    return names


def _models_in(tp) -> list:
    from pydantic import BaseModel
    out = []
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        out.append(tp)
    for arg in getattr(tp, "__args__", ()) or ():
        out.extend(_models_in(arg))
    for meta in getattr(tp, "__metadata__", ()) or ():
        out.extend(_models_in(meta))
    origin = getattr(tp, "__origin__", None)
    if origin is not None and origin is not tp:
        out.extend(_models_in(origin))
    return out


KEYS = sorted(set().union(*(_field_names(m) for m in SCHEMAS)))

WEIRD = ["!!int", "!!float x", "!!bool", "!!timestamp", "!!binary x", "!!str", "!!null",
         "!!set {a}", "!!omap [1]", "!!pairs [a]", "!!python/object/apply:os.system ['x']",
         "!foo bar", "!!merge", "<<: 1", "2024-13-45", "2024-01-01 25:61:61", "7" * 5000,
         ".nan", ".inf", "-.inf", "1e999", "0x1F", "0o17", "1_000", "+.5e3", "~", "null",
         "yes", "no", "on", "&a", "*a", "*undefined", "&a [*a]", "[" * 300, "{" * 300,
         "? [a]\n: b", "? {a: 1}\n: 2", "- - - -", "---", "...", "%YAML 1.1", "|", ">-",
         "'unterminated", '"bad \\q escape"', "\t", "\x00", "\x07", "\x1b[31m", "\ufeff",
         "\ufffe", "\ud800", "\x85", "\u2028", "1e308", "-1e308", "9" * 400, "0.0", "-0"]
scalar_text = st.one_of(
    st.sampled_from(WEIRD),
    st.integers().map(str),
    st.floats().map(repr),
    st.text(max_size=20),
    st.text(st.characters(max_codepoint=0x9F), max_size=8),
)


def _flow(children: st.SearchStrategy) -> st.SearchStrategy:
    lists = st.lists(children, max_size=4).map(lambda xs: "[" + ", ".join(xs) + "]")
    maps = st.lists(st.tuples(st.sampled_from(KEYS), children), max_size=4).map(
        lambda kv: "{" + ", ".join(f"{k}: {v}" for k, v in kv) + "}")
    anchored = st.tuples(st.sampled_from("abc"), children).map(lambda t: f"&{t[0]} {t[1]}")
    return st.one_of(lists, maps, anchored, st.sampled_from(["*a", "*b", "*c"]))


flow_text = st.recursive(scalar_text, _flow, max_leaves=30)
# documents: mappings of schema keys to flow values, some with anchors used later
flow_docs = st.lists(st.tuples(st.sampled_from(KEYS), flow_text), min_size=1, max_size=8).map(
    lambda kv: "".join(f"{k}: {v}\n" for k, v in kv))


def _data(children: st.SearchStrategy) -> st.SearchStrategy:
    return st.one_of(st.lists(children, max_size=4),
                     st.dictionaries(st.sampled_from(KEYS), children, max_size=6))


plain_values = st.one_of(st.none(), st.booleans(), st.integers(), st.floats(),
                         st.text(max_size=10), st.sampled_from(["superbit", "lqr", "0.03 arcsec",
                                                                "GB-OTA-050", "field_of_view"]))
dumped_docs = st.dictionaries(st.sampled_from(KEYS), st.recursive(plain_values, _data,
                                                                  max_leaves=25),
                              max_size=10).map(lambda d: yaml.safe_dump(d, sort_keys=False))


@st.composite
def mutated_specs(draw) -> str:
    """A shipped spec with 1-4 random edits (an insertion, a deletion, a repeated line)."""
    text = draw(st.sampled_from(SEEDS))
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        kind = draw(st.sampled_from(["insert", "delete", "repeat", "value"]))
        if kind == "insert":
            text = text[:i] + draw(st.one_of(scalar_text, flow_text)) + text[i:]
        elif kind == "delete":
            text = text[:i] + text[i + draw(st.integers(1, 40)):]
        elif kind == "repeat":
            lines = text.splitlines(keepends=True)
            j = draw(st.integers(0, max(0, len(lines) - 1)))
            text = "".join(lines[:j + 1] + lines[j:])
        else:  # replace the value after the next ': '
            j = text.find(": ", i)
            if j >= 0:
                end = text.find("\n", j)
                end = len(text) if end < 0 else end
                text = text[:j + 2] + draw(flow_text) + text[end:]
    return text


yaml_texts = st.one_of(mutated_specs(), flow_docs, dumped_docs, flow_text)


def _check(exc: SpecError) -> None:
    assert exc.issues
    for issue in exc.issues:
        line = issue.format()
        assert issue.path == "fuzz.yaml" and issue.line >= 0 and issue.col >= 0
        assert "\n" not in line and len(line) < 2000, line


def _load_everyway(text: str) -> None:
    """Parse ``text`` and validate it against every schema; only SpecError may escape."""
    try:
        doc = parse_yaml_text(text, "fuzz.yaml")
    except SpecError as exc:
        _check(exc)
        return
    for schema in SCHEMAS:
        try:
            validate_document(doc, schema)
        except SpecError as exc:
            _check(exc)


@FUZZ
@given(yaml_texts)
def test_loader_raises_only_spec_errors(text):
    _load_everyway(text)


@FUZZ
@given(st.sampled_from(SEEDS), st.integers(0, 12), st.sampled_from(["[", "{a: ", "- "]))
def test_deep_nesting_and_aliases_stay_bounded(seed, depth_power, opener):
    """Up to 4096 levels of nesting appended to a real spec: a located error (or a valid
    document when shallow), never a RecursionError."""
    depth = 2 ** depth_power
    closer = {"[": "]", "{a: ": "}", "- ": ""}[opener]
    if opener == "- ":
        tail = "".join("  " * i + "- \n" for i in range(min(depth, 200))) + "  " * 200 + "x\n"
    else:
        tail = opener * depth + "1" + closer * depth + "\n"
    _load_everyway(seed + "extra_nested: " + ("\n" if opener == "- " else "") + tail)
