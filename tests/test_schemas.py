"""JSON Schemas of the specs: shipped = generated, every shipped YAML file validates, a
misspelt field does not, the schema accepts what the loader accepts, editors find them."""

from __future__ import annotations

import copy
import functools
import json
import re
from pathlib import Path

import jsonschema
import pytest
import yaml

from fgs_verify.cli import main
from fgs_verify.commands import schema as schema_command
from fgs_verify.errors import SpecError
from fgs_verify.interchange import schemas
from fgs_verify.spec.validation import validate_document
from fgs_verify.spec.yaml_source import parse_yaml_text
from fgs_verify.verify.scaffold import PROJECT_SCHEMA_DIR

from verify_builders import REPO


@functools.cache   # one metaschema check per kind and worker, not per use
def validator(kind: str):
    """The shipped schema under the validator its ``$schema`` names (2020-12), checked
    against that dialect's metaschema."""
    schema = json.loads(schemas.shipped_schema(kind))
    cls = jsonschema.validators.validator_for(schema, default=None)
    assert cls is jsonschema.Draft202012Validator, schema.get("$schema")
    cls.check_schema(schema)
    return cls(schema)


@functools.cache
def ls_validator(kind: str):
    """The schema as yaml-language-server reads it: JSON Schema draft-07 and below ("Supports
    JSON Schema 7 and below", its README), ``$ref`` resolved as a JSON pointer into the file
    (so ``#/$defs/X`` resolves), ``$schema`` not used to pick a dialect."""
    schema = json.loads(schemas.shipped_schema(kind))
    schema.pop("$schema")
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def shipped_files() -> list[tuple[str, Path]]:
    out = []
    for kind in schemas.available_kinds():
        folder = REPO / schemas.FOLDERS[kind]
        for path in sorted(folder.glob("*.yaml")) if folder.is_dir() else []:
            is_objectives = path.name.startswith("_")
            if (kind == "objectives") == is_objectives or schemas.FOLDERS[kind] != "requirements":
                out.append((kind, path))
    return out


@pytest.mark.parametrize("kind", list(schemas.KINDS))
def test_shipped_schema_equals_the_generator(kind):
    if schemas.model_class(kind) is None:
        pytest.skip(f"{kind} is not part of this build")
    assert schemas.shipped_schema(kind) == schemas.schema_text(kind), (
        f"src/fgs_verify/schemas/{kind}.schema.json is stale: regenerate with "
        "'fgs-verify schema --out src/fgs_verify/schemas'")


def test_every_kind_and_folder_of_the_shipped_project_is_covered():
    kinds = {k for k, _ in shipped_files()}
    assert {"requirement", "case", "objectives", "model"} <= kinds
    assert len(shipped_files()) >= 30
    assert tuple(schemas.KINDS) == schema_command.KINDS


@pytest.mark.parametrize("kind, path", shipped_files(),
                         ids=[f"{p.parent.name}/{p.name}" for _, p in shipped_files()])
def test_every_shipped_yaml_file_validates_against_its_schema(kind, path):
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    errors = [f"{'.'.join(map(str, e.absolute_path))}: {e.message}"
              for e in validator(kind).iter_errors(data)]
    assert errors == []


def _misspell(data: dict, kind: str) -> dict:
    bad = copy.deepcopy(data)
    if kind == "model":          # a nested field: sensors.gyro.* -> typo
        section = bad["sensors"]["gyro"]
        key = next(iter(section))
        section[key + "x"] = section.pop(key)
    elif kind == "objectives":
        bad["objectives"][0]["titel"] = bad["objectives"][0].pop("title")
    else:
        bad["titel"] = bad.pop("title")
    return bad


@pytest.mark.parametrize("kind, path", shipped_files()[::4],
                         ids=[f"{p.parent.name}/{p.name}" for _, p in shipped_files()[::4]])
def test_a_misspelt_field_fails_the_schema_and_the_loader(kind, path):
    if kind == "trade":
        pytest.skip("trade files are validated by their own loader")
    bad = _misspell(yaml.safe_load(path.read_text(encoding="utf-8")), kind)
    assert list(validator(kind).iter_errors(bad)), "schema accepted a misspelt field"
    model = schemas.model_class(kind)
    with pytest.raises(SpecError, match="unknown field"):
        validate_document(parse_yaml_text(yaml.safe_dump(bad), str(path)), model)


