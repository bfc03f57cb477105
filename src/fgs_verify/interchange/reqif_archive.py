"""The bytes of a ``.reqif`` file or of the ``*.reqif`` members of a ``.reqifz``, within
stated bounds of size, member count and compression ratio (zip bombs, huge members).

Every bound is checked before the bytes it guards are held in memory: a file's size by
``stat``, a member's by its ``ZipInfo`` (file size and compression ratio), the archive's
member count and total from the central directory; and since headers can lie, each member
is then inflated in chunks and the read stops as soon as it passes its bound. A bound
exceeded is a :class:`SpecError` naming the file (``ARCHIVE!MEMBER``), what was found and
the limit's name and value.
"""

from __future__ import annotations

import zipfile
import zlib
from pathlib import Path

from ..errors import NO_PLACE, Issue, SpecError
from ..spec.limits import size_text

#: Largest ReqIF document (a ``.reqif`` file or one member of a ``.reqifz``), bytes: its lxml
#: tree takes ~5-10 times this in memory.
MAX_REQIF_DOCUMENT_BYTES = 64 * 1024 * 1024

#: Largest total of the ``.reqif`` members of one archive (uncompressed), bytes.
MAX_REQIFZ_TOTAL_BYTES = 128 * 1024 * 1024

#: Most ``.reqif`` documents in one archive.
MAX_REQIFZ_DOCUMENTS = 200

#: Most members of any kind (attachments included) in one archive's directory.
MAX_REQIFZ_MEMBERS = 10_000

#: Highest compression ratio (uncompressed / compressed) of a ``.reqif`` member larger than
#: :data:`RATIO_CHECKED_ABOVE_BYTES`: XML deflates 5-30 times; a zip bomb ~1000 times.
MAX_REQIFZ_RATIO = 200

#: Members at most this large are not ratio-checked (a small member cannot exhaust memory).
RATIO_CHECKED_ABOVE_BYTES = 1024 * 1024

_CHUNK = 1024 * 1024


def _refuse(label: str, message: str) -> SpecError:
    return SpecError(Issue(label, *NO_PLACE, message))


def _too_big(label: str, what: str, n: int, limit: int, name: str) -> SpecError:
    return _refuse(label, f"{what} is {size_text(n)} ({n} bytes), more than the limit of "
                          f"{size_text(limit)} ({name} = {limit} bytes)")


def read_document_file(path: Path) -> bytes:
    """The bytes of a plain ``.reqif`` file, refused above :data:`MAX_REQIF_DOCUMENT_BYTES`
    before it is read."""
    label = str(path)
    try:
        with path.open("rb") as f:
            data = f.read(MAX_REQIF_DOCUMENT_BYTES + 1)
    except FileNotFoundError:
        raise _refuse(label, "file not found") from None
    except OSError as exc:
        raise _refuse(label, f"cannot read file: {exc}") from None
    if len(data) > MAX_REQIF_DOCUMENT_BYTES:
        size = path.stat().st_size
        raise _too_big(label, "the document", size, MAX_REQIF_DOCUMENT_BYTES,
                       "MAX_REQIF_DOCUMENT_BYTES")
    return data


def _check_directory(label: str, zf: zipfile.ZipFile) -> list[zipfile.ZipInfo]:
    infos = zf.infolist()
    if len(infos) > MAX_REQIFZ_MEMBERS:
        raise _refuse(label, f"the archive has {len(infos)} members, more than the limit of "
                             f"{MAX_REQIFZ_MEMBERS} (MAX_REQIFZ_MEMBERS)")
    docs = sorted((i for i in infos if i.filename.lower().endswith(".reqif")
                   and not i.is_dir()), key=lambda i: i.filename)
    if len(docs) > MAX_REQIFZ_DOCUMENTS:
        raise _refuse(label, f"the archive holds {len(docs)} .reqif documents, more than the "
                             f"limit of {MAX_REQIFZ_DOCUMENTS} (MAX_REQIFZ_DOCUMENTS)")
    for info in docs:
        _check_member_header(f"{label}!{info.filename}", info)
    total = sum(i.file_size for i in docs)
    if total > MAX_REQIFZ_TOTAL_BYTES:
        raise _too_big(label, f"the total of its {len(docs)} .reqif documents", total,
                       MAX_REQIFZ_TOTAL_BYTES, "MAX_REQIFZ_TOTAL_BYTES")
    return docs


