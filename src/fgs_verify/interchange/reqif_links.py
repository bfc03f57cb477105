"""Parent links of imported records: the mapped SPEC-RELATIONs, the SPECIFICATION tree (the
nearest requirement above; the nearest heading above as ``attributes["section"]``), and the
links that would close a cycle dropped with a warning."""

from __future__ import annotations

from .mapping import MappingProfile
from .reqif_hierarchy import HEADINGS
from .reqif_read import ReqIFDocument
from .reqif_result import ImportResult, Record

#: The headings ``export reqif`` adds itself (not sections of the source document).
_OWN_HEADINGS = set(HEADINGS.values())


def _link(records: dict, child_key, parent_key) -> None:
    child, parent = records.get(child_key), records.get(parent_key)
    if child is not None and parent is not None and parent is not child \
            and parent.id not in child.parents:
        child.parents.append(parent.id)


def link_parents(doc: ReqIFDocument, mapping: MappingProfile, records: dict, headings: dict,
             result: ImportResult) -> None:
    content = doc.bundle.core_content.req_if_content if doc.bundle.core_content else None
    if content is None:
        return
    rel_types = {t.identifier: (t.long_name or t.identifier) for t in content.spec_types or []}
    for rel in content.spec_relations or []:
        name = rel_types.get(rel.relation_type_ref, rel.relation_type_ref)
        rule = mapping.relation_rule(name)
        if rule is None:
            result.skipped[f"relations of type {name!r} (not parent links in the mapping)"] += 1
            continue
        src, dst = (doc.label, rel.source), (doc.label, rel.target)
        _link(records, *((src, dst) if rule.source_is == "child" else (dst, src)))

    def walk(nodes, above, section) -> None:
        for node in nodes or []:
            key = (doc.label, node.spec_object)
            rec = records.get(key)
            if rec is not None and section and rec.kind == "requirement":
                rec.data.setdefault("attributes", {}).setdefault("section", section)
            if rec is not None and above is not None and mapping.hierarchy_parents:
                _link(records, key, above)
            text = headings.get(key)
            walk(node.children, key if rec is not None else above,
                 text if text and text not in _OWN_HEADINGS else section)

    for spec in content.specifications or []:
        walk(spec.children, None, None)


def break_cycles(records: list[Record], result: ImportResult) -> None:
    """Drop each parent link that closes a cycle (a located warning each)."""
    graph = {r.id: r for r in records}
    state: dict[str, int] = {}

    def visit(rid: str, stack: list[str]) -> None:
        state[rid] = 1
        for p in list(graph[rid].parents):
            if state.get(p) == 1:
                cycle = " -> ".join(stack[stack.index(p):] + [rid, p])
                graph[rid].parents.remove(p)
                result.warn(graph[rid].where, f"parent cycle {cycle}: the link {rid} -> {p} "
                                              "is dropped")
            elif state.get(p) is None and p in graph:
                visit(p, stack + [rid])
        state[rid] = 2

    for rid in graph:
        if rid not in state:
            visit(rid, [])
