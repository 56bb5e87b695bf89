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

__all__ = ["jsonable", "dumps", "write_text_atomic", "write_bytes_atomic", "atomic_directory"]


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
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text_atomic(path, text):
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    write_bytes_atomic(path, text.encode("utf-8"))


@contextlib.contextmanager
def atomic_directory(path):
    """Build a directory beside ``path`` and move it into place only if the block succeeds.

    Yields the temporary directory to write into. On success the previous
    ``path`` (if any) is replaced as a whole; on failure it is left untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent))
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
