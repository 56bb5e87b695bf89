"""A persistent cache of compiled CasADi functions, in the user's cache directory.

`lincoulomb.core.codegen.compiled` generates C for a CasADi Function and compiles it; the shared
library it gets is kept here, keyed by a hash of the generated C, the CasADi version, the
compiler and its flags, so a later process (the next ``lincoulomb check`` in a CI job) loads it
instead of compiling again.

* Where: ``$LINCOULOMB_CACHE_DIR``, else the platform's user cache directory
  (`platformdirs.user_cache_dir`, e.g. ``~/.cache/lincoulomb`` on Linux). Nothing is written
  anywhere else.
* Off: ``LINCOULOMB_NO_CACHE=1`` (``lincoulomb --no-cache``): nothing is read or written.
* Safe: every entry is written to a temporary file in the directory and renamed into place, so two
  processes filling the cache at once both succeed and neither sees half a file; each entry
  carries the SHA-256 of its bytes, and one that does not match, or fails to load, is removed and
  rebuilt, never trusted.
* Bounded: beyond `MAX_BYTES` the least recently used entries are removed.
* An unwritable or full cache directory costs one warning on stderr; the run goes on without it.

Beside the entries the cache keeps small JSON notes of what earlier runs measured (`read_note`,
`write_note`: the seconds each design took to check and to report, by which ``-j`` starts the longest
first). A note only orders work: nothing a verdict says comes from it, and one that cannot be read is
ignored.

`lincoulomb cache info` and `lincoulomb cache clear` show and empty it (entries and notes).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

__all__ = ["MAX_BYTES", "SUFFIX", "enabled", "directory", "lookup", "store", "clear", "info", "CacheInfo",
           "read_note", "write_note"]

#: Largest total size of the cache's entries [bytes].
MAX_BYTES = 256 * 1024 * 1024
#: File name ending of a cache entry (a shared library); its SHA-256 sits beside it in ``.sha256``.
SUFFIX = ".so"
#: The names of the cache's own files: nothing else in the directory is ever touched.
_ENTRY = re.compile(r"lc-[0-9a-f]{32}")
_TEMPORARY = ".lincoulomb-tmp-"
#: The cache's notes: small JSON files of what an earlier run measured (``lc-note-NAME.json``).
_NOTE = re.compile(r"lc-note-[a-z-]+\.json")
_warned = False


def enabled() -> bool:
    """Whether the cache is on (``LINCOULOMB_NO_CACHE`` unset or 0)."""
    return os.environ.get("LINCOULOMB_NO_CACHE", "").strip() in ("", "0")


def directory() -> Path:
    """The cache directory (``$LINCOULOMB_CACHE_DIR`` or the platform's user cache directory)."""
    given = os.environ.get("LINCOULOMB_CACHE_DIR")
    if given:
        return Path(given)
    from platformdirs import user_cache_dir

    return Path(user_cache_dir("lincoulomb", appauthor=False))


def _warn(message: str) -> None:
    global _warned
    if not _warned:
        _warned = True
        print(f"lincoulomb: warning: the compiled-function cache is not used ({message}); "
              "set LINCOULOMB_CACHE_DIR or LINCOULOMB_NO_CACHE=1", file=sys.stderr)


def key(*parts: str) -> str:
    """The name of an entry: a hash of everything the compiled library depends on."""
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.encode("utf-8", "replace"))
        digest.update(b"\0")
    return "lc-" + digest.hexdigest()[:32]


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def lookup(name: str) -> Path | None:
    """The path of entry ``name`` when it is present and intact (its SHA-256 matches), else None.

    A damaged or foreign entry is removed. A hit marks the entry as recently used.
    """
    if not enabled():
        return None
    folder = directory()
    path, check = folder / f"{name}{SUFFIX}", folder / f"{name}.sha256"
    try:
        expected = check.read_text().strip()
        if _digest(path) != expected:
            raise ValueError("damaged")
        os.utime(path)
        return path
    except FileNotFoundError:
        return None
    except (OSError, ValueError, UnicodeDecodeError):
        forget(name)
        return None


