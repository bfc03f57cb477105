"""Run records shared by the campaigns of one command, in memory.

``fgs-verify run`` simulates the verification's runs and the validation cases' runs in one
campaign (one pool, both CPUs busy); the validation code later asks the engine for its runs
as it always did (``simulate_batch``, no cache) and gets them from this memo instead of
simulating them again::

    memo = RecordMemo()
    with sharing(memo):
        run_scenarios(verification_and_validation_requests, executor=spec, cache=cache)
        ...   # every campaign here reads and fills the memo
        simulate_batch(model, scenario, seeds)           # served from the memo

A record is found by its run key (model content, scenario, seed, code identity), so a run
served from the memo is the run the engine would have simulated: the same bits. Records
live as long as the memo (one command).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from contextvars import ContextVar

from .record import RunRecord


class RecordMemo:
    """Run records by key, in memory; what the engine needs of a result cache."""

    def __init__(self) -> None:
        self._records: dict[str, RunRecord] = {}
        self.corrupt: list[str] = []     # never any: nothing is decoded

    def __len__(self) -> int:
        return len(self._records)

    def get(self, key: str) -> RunRecord | None:
        return self._records.get(key)

    def put(self, key: str, record: RunRecord) -> None:
        self._records[key] = record

    def identity_change(self, identity: dict) -> None:
        """Never a change: every key holds the code identity that made its record."""
        return None


_ACTIVE: ContextVar[RecordMemo | None] = ContextVar("fgs_verify_record_memo", default=None)


def active_memo() -> RecordMemo | None:
    """The memo the campaigns of this context share, or None."""
    return _ACTIVE.get()


@contextlib.contextmanager
def sharing(memo: RecordMemo) -> Iterator[RecordMemo]:
    """Campaigns run in this block (this thread's context) read and fill ``memo``."""
    token = _ACTIVE.set(memo)
    try:
        yield memo
    finally:
        _ACTIVE.reset(token)


__all__ = ["RecordMemo", "active_memo", "sharing"]
