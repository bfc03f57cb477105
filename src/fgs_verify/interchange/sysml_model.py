"""Parse SysML v2 text with ``longeron`` (the optional ``sysml`` extra) into its model, with
located errors; small readers of the model elements the import maps.

``longeron`` builds its parser tables on the first parse in a process (tens of seconds on a
loaded machine, a fraction of a second afterwards): parse every file of one command in one
process.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import NO_PLACE, Issue, SpecError

INSTALL_HINT = ("SysML v2 needs the longeron parser: pip install 'fgs-verify[sysml]' "
                "(or pip install longeron)")


def _longeron():
    try:
        from longeron import builder, errors
    except ImportError:
        raise SpecError(Issue("<command line>", *NO_PLACE, INSTALL_HINT)) from None
    return builder, errors


def sysml_files(path: str | Path) -> list[Path]:
    """``path`` itself, or every ``*.sysml`` under the folder ``path`` (sorted)."""
    p = Path(path)
    if p.is_dir():
        files = sorted(p.rglob("*.sysml"))
        if not files:
            raise SpecError(Issue(str(p), *NO_PLACE, "no .sysml file in this folder"))
        return files
    if not p.is_file():
        raise SpecError(Issue(str(p), *NO_PLACE, "file not found"))
    return [p]


def parse_file(path: Path):
    """The longeron model of one file; a syntax error is a :class:`SpecError` naming
    ``file:line:col`` for each problem."""
    builder, errors = _longeron()
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SpecError(Issue(str(path), *NO_PLACE, f"cannot read: {exc}")) from None
    try:
        return builder.loads(text, str(path))
    except errors.ParseError as exc:
        raise SpecError([Issue(str(path), i.line, i.column + 1, f"invalid SysML v2: "
                                                                f"{i.message}")
                         for i in exc.issues]) from None
    except errors.SysMLError as exc:
        raise SpecError(Issue(str(path), *NO_PLACE, f"invalid SysML v2: {exc}")) from None


def where(element, fallback: str) -> tuple[str, int, int]:
    """``(file, line, col)`` of ``element`` or of its nearest located owner."""
    node = element
    while node is not None:
        loc = getattr(node, "source_location", None)
        if loc is not None:
            return loc.source_name, loc.line, loc.column
        node = node.owner
    return fallback, 0, 0


def kind(element) -> str:
    """``"requirement def"``, ``"requirement"``, ``"verification def"`` ... of an element."""
    from longeron import model as M

    if isinstance(element, M.Definition):
        return f"{element.kind} def"
    if isinstance(element, M.SatisfyUsage):
        return "satisfy"
    return getattr(element, "kind", type(element).__name__) or type(element).__name__


def text_of(element) -> str:
    """The element's ``doc`` text, else the text of its body comments."""
    from longeron import model as M

    doc = element.doc if hasattr(element, "doc") else None
    if doc:
        return doc
    comments = [m.text for m in getattr(element, "members", []) if isinstance(m, M.Comment)
                and not m.about and m.text]
    return "\n".join(comments)


def metadata(element, typed_by: str) -> dict[str, object]:
    """The values of the ``@typed_by { k = v; }`` annotation of ``element`` (plain values)."""
    from longeron import model as M

    out: dict[str, object] = {}
    for m in getattr(element, "members", []):
        if isinstance(m, M.MetadataUsage) and m.typed_by.split("::")[-1] == typed_by:
            for v in m.members:
                if isinstance(v, M.MetadataValue) and v.value is not None:
                    out[v.redefines.strip("'")] = literal(v.value.expr)
    return out


def literal(expr):
    """The Python value of a literal expression (str, number, bool), else None."""
    from longeron import ast as A

    if isinstance(expr, A.Literal):
        return expr.value
    if isinstance(expr, A.Unary) and expr.op == "-" and isinstance(expr.operand, A.Literal):
        return -expr.operand.value
    return None
