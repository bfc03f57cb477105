"""The SPECIFICATION tree of an export: objectives -> requirements -> cases.

Each object appears once: an objective or requirement under its first parent, a case under
the first requirement it verifies. What has no such place goes under a heading object
(``ReqIF.ChapterName``): "Science objectives" (objectives without a parent), "Top-level
requirements" (requirements without a parent), "Verification cases not linked to a
requirement". A valid project has no parent cycle, so this is a forest.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field

from reqif.models.reqif_spec_hierarchy import ReqIFSpecHierarchy

from ..verify.schema import split_link
from .reqif_build import ident

HEADINGS = {"OBJECTIVES": "Science objectives", "TOP": "Top-level requirements",
            "UNLINKED": "Verification cases not linked to a requirement"}


@dataclass
class Hierarchy:
    """Heading objects to create and the tree of SPEC-OBJECT identifiers."""

    headings: list[tuple[str, str]] = field(default_factory=list)   # (identifier, text)
    roots: list[str] = field(default_factory=list)
    children: dict[str, list[str]] = field(default_factory=lambda: defaultdict(list))

    def nodes(self, last_change: str) -> list[ReqIFSpecHierarchy]:
        """The library's SPEC-HIERARCHY nodes (levels from 1)."""
        def node(obj: str, level: int) -> ReqIFSpecHierarchy:
            kids = [node(c, level + 1) for c in self.children.get(obj, [])]
            return ReqIFSpecHierarchy(identifier="_SH." + obj[1:], spec_object=obj,
                                      level=level, children=kids or None,
                                      last_change=last_change, editable=None,
                                      is_table_internal=None)
        return [node(r, 1) for r in self.roots]


def build_hierarchy(project) -> Hierarchy:
    """The tree of a valid project (see the module docstring)."""
    h = Hierarchy()
    objectives, reqs = project.objectives, project.requirements

    def obj(i: str) -> str:
        return ident("OBJ", i) if i in objectives else ident("REQ", i)

    def first_known(parents) -> str | None:
        return next((p for p in parents if p in objectives or p in reqs), None)

    under: dict[str, list[str]] = defaultdict(list)   # heading key -> object identifiers
    for oid, o in sorted(objectives.items()):
        parent = first_known(o.parents)
        (h.children[obj(parent)] if parent else under["OBJECTIVES"]).append(ident("OBJ", oid))
    for rid, r in sorted(reqs.items()):
        parent = first_known(r.spec.parents)
        (h.children[obj(parent)] if parent else under["TOP"]).append(ident("REQ", rid))
    for cid, c in sorted(project.cases.items()):
        target = next((rid for rid in (split_link(x)[0] for x in c.spec.verifies)
                       if rid in reqs), None)
        (h.children[ident("REQ", target)] if target else under["UNLINKED"]).append(
            ident("VC", cid))
    for key, text in HEADINGS.items():
        if under[key]:
            heading = ident("HEAD", key)
            h.headings.append((heading, text))
            h.roots.append(heading)
            h.children[heading] = under[key]
    return h
