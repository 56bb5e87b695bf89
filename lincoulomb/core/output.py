"""Writing results: JSON encoding and atomic file and directory writes.

Every result file is written beside its destination and moved into place with
`os.replace`, so an interrupted run leaves the previous result intact.
"""

import contextlib
import json
import math
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from .errors import ParameterError

__all__ = ["jsonable", "dumps", "write_text_atomic", "write_bytes_atomic", "atomic_directory", "table_markdown",
           "table_csv"]


def jsonable(obj):
    """Plain-Python copy of ``obj`` for JSON: numpy scalars and arrays unwrapped, inf and nan as None."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        value = float(obj)
        return value if math.isfinite(value) else None
    if isinstance(obj, complex):
        return [jsonable(obj.real), jsonable(obj.imag)]
    return obj


def dumps(obj):
    """JSON text of ``obj`` (see `jsonable`), indented, strict (no NaN)."""
    return json.dumps(jsonable(obj), indent=2, allow_nan=False)


def write_bytes_atomic(path, data):
    """Write ``data`` to ``path`` through a temporary file in the same directory."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, 0o666 & ~_umask())     # mkstemp makes 0600; results are ordinary files
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_text_atomic(path, text):
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    write_bytes_atomic(path, text.encode("utf-8"))


@contextlib.contextmanager
def atomic_directory(path, marker="metrics.json"):
    """Build a directory beside ``path`` and move it into place only if the block succeeds.

    Yields the temporary directory to write into. On success the previous
    ``path`` (if any) is replaced as a whole; on failure it is left untouched.
    Only an empty directory or an earlier output (one holding ``marker``) is
    ever replaced: anything else at ``path`` is a `ParameterError` on ``--out``
    and nothing is written.
    """
    path = Path(path).resolve()
    if path.exists():
        if not path.is_dir():
            raise ParameterError("--out", f"{path} exists and is not a directory")
        if any(path.iterdir()) and not (path / marker).is_file():
            raise ParameterError("--out", f"{path} holds other files (no {marker}); refusing to replace it")
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
    os.chmod(tmp, 0o777 & ~_umask())         # mkdtemp makes 0700
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if path.exists():
        old = path.with_name(f".{path.name}.old-{os.getpid()}")
        os.replace(path, old)
    os.replace(tmp, path)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _cell(value, spec):
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "pass" if value else "FAIL"
    if isinstance(value, (int, float, np.floating)) and spec != "s":
        return format(float(value), spec)
    return str(value)


def table_markdown(rows, columns):
    """A GitHub Markdown table of ``rows`` (dicts) for ``columns`` = (key, header, format) triples."""
    lines = ["| " + " | ".join(header for _, header, _ in columns) + " |",
             "|" + "|".join("---" for _ in columns) + "|"]
    for row in rows:
        lines.append("| " + " | ".join(_cell(row.get(key), spec).replace("|", "\\|") for key, _, spec in columns)
                     + " |")
    return "\n".join(lines) + "\n"


def table_csv(rows, columns):
    """CSV text of ``rows`` for ``columns`` (keys as the header, full precision, empty for None)."""
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([key for key, _, _ in columns])
    for row in rows:
        writer.writerow(["" if row.get(key) is None else (repr(float(row[key])) if isinstance(row[key], float)
                                                           else row[key]) for key, _, _ in columns])
    return buffer.getvalue()
