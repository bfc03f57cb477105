"""The shipped ReqIF import profiles by name, and which one a file's exporting tool needs.

Kept free of imports so that the command line can list the names without loading the
mapping machinery (one source for ``import reqif --profile`` and :mod:`.mapping`).
"""

from __future__ import annotations

PROFILES = ("reqif-ig", "doors", "polarion", "enterprise-architect")
DEFAULT_PROFILE = "reqif-ig"

#: (profile, words in SOURCE-TOOL-ID / REQ-IF-TOOL-ID, case-insensitive), first match wins.
_TOOL_WORDS = (("reqif-ig", ("fgs-verify",)),
               ("doors", ("doors", "rational", "engineering requirements management")),
               ("polarion", ("polarion",)),
               ("enterprise-architect", ("enterprise architect", "sparx")))
#: Attribute LONG-NAMEs only one tool writes.
_ATTRIBUTE_NAMES = (("doors", ("object text", "object heading", "object identifier",
                               "absolute number")),
                    ("enterprise-architect", ("alias", "stereotype")))


def detect_profile(header: dict[str, str], attribute_names: set[str]) -> tuple[str, str]:
    """``(profile, why)`` for a file with REQ-IF-HEADER fields ``header`` (tag -> text) and
    attribute definitions named ``attribute_names``: the tool named in the header, else
    the tool whose attribute names the file uses, else the Implementation Guide's names."""
    for tag in ("SOURCE-TOOL-ID", "REQ-IF-TOOL-ID"):
        text = header.get(tag, "").casefold()
        for profile, words in _TOOL_WORDS:
            if text and any(w in text for w in words):
                return profile, f"{tag} {header[tag]!r}"
    names = {n.casefold() for n in attribute_names}
    for profile, known in _ATTRIBUTE_NAMES:
        hits = sorted(n for n in known if n in names)
        if len(hits) >= (1 if profile == "doors" else 2):
            return profile, f"attribute names {', '.join(repr(h) for h in hits)}"
    tool = header.get("SOURCE-TOOL-ID") or header.get("REQ-IF-TOOL-ID") or "no tool named"
    return DEFAULT_PROFILE, f"the Implementation Guide's names ({tool!r} has no own profile)"
