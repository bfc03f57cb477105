"""Fuzz of trade files (issue 25 item 3): hypothesis mutations of the shipped trades (a leaf
replaced by a hostile scalar, a key dropped or added, a list emptied, the text cut or
spliced) loaded the way ``trade run`` loads them (``trade.plan.load_trade``: schema, cost
expressions, factor paths against the model, the base case) and listed by ``trade list``.
Each either loads, or is refused with exit 2 (a located ``SpecError``); never exit 3, a
traceback, or a hang (each example runs under a 20 s alarm).

``FGS_VERIFY_FUZZ_EXAMPLES`` sets the number of examples (as in ``test_spec_fuzz``).
"""

from __future__ import annotations

import contextlib
import os
import signal
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fgs_verify.cli import main
from fgs_verify.errors import FgsVerifyError
from fgs_verify.trade.plan import load_trade

from trade_project import trade_project
from verify_builders import REPO

TRADES = sorted((REPO / "trades").glob("*.yaml"))
SEEDS = {p.stem: yaml.safe_load(p.read_text(encoding="utf-8")) for p in TRADES}
EXAMPLES = max(int(os.environ.get("FGS_VERIFY_FUZZ_EXAMPLES", "300")) // 5, 30)
FUZZ = settings(max_examples=EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                       HealthCheck.function_scoped_fixture])
ALARM_S = 20

HOSTILE = st.sampled_from([
    None, True, 0, -1, 1e308, float("inf"), float("nan"), 2 ** 70, "", "x", "9 ** 9 ** 9",
    "(x", "exp(x * 1000)", "10.0 ** 400", "(" * 200 + "x" + ")" * 200, "__import__('os')",
    "x" * 5000, "sensors.gyro.nope", "models/../../etc/passwd", "VC-NOPE-01", [], {},
    [None], {"min": 1, "max": 0}, {"min": 0, "max": 1, "count": 10 ** 9},
    {"values": []}, {"values": [1, "a", None]}, "2024-01-01", "\u0000", "\ud7ff" * 3])
SCALARS = st.one_of(HOSTILE, st.integers(), st.floats(allow_nan=True), st.text(max_size=30))


def _paths(doc, prefix=()):
    """Every (path, value) of a parsed YAML document, containers included."""
    yield prefix, doc
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from _paths(v, (*prefix, i))


def _set(doc, path, value):
    if not path:
        return value
    parent = doc
    for p in path[:-1]:
        parent = parent[p]
    parent[path[-1]] = value
    return doc


def _drop(doc, path):
    parent = doc
    for p in path[:-1]:
        parent = parent[p]
    del parent[path[-1]]
    return doc


@st.composite
def mutated_trade(draw) -> tuple[str, str]:
    """(trade name, YAML text): a shipped trade with 1-3 mutations."""
    name = draw(st.sampled_from(sorted(SEEDS)))
    doc = yaml.safe_load(yaml.safe_dump(SEEDS[name]))      # a deep copy
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p, _ in _paths(doc)] if isinstance(doc, (dict, list)) else [()]
        path = draw(st.sampled_from(paths))
        op = draw(st.sampled_from(["set", "set", "drop", "add", "empty"]))
        if op == "set" or not path:
            doc = _set(doc, path, draw(SCALARS))
        elif op == "drop":
            doc = _drop(doc, path)
        elif op == "add":
            target = doc
            for p in path[:-1]:
                target = target[p]
            if isinstance(target, dict):
                target[draw(st.text(min_size=1, max_size=12))] = draw(SCALARS)
            elif isinstance(target, list):
                target.append(draw(SCALARS))
        else:
            doc = _set(doc, path, [] if draw(st.booleans()) else {})
    text = yaml.safe_dump(doc, allow_unicode=True, sort_keys=False)
    if draw(st.integers(0, 4)) == 0:                        # text-level damage
        cut = draw(st.integers(0, len(text)))
        text = text[:cut] + draw(st.sampled_from(["", "\n  - [", ": :", "\t", "&a x\n*a"]))
    return name, text


@contextlib.contextmanager
def _alarm(seconds: int):
    def fire(signum, frame):
        raise TimeoutError(f"a trade took more than {seconds} s to load")

    old = signal.signal(signal.SIGALRM, fire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


@pytest.fixture(scope="module")
def project(tmp_path_factory) -> Path:
    return trade_project(tmp_path_factory.mktemp("tradefuzz"))


@FUZZ
@given(mutated_trade())
def test_a_mutated_trade_loads_or_is_refused_with_exit_2(project, capsys, case):
    name, text = case
    path = project / "trades" / f"{name}.yaml"
    original = path.read_bytes()
    path.write_text(text, encoding="utf-8")
    try:
        with _alarm(ALARM_S):
            try:
                load_trade(name, project, max_points=2, runs=1)
            except FgsVerifyError as exc:
                assert exc.exit_code == 2, f"{type(exc).__name__}: {exc}"
            capsys.readouterr()
            rc = main(["--project", str(project), "trade", "list"])
        err = capsys.readouterr().err
        assert rc in (0, 2) and "internal error" not in err and "Traceback" not in err, err
    finally:
        path.write_bytes(original)


def test_the_shipped_trades_load(project):
    for name in SEEDS:
        assert load_trade(name, project, max_points=2, runs=1).points
