"""Reading design files: TOML in, typed and bounded values out, every error naming the key.

A design file holds SI values with the unit in the key name. Each capability
declares its tables and keys and reads them through a `Table`, which

* rejects an unknown key at once, naming it and suggesting the nearest valid
  one (``formation.seperation_m: unknown key; did you mean 'separation_m'?``),
* checks types, finiteness and documented bounds, naming the key,
* quotes user text, so every message is a single line.

`read_design_file` reads only regular files of at most `MAX_FILE_BYTES`, so a
named pipe, a device or a huge file is refused instead of hanging or exhausting
memory. It returns the parsed table with the bytes it read (`DesignFile`), so that a
report's SHA-256 is of the very bytes its numbers come from. Which kind of design a
file holds is decided by the registry of the design layer (`lincoulomb.design`).
"""

import contextlib
import difflib
import math
import os
import re
import stat
import tomllib
from dataclasses import dataclass
from pathlib import Path

from .errors import DesignFileError, ParameterError
from .text import one_line, show

__all__ = ["MAX_FILE_BYTES", "MAX_DEPTH", "MAX_NAME_LENGTH", "DesignFile", "Table", "read_design_file",
           "parse_design_bytes", "context"]

#: Largest design file read [bytes].
MAX_FILE_BYTES = 1 << 20
#: Deepest nesting of tables and arrays accepted.
MAX_DEPTH = 16
#: Longest design name (it names output directories).
MAX_NAME_LENGTH = 100

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def _too_deep(value):
    """The dotted key (as TOML writes it) holding tables or arrays nested deeper than `MAX_DEPTH`, or None.

    Walks without recursion; the key names the value's tables down to the first array.
    """
    stack = [(value, 0, "")]
    while stack:
        item, level, key = stack.pop()
        if not isinstance(item, (dict, list)):
            continue
        if level + 1 > MAX_DEPTH:
            return key or "design"
        if isinstance(item, dict):
            stack.extend((v, level + 1, f"{key}.{_quote(k)}" if key else _quote(k)) for k, v in item.items())
        else:
            stack.extend((v, level + 1, key) for v in item)
    return None


@dataclass(frozen=True)
class DesignFile:
    """A design file as read: its path, the bytes read and the parsed TOML.

    Attributes
    ----------
    path : Path
    raw : bytes
        What was read, once: the SHA-256 of a report is of these bytes.
    data : dict
        The parsed TOML.
    """

    path: Path
    raw: bytes
    data: dict

    @property
    def sha256(self) -> str:
        import hashlib

        return hashlib.sha256(self.raw).hexdigest()