def _ratio_problem(label: str, size: int, compressed: int) -> SpecError | None:
    if size <= RATIO_CHECKED_ABOVE_BYTES or size <= MAX_REQIFZ_RATIO * max(compressed, 1):
        return None
    return _refuse(label, f"the member inflates {size / max(compressed, 1):.0f} times "
                          f"({size_text(compressed)} to {size_text(size)} or more), more than "
                          f"the limit of {MAX_REQIFZ_RATIO} (MAX_REQIFZ_RATIO; a zip bomb?)")


def _check_member_header(label: str, info: zipfile.ZipInfo) -> None:
    if info.file_size > MAX_REQIF_DOCUMENT_BYTES:
        raise _too_big(label, "the member (by its zip header)", info.file_size,
                       MAX_REQIF_DOCUMENT_BYTES, "MAX_REQIF_DOCUMENT_BYTES")
    problem = _ratio_problem(label, info.file_size, info.compress_size)
    if problem is not None:
        raise problem


def _read_member(zf: zipfile.ZipFile, info: zipfile.ZipInfo, label: str, budget: int) -> bytes:
    """The member's bytes, inflated in chunks; stops at the first bound it passes (headers
    can lie about the size)."""
    parts: list[bytes] = []
    n = 0
    with zf.open(info) as f:
        while True:
            chunk = f.read(_CHUNK)
            if not chunk:
                break
            n += len(chunk)
            if n > MAX_REQIF_DOCUMENT_BYTES:
                raise _too_big(label, f"the member (its header says {size_text(info.file_size)}"
                                      "; inflated so far)", n, MAX_REQIF_DOCUMENT_BYTES,
                               "MAX_REQIF_DOCUMENT_BYTES")
            if n > budget:
                raise _too_big(label.rsplit("!", 1)[0], "the total of its .reqif documents "
                               "(inflated; more than their headers say)",
                               MAX_REQIFZ_TOTAL_BYTES - budget + n, MAX_REQIFZ_TOTAL_BYTES,
                               "MAX_REQIFZ_TOTAL_BYTES")
            problem = _ratio_problem(label, n, info.compress_size)
            if problem is not None:
                raise problem
            parts.append(chunk)
    return b"".join(parts)


def read_archive_documents(path: Path) -> list[tuple[str, bytes]]:
    """``(ARCHIVE!MEMBER, bytes)`` of every ``*.reqif`` member of the archive at ``path``
    (sorted by name), within the bounds above; a broken or empty archive is an error."""
    label = str(path)
    try:
        with zipfile.ZipFile(path) as zf:
            docs = _check_directory(label, zf)
            if not docs:
                names = [i.filename for i in zf.infolist()][:20]
                raise _refuse(label, "the archive holds no .reqif document (members: "
                                     f"{', '.join(names) or 'none'})")
            out, budget = [], MAX_REQIFZ_TOTAL_BYTES
            for info in docs:
                data = _read_member(zf, info, f"{label}!{info.filename}", budget)
                budget -= len(data)
                out.append((f"{label}!{info.filename}", data))
            return out
    except (zipfile.BadZipFile, zipfile.LargeZipFile, zlib.error, EOFError) as exc:
        raise _refuse(label, f"broken .reqifz archive: {exc}") from None
    except NotImplementedError as exc:     # an unsupported compression method
        raise _refuse(label, f"unreadable .reqifz archive: {exc}") from None
    except OSError as exc:
        raise _refuse(label, f"cannot read file: {exc}") from None


def is_zip(path: Path) -> bool:
    try:
        return zipfile.is_zipfile(path)
    except OSError:
        return False
