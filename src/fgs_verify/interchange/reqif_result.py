"""What a ReqIF import found: the records, the located warnings, and counts of what it
skipped and why (the summary every import prints)."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from ..errors import Issue


@dataclass
class Record:
    """One imported requirement or objective (``data`` in YAML key order)."""

    kind: str                          # "requirement" | "objective"
    id: str
    data: dict
    where: Issue                       # location of the SPEC-OBJECT (message unused)
    defaulted: set[str] = field(default_factory=set)   # keys not given by the source
    parents: list[str] = field(default_factory=list)


@dataclass
class ImportResult:
    """What an import found: records, warnings, counts of what it skipped and why."""

    requirements: list[Record] = field(default_factory=list)
    objectives: list[Record] = field(default_factory=list)
    warnings: list[Issue] = field(default_factory=list)
    skipped: Counter = field(default_factory=Counter)
    type_counts: Counter = field(default_factory=Counter)
    sanitized: list[tuple[str, str]] = field(default_factory=list)
    objects_read: int = 0                      # SPEC-OBJECTs in the files, readable or not
    fallback_ids: Counter = field(default_factory=Counter)   # "IDENTIFIER" -> how many
    renamed: list[tuple[str, str]] = field(default_factory=list)   # collisions: (id, new id)

    def warn(self, where: Issue, message: str, reason: str | None = None) -> None:
        """A located warning; ``reason``: the object was skipped for it (counted)."""
        self.warnings.append(Issue(where.path, where.line, where.col, message, "warning"))
        if reason:
            self.skipped[reason] += 1

    @property
    def imported(self) -> int:
        return len(self.requirements) + len(self.objectives)

    def summary(self) -> list[str]:
        """One line per fact: objects read, imported, skipped by reason, warnings."""
        lines = [f"{self.objects_read} object(s) read, {self.imported} imported "
                 f"({len(self.requirements)} requirement(s), {len(self.objectives)} "
                 f"objective(s)), {sum(self.skipped.values())} skipped, "
                 f"{len(self.warnings)} warning(s)"]
        lines += [f"skipped {n} {why}" for why, n in sorted(self.skipped.items())]
        lines += [f"{n} id(s) from the object's {src} (no id attribute)"
                  for src, n in sorted(self.fallback_ids.items())]
        if self.renamed:
            shown = ", ".join(f"{a} -> {b}" for a, b in self.renamed[:5])
            more = f" (+{len(self.renamed) - 5} more)" if len(self.renamed) > 5 else ""
            lines.append(f"{len(self.renamed)} id collision(s) suffixed: {shown}{more}")
        return lines
