"""longeron's parser warm-up kept between test sessions.

longeron parses with the ANTLR Python runtime, whose adaptive prediction fills a DFA per
grammar decision the first time an input needs it: the first parses of the SysML tests cost
about 180 s of CPU in a fresh process (the export alone 42 s), the same texts a fraction of a
second once the DFA holds their decisions. The DFA is a cache of prediction results that ANTLR
itself shares between every parser of a process, so a process that starts with the DFA of an
earlier session parses exactly as one that parsed that session's texts first; every test still
parses its own texts.

:func:`load` fills the parser's and lexer's DFA from ``<cache>/longeron-dfa/<key>.pickle``
(nothing when missing or unreadable: the parses are then cold); :func:`save` writes it back
atomically. The key covers the longeron and antlr4 versions and the generated parser's serialised
grammar, so another grammar never sees this DFA. The grammar's states, the ATN and antlr4's
singleton objects are pickled by reference (persistent ids), so the restored DFA points into
this process's own ATN as one built here would.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
import tempfile
from contextlib import contextmanager
from importlib import metadata
from pathlib import Path


def _grammar():
    from antlr4.atn.ATNSimulator import ATNSimulator
    from antlr4.atn.ATNState import ATNState
    from antlr4.atn.LexerATNSimulator import LexerATNSimulator
    from antlr4.atn.SemanticContext import SemanticContext
    from antlr4.ParserRuleContext import ParserRuleContext
    from antlr4.PredictionContext import PredictionContext
    from antlr4.RuleContext import RuleContext
    from longeron._gen.sysml.SysMLLexer import SysMLLexer
    from longeron._gen.sysml.SysMLParser import SysMLParser

    recognisers = {"parser": SysMLParser, "lexer": SysMLLexer}
    # compared by identity inside antlr4 (``is PredictionContext.EMPTY``, ``is self.ERROR``)
    singletons = {"context-empty": PredictionContext.EMPTY, "semantic-none": SemanticContext.NONE,
                  "sim-error": ATNSimulator.ERROR, "lexer-error": LexerATNSimulator.ERROR,
                  "rule-empty": ParserRuleContext.EMPTY, "rule-context-empty": RuleContext.EMPTY}
    return recognisers, singletons, ATNState


def cache_key() -> str:
    """The longeron and antlr4 versions and a digest of the generated recognisers."""
    recognisers, _, _ = _grammar()
    digest = hashlib.sha256()
    for cls in recognisers.values():
        digest.update(Path(sys.modules[cls.__module__].__file__).read_bytes())
    return (f"longeron-{metadata.version('longeron')}-antlr4-"
            f"{metadata.version('antlr4-python3-runtime')}-{digest.hexdigest()[:16]}")


def state_count() -> int:
    """How many DFA states the SysML parser and lexer hold (grows as inputs need them)."""
    recognisers, _, _ = _grammar()
    return sum(len(dfa.states) for cls in recognisers.values() for dfa in cls.decisionsToDFA)


def _path(cache_dir: Path) -> Path:
    return cache_dir / "longeron-dfa" / f"{cache_key()}.pickle"


@contextmanager
def _deep_recursion():
    # a DFA is a graph of states: pickle walks its edges recursively
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 200_000))
    try:
        yield
    finally:
        sys.setrecursionlimit(old)


def save(cache_dir: Path) -> Path:
    """Write this process's SysML DFA to the cache (atomically); returns the file."""
    recognisers, singletons, atn_state = _grammar()
    by_id = {id(v): k for k, v in singletons.items()}
    atns = {id(cls.atn): name for name, cls in recognisers.items()}

    class Pickler(pickle.Pickler):
        def persistent_id(self, obj):
            if id(obj) in by_id:
                return ("singleton", by_id[id(obj)])
            if id(obj) in atns:
                return ("atn", atns[id(obj)])
            if isinstance(obj, atn_state) and id(obj.atn) in atns:
                return ("state", atns[id(obj.atn)], obj.stateNumber)
            return None

    path = _path(cache_dir)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh, _deep_recursion():
            Pickler(fh, protocol=pickle.HIGHEST_PROTOCOL).dump(
                {name: cls.decisionsToDFA for name, cls in recognisers.items()})
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def load(cache_dir: Path) -> bool:
    """Fill the SysML parser's and lexer's DFA from the cache; False when there is none (or it
    does not fit this grammar), leaving the DFA as it was."""
    recognisers, singletons, _ = _grammar()
    path = _path(cache_dir)

    class Unpickler(pickle.Unpickler):
        def persistent_load(self, pid):
            if pid[0] == "singleton":
                return singletons[pid[1]]
            atn = recognisers[pid[1]].atn
            return atn if pid[0] == "atn" else atn.states[pid[2]]

    try:
        with open(path, "rb") as fh, _deep_recursion():
            dfas = Unpickler(fh).load()
    except (OSError, pickle.UnpicklingError, EOFError, KeyError, IndexError,
            AttributeError, TypeError, ValueError):
        return False
    if set(dfas) != set(recognisers) or any(
            len(dfas[name]) != len(cls.decisionsToDFA) for name, cls in recognisers.items()):
        return False
    for name, cls in recognisers.items():
        cls.decisionsToDFA[:] = dfas[name]      # the list every parser instance shares
    return True
