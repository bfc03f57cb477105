"""Content-addressed store of run records (``.fgs-verify/cache/`` by default).

Layout: ``<dir>/runs/<k[:2]>/<k>.json``, ``k`` the hex of a run key (see
:func:`fgs_verify.campaign.engine.run_key`), each file a :mod:`~fgs_verify.campaign.record`;
``<dir>/figures/`` holds the report's rendered figures (content-addressed by
:mod:`fgs_verify.report.figures`), cleared with the runs.
The folder carries a ``CACHEDIR.TAG`` (backup tools skip it) and a ``.gitignore`` of ``*``.

Location: ``--cache-dir DIR``, else ``$FGS_VERIFY_CACHE_DIR``, else
``<project>/.fgs-verify/cache`` (:func:`resolve_cache_dir`).

Safety:

* writes go to a temporary file in the target folder, then ``os.replace`` — atomic on POSIX
  and Windows — so a reader sees the old file, the new one, or none; two processes writing
  the same key write the same bytes (records are deterministic), so concurrent runs
  sharing a cache never corrupt it;
* every read checks the record's digest and key: a corrupt entry is reported
  (:attr:`ResultCache.corrupt`), removed and treated as a miss — never trusted;
* a cache costs speed only: when it cannot be used (its path is a file, its folder is
  read-only, an entry is a folder that cannot be removed, ``runs/`` vanished under a
  concurrent ``cache clear`` and cannot be made again), the run goes on without it and says
  so once — ``cache not writable: running without it (REASON)`` — through ``warn``
  (:attr:`ResultCache.unusable` keeps the reason).

A run key holds the code identity, so records of other simulation code are never read;
``<dir>/code-identity.json`` keeps the identity that last stored runs, and
:meth:`ResultCache.identity_change` says once (the first time another identity stores) why
the cached runs are simulated again.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ..file_modes import follow_umask
from .fingerprint import canonical_json, identity_mismatch
from .record import CorruptRecord, RunRecord, decode, encode

#: Environment variable naming the cache folder.
ENV_VAR = "FGS_VERIFY_CACHE_DIR"
#: Default folder, relative to the project.
DEFAULT_RELATIVE = Path(".fgs-verify") / "cache"

_TAG = ("Signature: 8a477f597d28d172789f06886806bc55\n"
        "# This file is a cache directory tag created by fgs-verify (run results).\n"
        "# For information about cache directory tags see https://bford.info/cachedir/\n")


def _stderr(line: str) -> None:
    print(f"fgs-verify: {line}", file=sys.stderr, flush=True)


def _reason(exc: OSError, path: Path) -> str:
    name = getattr(exc, "filename2", None) or exc.filename   # os.replace: the target
    where = Path(name) if name else path
    if where.name.startswith(".tmp-"):       # the temporary file: name its folder
        where = where.parent
    return f"{exc.strerror or type(exc).__name__}: {where}"


def resolve_cache_dir(cli_value: str | os.PathLike | None, project_root: str | Path) -> Path:
    """``cli_value``, else ``$FGS_VERIFY_CACHE_DIR``, else ``<project>/.fgs-verify/cache``."""
    if cli_value:
        return Path(cli_value)
    env = os.environ.get(ENV_VAR, "").strip()
    return Path(env) if env else Path(project_root) / DEFAULT_RELATIVE


@dataclass(frozen=True)
class CacheInfo:
    """What ``fgs-verify cache info`` prints: run records, figure files, bytes of both."""

    location: Path
    entries: int
    size_bytes: int
    figures: int = 0


class ResultCache:
    """Run records by key (a ``sha256:`` digest or its hex)."""

    def __init__(self, root: str | Path, warn: Callable[[str], None] | None = None):
        self.root = Path(root)
        self.corrupt: list[str] = []    # one line per corrupt entry met (path: reason)
        self.unusable: str | None = None   # why nothing more is stored (said once)
        self._warn = warn or _stderr
        self._identity: dict | None = None
        self._identity_stored = False

    def _give_up(self, reason: str) -> None:
        """Store nothing more in this run; say why, once."""
        if self.unusable is None:
            self.unusable = reason
            self._warn(f"cache not writable: running without it ({reason})")

    def _not_a_folder(self) -> str | None:
        if self.root.exists() and not self.root.is_dir():
            return f"the cache path {self.root} is a file, not a folder"
        return None

    @staticmethod
    def _hex(key: str) -> str:
        return key.split(":", 1)[1] if key.startswith("sha256:") else key

    @property
    def figures_dir(self) -> Path:
        """Where the report keeps its rendered figures (``render_reports(figure_cache_dir=)``)."""
        return self.root / "figures"

    def path_for(self, key: str) -> Path:
        """The file of ``key`` (it may not exist)."""
        h = self._hex(key)
        return self.root / "runs" / h[:2] / f"{h}.json"

    def get(self, key: str) -> RunRecord | None:
        """The record of ``key``, or None (missing, unreadable or corrupt)."""
        path = self.path_for(key)
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            return None
        except NotADirectoryError:          # the cache path (or runs/, or a shard) is a file
            self._give_up(self._not_a_folder() or f"a file stands where {path.parent} "
                                                  "should be a folder")
            return None
        except IsADirectoryError:
            self.corrupt.append(f"{path}: a folder, not a run record")
            shutil.rmtree(path, ignore_errors=True)
            return None
        except OSError as exc:
            self.corrupt.append(f"{path}: unreadable ({exc.strerror or exc})")
            return None
        try:
            return decode(data, key)
        except CorruptRecord as exc:
            self.corrupt.append(f"{path}: {exc}")
            try:
                path.unlink()
            except OSError:
                pass
            return None

    def put(self, key: str, record: RunRecord) -> None:
        """Store ``record`` under ``key`` atomically (temp file + ``os.replace``)."""
        if self.unusable is not None:
            return
        path = self.path_for(key)
        data = encode(key, record)
        for attempt in (1, 2):   # runs/ may vanish under a concurrent `cache clear`: redo once
            try:
                self._ensure_root()
                self._store_identity()
                path.parent.mkdir(parents=True, exist_ok=True)
                self._write(path, data)
                return
            except FileNotFoundError as exc:
                if attempt == 2:
                    self._give_up(_reason(exc, path))
            except OSError as exc:
                self._give_up(self._not_a_folder() or _reason(exc, path))
                return

    def identity_change(self, identity: dict) -> str | None:
        """Why this cache's runs do not serve ``identity`` (``code_identity()``): one line
        naming the first difference from the identity that last stored runs here, or None
        (same identity, or an empty cache). The new identity is recorded, so the line is
        given once per change."""
        self._identity = identity
        try:
            old = json.loads(self._identity_path.read_bytes())
        except (OSError, ValueError):
            old = None
        if old == identity:
            self._identity_stored = True
            return None
        if not self._entries():
            return None
        try:
            self._store_identity()
        except OSError as exc:
            self._give_up(self._not_a_folder() or _reason(exc, self._identity_path))
        why = (identity_mismatch(old, identity) if isinstance(old, dict) else
               "runs of an earlier fgs-verify, which recorded no code identity")
        return (f"{self.root}: the simulation code changed since these runs were cached "
                f"({why or 'the code identity'}): they are simulated again")

    def recorded_identity(self) -> dict | None:
        """The code identity that last stored runs here (None: none recorded, unreadable)."""
        try:
            old = json.loads(self._identity_path.read_bytes())
        except (OSError, ValueError):
            return None
        return old if isinstance(old, dict) else None

    @property
    def _identity_path(self) -> Path:
        return self.root / "code-identity.json"

    def _store_identity(self) -> None:
        if self._identity is not None and not self._identity_stored:
            self._ensure_root()
            self._write(self._identity_path, canonical_json(self._identity))
            self._identity_stored = True

    @staticmethod
    def _write(path: Path, data: bytes) -> None:
        """``data`` into ``path`` atomically (temp file in its folder + ``os.replace``)."""
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=path.suffix, dir=path.parent)
        follow_umask(fd)
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
            os.replace(tmp, path)
        except BaseException:
            try:
                os.unlink(tmp)
            except OSError:
                pass
            raise

    def _ensure_root(self) -> None:
        tag = self.root / "CACHEDIR.TAG"
        if tag.is_file():
            return
        self.root.mkdir(parents=True, exist_ok=True)
        for name, text in (("CACHEDIR.TAG", _TAG), (".gitignore", "*\n")):
            target = self.root / name
            if not target.exists():
                fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=self.root)
                follow_umask(fd)
                with os.fdopen(fd, "w", encoding="utf-8") as fh:
                    fh.write(text)
                os.replace(tmp, target)

    def _entries(self) -> list[Path]:
        runs = self.root / "runs"
        return sorted(runs.glob("*/*.json")) if runs.is_dir() else []

    def _figures(self) -> list[Path]:
        d = self.figures_dir
        return sorted(p for p in d.iterdir() if p.is_file()) if d.is_dir() else []

    def info(self) -> CacheInfo:
        """Location, number of run records and figures, their total size."""
        entries, figures = self._entries(), self._figures()
        size = 0
        for p in entries + figures:
            try:
                size += p.stat().st_size
            except OSError:
                pass
        return CacheInfo(self.root, len(entries), size, len(figures))

    def clear(self) -> int:
        """Remove every run record, figure and validation result (the ``validation/`` entries
        of :mod:`fgs_verify.validation.cache`); returns how many run records there were."""
        n = len(self._entries())
        for sub in (self.root / "runs", self.figures_dir, self.root / "validation"):
            shutil.rmtree(sub, ignore_errors=True)
        return n