@pytest.mark.parametrize("text, ok", [
    ("threshold: 0.85", True),            # a bare number (dimensionless): loader takes it
    ("threshold: '30 mas'", True),
    ("threshold: ''", False),
    ("threshold: [1]", False),
])
def test_schema_and_loader_agree_on_thresholds(text, ok):
    doc = f"id: GB-X-1\ntitle: t\nstatement: s\nmethod: test\ncriteria:\n  - id: a\n" \
          f"    metric: strehl_ratio\n    operator: '>='\n    {text}\n"
    data = yaml.safe_load(doc)
    assert (not list(validator("requirement").iter_errors(data))) == ok
    try:
        validate_document(parse_yaml_text(doc, "x.yaml"), schemas.model_class("requirement"))
        loader_ok = True
    except SpecError:
        loader_ok = False
    assert loader_ok == ok


def test_drafts_may_have_no_criteria_in_both():
    draft = {"id": "GB-X-1", "title": "t", "statement": "s", "method": "test"}
    assert not list(validator("requirement").iter_errors(draft))
    assert not list(validator("requirement").iter_errors({**draft, "attributes": {"A": 1}}))


def _properties(node):
    if isinstance(node, dict):
        yield from (node.get("properties") or {}).items()
        for value in node.values():
            yield from _properties(value)
    elif isinstance(node, list):
        for value in node:
            yield from _properties(value)


@pytest.mark.parametrize("kind", ["case", "model"])
def test_every_field_named_with_a_unit_describes_its_unit(kind):
    import re

    checked = 0
    for name, prop in _properties(json.loads(schemas.shipped_schema(kind))):
        unit = schemas.unit_from_name(name)
        if unit:
            checked += 1
            assert re.search(rf"(?<!\w){re.escape(unit)}(?!\w)", prop.get("description", "")), name
    assert checked >= (3 if kind == "case" else 20)


def test_units_from_field_names():
    assert schemas.unit_from_name("duration_s") == "s"
    assert schemas.unit_from_name("natural_frequency_rad_s") == "rad/s"
    assert schemas.unit_from_name("arw_deg_per_sqrt_h") == "deg/√h"
    assert schemas.unit_from_name("pixel_scale_arcsec_per_px") == "arcsec/px"
    assert schemas.unit_from_name("ki_per_s") == "1/s"
    assert schemas.unit_from_name("strehl_min") is None


