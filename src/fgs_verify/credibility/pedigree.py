"""A model's parameters as dotted paths, each with its pedigree."""

from __future__ import annotations

from collections import Counter

from ..spec.model import ModelSpec

#: Top-level fields that are not parameters.
NOT_PARAMETERS = frozenset({"schema_version", "name", "description", "pedigree"})


def parameter_paths(spec: ModelSpec) -> list[str]:
    """Every leaf of the model as a ``--set`` path (a list of numbers is one parameter; the
    telescope's assumption records and names are not parameters)."""
    out: list[str] = []

    def walk(node, prefix: str) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                if k in ("name", "source", "assumptions", "text", "id") and prefix:
                    continue
                walk(v, f"{prefix}.{k}" if prefix else k)
        elif isinstance(node, list) and node and isinstance(node[0], dict):
            for i, v in enumerate(node):
                walk(v, f"{prefix}.{i}")
        else:
            out.append(prefix)

    data = spec.model_dump(mode="json")
    walk({k: v for k, v in data.items() if k not in NOT_PARAMETERS}, "")
    return out


def pedigree_counts(spec: ModelSpec, sections: tuple[str, ...]) -> dict:
    """Counts of ``paper``, ``datasheet``, ``assumption``, ``identified`` (measured data)
    and ``identified_synthetic`` (fitted to synthetic data: not evidence of the real
    system) over the parameters under ``sections`` (path prefixes)."""
    c: Counter = Counter()
    for p in parameter_paths(spec):
        if not any(p == s or p.startswith(s + ".") for s in sections):
            continue
        rec = spec.pedigree.of(p)
        kind = rec.pedigree
        if kind == "identified" and rec.synthetic:
            kind = "identified_synthetic"
        c[kind] += 1
    kinds = ("paper", "datasheet", "assumption", "identified", "identified_synthetic")
    out = {k: int(c.get(k, 0)) for k in kinds}
    out["total"] = sum(out.values())
    return out


__all__ = ["parameter_paths", "pedigree_counts"]
