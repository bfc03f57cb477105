"""Import mapping profiles: which SPEC-OBJECTs are requirements, which attribute gives which
field, which relations are parent links.

Shipped profiles live in ``mappings/<name>.yaml`` (package data): ``reqif-ig``, ``doors``,
``polarion``, ``enterprise-architect`` (:mod:`.profiles` names them and picks one from a
file's header). A user mapping file has the same keys; with ``extends: NAME`` (or the
``--profile`` it is combined with) it starts from that profile: each key it gives replaces
the profile's, except ``fields`` and ``values``, which are merged field by field. A mapping
file is validated like any spec (located errors, unknown keys refused).
"""

from __future__ import annotations

import fnmatch
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from ..errors import NO_PLACE, Issue, SpecError
from ..spec.base import StrictModel
from ..spec.validation import validate_document
from ..spec.yaml_source import load_yaml, parse_yaml_text
from ..verify.schema import Method, RequirementStatus
from .profiles import DEFAULT_PROFILE, PROFILES

__all__ = ["DEFAULT_PROFILE", "PROFILES", "MappingProfile", "load_mapping"]

FieldName = Literal["id", "title", "statement", "heading", "kind", "rationale", "source",
                    "notes", "method", "status", "tags", "criteria"]
Name = Annotated[str, Field(min_length=1)]


class RelationRule(StrictModel):
    """SPEC-RELATIONs of type ``type`` (LONG-NAME, case-insensitive, ``*`` wildcards) are
    parent links; ``source_is: child`` when the source flows down from the target."""

    type: Name = Field(description="SPEC-RELATION-TYPE LONG-NAME (case-insensitive glob)")
    source_is: Literal["child", "parent"] = Field(
        "child", description="child: the source flows down from the target (satisfies, "
                             "refines, derived from); parent: the source is the parent")


class Defaults(StrictModel):
    """Field values for objects whose source has none."""

    method: Method = Field("analysis", description="Verification method when no mapped "
                                                   "attribute gives one")
    status: RequirementStatus = Field("draft", description="Status of an imported "
                                      "requirement that has criteria (one without criteria "
                                      "is always a draft)")


class MappingProfile(StrictModel):
    """How a ReqIF file's SPEC-OBJECTs become requirement YAML files."""

    name: str = "custom"
    description: str = ""
    extends: Literal["reqif-ig", "doors", "polarion", "enterprise-architect"] | None = Field(
        None, description="Shipped profile this mapping starts from")
    types: list[Name] = Field(default_factory=lambda: ["*"], description="SPEC-OBJECT-TYPE "
                              "LONG-NAMEs (case-insensitive globs) whose objects are imported")
    exclude_types: list[Name] = Field(default_factory=list, description="Types never "
                                      "imported (wins over types)")
    heading_types: list[Name] = Field(default_factory=list, description="Types whose objects "
                                      "are headings (their title is the heading text)")
    fields: dict[FieldName, list[Name]] = Field(default_factory=dict, description="fgs-verify "
                                                "field -> attribute LONG-NAMEs, the first "
                                                "present on an object wins")
    values: dict[Literal["method", "status", "kind"], dict[str, str]] = Field(
        default_factory=dict, description="Per field: source value (case-insensitive) -> "
                                          "fgs-verify value")
    relations: list[RelationRule] = Field(default_factory=list)
    hierarchy_parents: bool = Field(True, description="The nearest requirement above an "
                                    "object in the SPECIFICATION tree is one of its parents")
    drop: list[Name] = Field(default_factory=list, description="Attributes not kept under "
                             "attributes:")
    id_prefix: Annotated[str, Field(pattern=r"^[A-Z][A-Z0-9]*-$")] = Field(
        "REQ-", description="Prefix that makes a sanitised id valid (42 -> REQ-42)")
    id_fallback: list[Literal["identifier", "long-name"]] = Field(
        default_factory=lambda: ["identifier", "long-name"],
        description="Where an object without the id attribute takes its id, in order: its "
                    "IDENTIFIER (unique in the file) or its LONG-NAME; sanitised and always "
                    "given id_prefix; empty: such an object is skipped")
    statement_fallback: bool = Field(True, description="An object without a mapped statement "
                                     "takes the text of its only unmapped XHTML attribute "
                                     "(a located warning names it)")
    sanitize_ids: bool = Field(True, description="Map ids that are not valid fgs-verify ids "
                               "(upper-case, non-alphanumerics to '-', id_prefix when needed); "
                               "false: reject them")
    defaults: Defaults = Defaults()

    # -- lookups -----------------------------------------------------------------------
    def names(self, field: str) -> list[str]:
        return self.fields.get(field, [])  # type: ignore[call-overload]

    def imports_type(self, type_name: str) -> bool:
        return (_matches(type_name, self.types) and not _matches(type_name, self.exclude_types))

    def is_heading_type(self, type_name: str) -> bool:
        return _matches(type_name, self.heading_types)

    def relation_rule(self, type_name: str) -> RelationRule | None:
        return next((r for r in self.relations if _matches(type_name, [r.type])), None)

    def map_value(self, field: str, value: str) -> str | None:
        table = {k.casefold(): v for k, v in self.values.get(field, {}).items()}  # type: ignore
        return table.get(value.strip().casefold())


def _matches(name: str, patterns: list[str]) -> bool:
    n = (name or "").casefold()
    return any(fnmatch.fnmatchcase(n, p.casefold()) for p in patterns)


def _profile_document(name: str):
    text = resources.files("fgs_verify.interchange").joinpath(
        "mappings", f"{name}.yaml").read_text(encoding="utf-8")
    return parse_yaml_text(text, f"<profile {name}>")


def _merge(base: dict, override: dict) -> dict:
    merged = dict(base)
    for key, value in override.items():
        if key in ("fields", "values") and isinstance(value, dict):
            merged[key] = {**base.get(key, {}), **value}
        else:
            merged[key] = value
    return merged


def _resolved_data(name: str, seen: tuple[str, ...] = ()) -> dict:
    data = dict(_profile_document(name).data)
    parent = data.get("extends")
    if parent and parent not in seen:
        data = _merge(_resolved_data(parent, seen + (name,)), data)
    return data


def load_mapping(profile: str = DEFAULT_PROFILE, mapping_file: str | Path | None = None
                 ) -> MappingProfile:
    """The mapping for ``profile`` (a shipped name), refined by ``mapping_file``."""
    if profile not in PROFILES:
        raise SpecError(Issue("<command line>", *NO_PLACE, f"unknown profile {profile!r} "
                                                           f"(known: {', '.join(PROFILES)})"))
    data = _resolved_data(profile)
    if mapping_file is not None:
        doc = load_yaml(mapping_file)
        user = validate_document(doc, MappingProfile)   # located errors in the user's file
        base = _resolved_data(user.extends) if user.extends else data
        data = _merge(base, doc.data)
    data.pop("extends", None)
    return MappingProfile.model_validate(data)