def forget(name: str) -> None:
    """Remove entry ``name`` (a damaged one, or one that failed to load)."""
    folder = directory()
    for path in (folder / f"{name}{SUFFIX}", folder / f"{name}.sha256"):
        with contextlib.suppress(OSError):
            path.unlink()


def _atomic_write(path: Path, data: bytes) -> None:
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=_TEMPORARY, suffix=path.suffix)
    try:
        with os.fdopen(handle, "wb") as out:
            out.write(data)
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise


def store(name: str, library: Path) -> Path | None:
    """Keep the file ``library`` as entry ``name``; its path in the cache, or None when the cache is off or
    cannot be written (one warning)."""
    if not enabled():
        return None
    folder = directory()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        data = Path(library).read_bytes()
        _atomic_write(folder / f"{name}{SUFFIX}", data)
        _atomic_write(folder / f"{name}.sha256", hashlib.sha256(data).hexdigest().encode())
    except OSError as exc:
        _warn(f"{folder}: {exc.strerror or exc}")
        return None
    _trim(folder)
    return folder / f"{name}{SUFFIX}"


def _entries(folder: Path) -> list[Path]:
    try:
        return [p for p in folder.iterdir() if p.suffix == SUFFIX and _ENTRY.fullmatch(p.stem)]
    except OSError:
        return []


def _trim(folder: Path, limit: int = MAX_BYTES) -> None:
    """Remove the least recently used entries until the cache holds at most ``limit`` bytes."""
    entries = []
    for path in _entries(folder):
        with contextlib.suppress(OSError):
            info = path.stat()
            entries.append((info.st_mtime, info.st_size, path))
    total = sum(size for _, size, _ in entries)
    for _, size, path in sorted(entries):
        if total <= limit:
            break
        forget(path.name[: -len(SUFFIX)])
        total -= size


def _note_path(name: str) -> Path:
    path = directory() / f"lc-note-{name}.json"
    if not _NOTE.fullmatch(path.name):
        raise ValueError(f"a note's name is lowercase words joined by '-', got {name!r}")
    return path


def read_note(name: str) -> dict:
    """The note ``name`` an earlier run wrote (`write_note`), or {} when there is none, the cache is off, or
    the file cannot be read or is not a JSON object. A note is a hint (the order to run jobs in), never a
    result: nothing a verdict says comes from it."""
    if not enabled():
        return {}
    import json

    try:
        data = json.loads(_note_path(name).read_text(encoding="utf-8"))
    except (OSError, ValueError, UnicodeDecodeError):
        return {}
    return data if isinstance(data, dict) else {}


def write_note(name: str, data: dict) -> None:
    """Keep ``data`` (JSON) as the note ``name``, atomically; silently nothing when the cache is off or cannot
    be written (a note is only a hint)."""
    if not enabled():
        return
    import json

    path = _note_path(name)
    with contextlib.suppress(OSError):
        path.parent.mkdir(parents=True, exist_ok=True)
        _atomic_write(path, json.dumps(data).encode("utf-8"))


@dataclass(frozen=True)
class CacheInfo:
    """Where the cache is, whether it is on, and what it holds."""

    directory: Path
    enabled: bool
    entries: int
    bytes: int


def info() -> CacheInfo:
    """The `CacheInfo` of the cache."""
    folder = directory()
    entries = _entries(folder)
    size = 0
    for path in entries:
        with contextlib.suppress(OSError):
            size += path.stat().st_size
    return CacheInfo(folder, enabled(), len(entries), size)


def clear() -> int:
    """Remove every entry and note (and nothing else of the directory); the number of entries removed."""
    folder = directory()
    count = 0
    for path in _entries(folder):
        forget(path.name[: -len(SUFFIX)])
        count += 1
    with contextlib.suppress(OSError):
        for note in folder.glob("lc-note-*.json"):
            if _NOTE.fullmatch(note.name):
                note.unlink()
    with contextlib.suppress(OSError):
        for stray in folder.glob(_TEMPORARY + "*"):
            stray.unlink()
    return count