def test_cli_prints_and_writes_schemas(tmp_path, capsys):
    assert main(["schema", "case"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(schemas.shipped_schema("case"))
    assert main(["schema", "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        f"{k}.schema.json" for k in schemas.available_kinds())
    assert main(["schema"]) == 2


def test_a_kind_missing_from_the_build_is_reported(monkeypatch, capsys):
    monkeypatch.setitem(schemas.KINDS, "trade", "fgs_verify.no_such_module:TradeSpec")
    assert schemas.model_class("trade") is None
    assert main(["schema", "trade"]) == 2
    assert "not available in this build" in capsys.readouterr().err


@pytest.mark.parametrize("kind, ident", [("requirement", "GB-FGS-031"),
                                         ("case", "VC-FGS-031-01")])
def test_new_templates_point_at_a_schema_that_exists(tmp_path, kind, ident):
    for name in ("requirements", "models"):
        import shutil
        shutil.copytree(REPO / name, tmp_path / name)
    (tmp_path / "verification").mkdir()
    assert main(["--project", str(tmp_path), "new", kind, ident]) == 0
    folder = "requirements" if kind == "requirement" else "verification"
    path = tmp_path / folder / f"{ident}.yaml"
    first = path.read_text().splitlines()[0]
    assert first == f"# yaml-language-server: $schema=../{PROJECT_SCHEMA_DIR}/{kind}.schema.json"
    target = modeline_schema(path)          # as yaml-language-server finds it
    assert target == (tmp_path / PROJECT_SCHEMA_DIR / f"{kind}.schema.json").resolve()
    schema = json.loads(target.read_text())
    data = yaml.safe_load(path.read_text())
    assert not list(jsonschema.Draft202012Validator(schema).iter_errors(data))
    schema.pop("$schema")
    assert not list(jsonschema.Draft7Validator(schema).iter_errors(data))


#: JSON Schema draft-07 keywords (core, validation, annotations).
DRAFT7_KEYWORDS = {
    "$id", "$ref", "$comment", "title", "description", "default", "readOnly", "writeOnly",
    "examples", "multipleOf", "maximum", "exclusiveMaximum", "minimum", "exclusiveMinimum",
    "maxLength", "minLength", "pattern", "additionalItems", "items", "maxItems", "minItems",
    "uniqueItems", "contains", "maxProperties", "minProperties", "required",
    "additionalProperties", "definitions", "properties", "patternProperties",
    "dependencies", "propertyNames", "const", "enum", "type", "format", "contentMediaType",
    "contentEncoding", "if", "then", "else", "allOf", "anyOf", "oneOf", "not"}
#: Keywords that only name annotations: draft-07 ignores ``$ref``'s siblings, so these are
#: the only ones that may stand beside it without changing what an editor checks.
ANNOTATIONS = {"title", "description", "default", "examples", "readOnly", "writeOnly",
               "$comment"}


def _schema_nodes(node, path="#"):
    """(JSON pointer, subschema) of every subschema (not of property-name maps)."""
    if not isinstance(node, dict):
        return
    yield path, node
    for key in ("properties", "$defs", "definitions", "patternProperties"):
        for name, sub in (node.get(key) or {}).items():
            yield from _schema_nodes(sub, f"{path}/{key}/{name}")
    for key in ("items", "additionalProperties", "not", "if", "then", "else", "contains"):
        if isinstance(node.get(key), dict):
            yield from _schema_nodes(node[key], f"{path}/{key}")
    for key in ("anyOf", "allOf", "oneOf"):
        for i, sub in enumerate(node.get(key) or []):
            yield from _schema_nodes(sub, f"{path}/{key}/{i}")


@pytest.mark.parametrize("kind", list(schemas.KINDS))
def test_schemas_declare_2020_12_and_read_the_same_in_a_draft_07_editor(kind):
    """2020-12 is what pydantic writes (``$defs``); yaml-language-server reads draft-07:
    the schemas use no keyword that it would ignore (``$defs`` is only a place ``$ref``
    pointers lead to) and put no check beside a ``$ref`` (draft-07 ignores its siblings)."""
    if schemas.model_class(kind) is None:
        pytest.skip(f"{kind} is not part of this build")
    schema = json.loads(schemas.shipped_schema(kind))
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    for pointer, node in _schema_nodes(schema):
        extra = set(node) - DRAFT7_KEYWORDS - ({"$schema", "$defs"} if pointer == "#" else set())
        assert not extra, f"{kind} {pointer}: {sorted(extra)} are not draft-07 keywords"
        if "$ref" in node:
            assert set(node) - {"$ref"} <= ANNOTATIONS, f"{kind} {pointer}: {sorted(node)}"
            assert node["$ref"].startswith("#/$defs/")
            target = schema["$defs"][node["$ref"].split("/")[-1]]
            assert isinstance(target, dict)


@pytest.mark.parametrize("kind, path", shipped_files(),
                         ids=[f"{p.parent.name}/{p.name}" for _, p in shipped_files()])
def test_the_draft_07_reading_gives_the_same_verdicts(kind, path):
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    bad = _misspell(data, kind) if kind != "trade" else {**data, "titel": 1}
    for doc in (data, bad):
        strict = sorted(e.message for e in validator(kind).iter_errors(doc))
        editor = sorted(e.message for e in ls_validator(kind).iter_errors(doc))
        assert strict == editor
    assert not list(ls_validator(kind).iter_errors(data))


#: yaml-language-server's modeline: a comment of the document's header of the form
#: ``# yaml-language-server: $schema=<url or path>``, the path relative to the file.
MODELINE = re.compile(r"^#\s+yaml-language-server\s*:.*\$schema=(\S+)")


def modeline_schema(path: Path) -> Path | None:
    """The schema file yaml-language-server would use for ``path`` (None: no modeline).
    Only the comments before the first content line are the header it reads."""
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.strip() and not line.startswith("#"):
            return None
        m = MODELINE.match(line)
        if m:
            return (path.parent / m.group(1)).resolve()
    return None