def read_design_file(path) -> DesignFile:
    """Read and parse a TOML design file; every failure is a `DesignFileError` naming the file.

    Only a regular file of at most `MAX_FILE_BYTES` is read (opened without
    blocking, so a named pipe cannot hang the run); UTF-8, with or without a
    byte-order mark.
    """
    label = str(path)
    if not label:
        raise DesignFileError("design", "the design file path is empty")
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise DesignFileError(label, "no such design file") from None
    except PermissionError:
        raise DesignFileError(label, "cannot be read (permission denied)") from None
    except OSError as exc:
        raise DesignFileError(label, f"cannot be opened ({exc.strerror or exc})") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise DesignFileError(label, "is a directory, not a design file")
        if not stat.S_ISREG(info.st_mode):
            raise DesignFileError(label, "is not a regular file (a pipe, socket or device)")
        if info.st_size > MAX_FILE_BYTES:
            raise DesignFileError(label, f"is larger than {MAX_FILE_BYTES // 1024} KiB; design files are small")
        with os.fdopen(os.dup(fd), "rb") as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise DesignFileError(label, f"cannot be read ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    return DesignFile(Path(path), data, parse_design_bytes(data, label))


def parse_design_bytes(data: bytes, label: str = "design") -> dict:
    """The TOML table of a design file's bytes; a `DesignFileError` naming ``label`` when they are not one."""
    if len(data) > MAX_FILE_BYTES:
        raise DesignFileError(label, f"is larger than {MAX_FILE_BYTES // 1024} KiB; design files are small")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise DesignFileError(label, "is not UTF-8 text") from None
    try:
        parsed = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DesignFileError(label, f"invalid TOML: {exc}") from None
    except RecursionError:
        raise DesignFileError(label, f"nested more than {MAX_DEPTH} levels deep") from None
    deep = _too_deep(parsed)
    if deep is not None:
        raise DesignFileError(deep, f"nested more than {MAX_DEPTH} levels deep (in {one_line(label)})")
    return parsed


def _quote(name):
    """A key as TOML writes it: bare when it can be, quoted (one line) otherwise."""
    name = str(name)
    return name if _BARE_KEY.fullmatch(name) else '"' + one_line(name).replace('"', '\\"') + '"'


@contextlib.contextmanager
def context(table, keys, *more):
    """Re-raise a `ParameterError` of a constructor as a `DesignFileError` naming the design key.

    ``keys`` maps the constructor's argument names to the keys of ``table``
    that feed them (``{"orbit_radius": "orbit_radius_m"}``); further
    ``(table, keys)`` pairs may follow for constructors fed by several tables
    (absent tables may be None).
    """
    try:
        yield
    except DesignFileError:
        raise
    except ParameterError as exc:
        for t, mapping in ((table, keys),) + tuple(zip(more[::2], more[1::2])):
            if t is not None and exc.field in mapping:
                raise DesignFileError(t.key(mapping[exc.field]), exc.message) from None
        raise DesignFileError(table.prefix or exc.field, exc.message) from None


class Table:
    """Typed, bounded access to one TOML table whose keys are declared up front.

    Parameters
    ----------
    data : dict
        The parsed table.
    prefix : str
        Its dotted name in the file ("" for the top level).
    keys : iterable of str
        Every key the table may hold. An unknown key is an error at once, with
        the nearest valid key suggested.
    """

    def __init__(self, data, prefix="", keys=()):
        if not isinstance(data, dict):
            raise DesignFileError(prefix or "design", "must be a table ([section])")
        self.data = data
        self.prefix = prefix
        self.keys = tuple(keys)
        for name in data:
            if name not in self.keys:
                raise self.error(name, "unknown key" + _suggestion(name, self.keys))

    def key(self, name):
        """Dotted, quoted name of key ``name`` of this table, as the user wrote it."""
        return f"{self.prefix}.{_quote(name)}" if self.prefix else _quote(name)

    def error(self, name, message):
        return DesignFileError(self.key(name), message)

    def has(self, name):
        return name in self.data

    def raw(self, name, required=False, default=None):
        if name not in self.data:
            if required:
                raise self.error(name, "missing required key")
            return default
        return self.data[name]

    def table(self, name, keys, required=False):
        """Sub-table ``name`` as a `Table` with its own ``keys`` (None when absent and optional)."""
        value = self.raw(name, required)
        if value is None:
            return None
        if not isinstance(value, dict):
            raise self.error(name, "must be a table ([section])")
        return Table(value, self.key(name), keys)

    def string(self, name, required=False, default=None, choices=None, max_length=200):
        value = self.raw(name, required, default)
        if value is None:
            return None
        if not isinstance(value, str):
            raise self.error(name, f"must be a string, got {show(value)}")
        if choices is not None and value not in choices:
            raise self.error(name, f"must be one of {', '.join(repr(c) for c in choices)}, got {show(value)}")
        if len(value) > max_length:
            raise self.error(name, f"must be at most {max_length} characters, got {len(value)}")
        return value

    def _number(self, name, value, minimum=None, maximum=None, positive=False, nonnegative=False):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(name, f"must be a number, got {show(value)}")
        try:
            value = float(value)
        except OverflowError:
            raise self.error(name, "is too large a number") from None
        if not math.isfinite(value):
            raise self.error(name, f"must be finite, got {show(value)}")
        if positive and value <= 0:
            raise self.error(name, f"must be positive, got {show(value)}")
        if nonnegative and value < 0:
            raise self.error(name, f"must not be negative, got {show(value)}")
        if minimum is not None and value < minimum:
            raise self.error(name, f"must be at least {minimum:g}, got {show(value)}")
        if maximum is not None and value > maximum:
            raise self.error(name, f"must be at most {maximum:g}, got {show(value)}")
        return value

    def number(self, name, required=False, default=None, **bounds):
        """A finite float; ``bounds`` are ``minimum``, ``maximum`` (inclusive), ``positive``, ``nonnegative``."""
        value = self.raw(name, required, default)
        if value is None:
            return None
        return self._number(name, value, **bounds)

    def integer(self, name, required=False, default=None, minimum=None, maximum=None):
        value = self.raw(name, required, default)
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(name, f"must be an integer, got {show(value)}")
        if minimum is not None and value < minimum:
            raise self.error(name, f"must be at least {minimum}, got {show(value)}")
        if maximum is not None and value > maximum:
            raise self.error(name, f"must be at most {maximum}, got {show(value)}")
        return value

    def boolean(self, name, default=None):
        value = self.raw(name, default=default)
        if not isinstance(value, bool):
            raise self.error(name, f"must be true or false, got {show(value)}")
        return value

    def numbers(self, name, required=False, count=None, min_count=None, max_count=None, **bounds):
        """A list of finite floats, each within ``bounds`` (see `number`)."""
        value = self.raw(name, required)
        if value is None:
            return None
        if not isinstance(value, list):
            raise self.error(name, f"must be a list of numbers, got {show(value)}")
        if count is not None and len(value) != count:
            raise self.error(name, f"must have {count} values, got {len(value)}")
        if min_count is not None and len(value) < min_count:
            raise self.error(name, f"must have at least {min_count} values, got {len(value)}")
        if max_count is not None and len(value) > max_count:
            raise self.error(name, f"must have at most {max_count} values, got {len(value)}")
        return [self._number(name, v, **bounds) for v in value]

    def design_name(self, name="name"):
        """The design's name: it names output folders, so it is a short, printable, plain file name."""
        value = self.raw(name, required=True)
        if not isinstance(value, str):
            raise self.error(name, f"must be a string, got {show(value)}")
        if len(value) > MAX_NAME_LENGTH:
            raise self.error(name, f"must be at most {MAX_NAME_LENGTH} characters, got {len(value)}")
        if (not value.strip() or value in (".", "..") or value.startswith(".") or not value.isprintable()
                or any(c in value for c in "/\\")):
            raise self.error(name, "must be a plain file name: printable, one line, no path separators, not "
                                   f"empty or hidden, got {show(value)}")
        return value

    def one_of(self, *names):
        """Name of the single key present among ``names``; error if none or several."""
        present = [n for n in names if n in self.data]
        if len(present) != 1:
            listed = " or ".join(self.key(n) for n in names)
            what = "missing" if not present else "conflicting"
            raise DesignFileError(listed, f"{what}: give exactly one of them")
        return present[0]


def _suggestion(name, valid):
    match = difflib.get_close_matches(str(name), list(valid), n=1, cutoff=0.6)
    if not match and isinstance(name, str):
        lowered = {v.lower(): v for v in valid}
        match = [lowered[name.lower()]] if name.lower() in lowered else []
    return f"; did you mean {match[0]!r}?" if match else f"; valid keys: {', '.join(valid)}"
