"""Output directories that lincoulomb owns: checked and locked before computing, published whole.

Every output directory lincoulomb writes carries a manifest,
``lincoulomb-manifest.json``, that names the command(s) that wrote it, their
design files with SHA-256 (of the bytes the command read), the files each wrote
and the lincoulomb version. The rules that follow from it:

* **Claim before computing.** `OutputDirectory.claim` refuses (a
  `ParameterError` on ``--out``, exit 2) an empty path, a path that is a file
  or a symbolic link or lies under a symbolic-link loop, a directory that holds
  the current directory, a non-empty directory without a manifest, and a
  directory holding any file its manifest does not list (the message names the
  directory and one such file). It takes a lock beside the directory, so a
  second run writing the same place is refused (or waits, with ``wait=True``)
  and never interleaves; a lock file a killed run left is taken over and removed.
* **One owner per file.** Several commands may share a directory, each with its
  own files; a command never replaces a file another command wrote there (the
  report of one design and the figure of another command of the same name, say):
  it is refused, naming the file and the command that wrote it, before computing
  where the command's file names are known in advance (``names``), else before
  anything is replaced.
* **Publish whole.** `OutputDirectory.publish` builds the new directory beside
  the old one (files another command wrote there are carried over by hard
  link), then swaps the two with two renames, with SIGINT, SIGTERM and SIGHUP
  blocked in between; the old one is removed only after the new one is in place.
  An interrupted run leaves the previous results intact and never a half-written
  set of files; `destinations` tells which destinations a run claimed and which
  it published, so an interrupted command can say which results stand.
* **Recover.** A run killed between the two renames (SIGKILL, power loss)
  leaves the destination missing and the previous directory under a
  ``.NAME.lincoulomb-old-*`` name; the next run that claims the destination
  restores it and removes any leftover ``.NAME.lincoulomb-tmp-*`` directory.
  Only directories with those names and lincoulomb's own markers are ever
  removed, and within a destination only files its manifest lists.
* **Say where a write failed.** The operating system refusing a write (no
  space, a file too large, permission denied, a read-only file system) is an
  `OutputError` naming the path; the command line exits 4 for it.
"""

import contextlib
import errno
import fcntl
import hashlib
import json
import os
import shutil
import signal
import tempfile
from pathlib import Path

from . import interrupt
from .errors import LincoulombError, ParameterError
from .text import markdown_text, one_line
from .version import __version__

__all__ = ["MANIFEST", "OutputDirectory", "ForeignFileError", "OutputError", "destinations", "forget_destinations",
           "jsonable", "dumps", "write_owned_file", "write_bytes_atomic", "table_markdown", "table_csv",
           "design_record"]

#: The manifest's file name, inside every output directory.
MANIFEST = "lincoulomb-manifest.json"
_BUILDING = ".lincoulomb-building"
_TMP, _OLD, _LOCK = "lincoulomb-tmp-", "lincoulomb-old-", "lincoulomb-lock"
#: Errors of a path as given (exit 2), not of writing it.
_PATH_ERRORS = {errno.ELOOP: "lies under a symbolic link loop (too many levels of symbolic links)",
                errno.ENAMETOOLONG: "is too long a path (or has too long a name)",
                errno.ENOTDIR: "cannot be created: a part of it is a file, not a directory"}


class ForeignFileError(ParameterError):
    """An output directory holds something lincoulomb did not write."""


class OutputError(LincoulombError):
    """An output could not be written: the operating system refused (no space left, a file too large,
    permission denied, a read-only file system) or a stream (stdout, stderr) could not be written.

    Attributes
    ----------
    path : str
        What was being written (a file, a directory, ``stdout``).
    reason : str
        The operating system's words.
    """

    def __init__(self, path, reason):
        self.path = str(path)
        self.reason = str(reason)
        super().__init__(f"{one_line(self.path)}: {one_line(self.reason)}")


def _reason(exc):
    return exc.strerror or str(exc)


_RUN: dict[str, list[Path]] = {"claimed": [], "published": []}


def destinations():
    """(claimed, published): the output paths this process claimed and those it published (or wrote) since
    `forget_destinations`."""
    return tuple(_RUN["claimed"]), tuple(_RUN["published"])


def forget_destinations():
    """Start a new run's record of `destinations`."""
    for paths in _RUN.values():
        paths.clear()


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def design_record(design):
    """``{"file": name, "sha256": digest}`` of a design file, for a manifest.

    ``design`` is a `lincoulomb.core.designfile.DesignFile` (its bytes as read: nothing is read again) or a path.
    """
    raw = getattr(design, "raw", None)
    if raw is not None:
        return {"file": Path(design.path).name, "sha256": hashlib.sha256(raw).hexdigest()}
    path = Path(design)
    return {"file": path.name, "sha256": hashlib.sha256(path.read_bytes()).hexdigest()}


def _read_manifest(path):
    """The manifest of directory ``path`` as a dict, or None if it has none; ValueError if it is damaged."""
    file = path / MANIFEST
    if not file.is_file() or file.is_symlink():
        return None
    data = json.loads(file.read_text(encoding="utf-8"))
    outputs = data.get("outputs")
    if not isinstance(outputs, dict) or not all(
            isinstance(e, dict) and isinstance(e.get("files"), list) and all(isinstance(f, str) for f in e["files"])
            for e in outputs.values()):
        raise ValueError("not a lincoulomb manifest")
    return data


def _owned_files(manifest):
    return {f for entry in manifest["outputs"].values() for f in entry["files"]}


def _design_files(entry):
    designs = entry.get("designs")
    names = [d["file"] for d in designs if isinstance(d, dict) and isinstance(d.get("file"), str)] \
        if isinstance(designs, list) else []
    return ", ".join(one_line(n) for n in names)


class OutputDirectory:
    """A destination directory for one command's files.

    Parameters
    ----------
    path : path-like
        The destination (``--out``).
    command : str
        The command writing it (``"simulate"``); its entry in the manifest.
    designs : sequence of DesignFile or path-like
        Design files the outputs come from (recorded with the SHA-256 of the bytes read).
    wait : bool
        Wait for another run's lock instead of refusing.
    option : str
        What to name in error messages (``"--out"``).
    names : iterable of str, optional
        The file names the command may write, if known in advance: a destination where another command wrote
        one of them is refused before computing. `publish` refuses a name outside them unless ``complete`` is
        false (a report's figures are known only once it is made).
    complete : bool
        ``names`` are all the names the command may write.
    default : bool
        The destination is the command's default (no ``--out`` given): messages name it as such and say how to
        choose another.

    Use as a context manager: ``with OutputDirectory(out, "simulate", [design]) as d: ...; d.publish(files)``.
    Entering claims the directory (checks, lock, recovery); leaving releases the lock
    and removes anything left half-built.
    """

    def __init__(self, path, command, designs=(), wait=False, option="--out", names=None, complete=True,
                 default=False):
        text = os.fspath(path)
        self.option = "output directory" if default else option
        self._hint = "; it is the default (no --out given): choose another with --out DIR" if default else ""
        if not str(text).strip():
            raise ParameterError(option, "is empty; give a directory")
        self.path = Path(os.path.abspath(text))
        self.command = command
        self.designs = [design_record(d) for d in designs]
        self.wait = wait
        self.names = None if names is None else frozenset(names)
        self._complete = complete
        self._lock = None
        self._created = []
        self._tmp = None

    # --- claiming ---------------------------------------------------------------------------
    def __enter__(self):
        return self.claim()

    def __exit__(self, *exc):
        self.release()
        return False

    def _error(self, message, kind=ParameterError):
        return kind(self.option, f"{one_line(self.path)} {message}{self._hint}")

    def _os_error(self, exc, where=None):
        """The error to raise for an `OSError` on the destination: a bad path (exit 2) or a refused write."""
        if exc.errno in _PATH_ERRORS:
            return self._error(_PATH_ERRORS[exc.errno])
        return OutputError(exc.filename or where or self.path, _reason(exc))

    def claim(self):
        """Check the destination, lock it and recover an interrupted run's state (see the module docstring)."""
        try:
            self._claim()
        except OSError as exc:
            self.release()
            raise self._os_error(exc) from None
        except BaseException:
            self.release()
            raise
        _RUN["claimed"].append(self.path)
        return self

    def _claim(self):
        path = self.path
        try:
            os.lstat(path)
        except (FileNotFoundError, NotADirectoryError):
            pass                        # a missing part is created below, or named if it is a file
        cwd = Path.cwd().resolve()
        if path.is_symlink():
            raise self._error("is a symbolic link; give the directory it points to")
        try:
            resolved = path.resolve()
        except RuntimeError:             # a loop, on Pythons that say so this way
            raise self._error(_PATH_ERRORS[errno.ELOOP]) from None
        if resolved == cwd or resolved in cwd.parents:
            raise self._error("is (or contains) the current directory; give a directory of its own")
        self._check_contents(path, self.names)
        missing = []
        probe = path.parent
        while not probe.exists():
            missing.append(probe)
            probe = probe.parent
        if not probe.is_dir():
            raise self._error(f"cannot be created: {one_line(probe)} is not a directory")
        for folder in reversed(missing):
            folder.mkdir()
            self._created.append(folder)
        self._acquire_lock()
        self._recover()
        self._check_contents(path, self.names)      # again, now that no other run can change it

    def _check_contents(self, path, names):
        if not path.exists():
            return
        if not path.is_dir():
            raise self._error("exists and is not a directory")
        listed = sorted(p.name for p in path.iterdir())
        if not listed:
            return
        try:
            manifest = _read_manifest(path)
        except (ValueError, UnicodeDecodeError):
            raise self._error(f"has a damaged {MANIFEST}; lincoulomb will not replace it (remove it yourself or "
                              "choose another directory)", ForeignFileError) from None
        if manifest is None:
            raise self._error(f"is not empty and was not written by lincoulomb (it holds {one_line(listed[0])!r}); "
                              "choose another directory", ForeignFileError)
        owned = _owned_files(manifest) | {MANIFEST}
        for name in listed:
            entry = path / name
            if name not in owned or entry.is_symlink() or not entry.is_file():
                raise self._error(f"holds {one_line(name)!r}, which lincoulomb did not write; it will not replace "
                                  "that directory (move the file or choose another directory)", ForeignFileError)
        if names is not None:
            self._check_shared(manifest, names)

    def _check_shared(self, manifest, names):
        """Refuse to replace a file another command wrote into the destination."""
        for command, entry in sorted(manifest["outputs"].items()):
            if command == self.command:
                continue
            shared = sorted(set(entry["files"]) & set(names))
            if shared:
                source = _design_files(entry)
                raise self._error(
                    f"holds {one_line(shared[0])!r}, which `lincoulomb {one_line(command)}` wrote there"
                    f"{' from ' + source if source else ''}; `lincoulomb {self.command}` writes a file of that "
                    "name too and will not replace another command's file (give it another directory)")

    def _lock_path(self):
        return self.path.parent / f".{self.path.name}.{_LOCK}"

    def _acquire_lock(self):
        lock_path = self._lock_path()
        while True:
            handle = open(lock_path, "a+b")
            try:
                fcntl.flock(handle.fileno(), fcntl.LOCK_EX | (0 if self.wait else fcntl.LOCK_NB))
            except OSError as exc:
                handle.close()
                if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                    raise self._error("is being written by another lincoulomb run; wait for it to finish "
                                      "(or pass --wait)") from None
                raise
            # the holder before us may have removed the lock file: lock the file that is there now
            try:
                same = os.path.samestat(os.fstat(handle.fileno()), os.stat(lock_path))
            except FileNotFoundError:
                same = False
            if same:
                self._lock = handle
                return
            handle.close()

    def release(self):
        """Remove a half-built directory, empty parents this run created, and the lock."""
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None
        for folder in reversed(self._created):
            with contextlib.suppress(OSError):
                folder.rmdir()      # only if still empty: nothing was published there
        self._created = []
        if self._lock is not None:
            with contextlib.suppress(OSError):
                os.unlink(self._lock_path())
            self._lock.close()
            self._lock = None

    def _siblings(self, marker):
        prefix = f".{self.path.name}.{marker}"
        parent = self.path.parent
        if not parent.is_dir():
            return []
        return sorted((p for p in parent.iterdir() if p.name.startswith(prefix) and p.is_dir()
                       and not p.is_symlink()), key=lambda p: p.stat().st_mtime)

    def _recover(self):
        olds = [p for p in self._siblings(_OLD) if (p / MANIFEST).is_file()]
        if not self.path.exists() and olds:
            os.rename(olds.pop(), self.path)         # an interrupted swap: bring the previous results back
        for old in olds:
            if _only_files(old):
                shutil.rmtree(old)
        for tmp in self._siblings(_TMP):
            if (tmp / _BUILDING).is_file() or (tmp / MANIFEST).is_file():
                if _only_files(tmp):
                    shutil.rmtree(tmp)

    # --- publishing -------------------------------------------------------------------------
    def publish(self, files):
        """Replace this command's files in the destination by ``files`` (name -> bytes), all at once.

        Files that other commands wrote into the destination are kept; a name one of them wrote is refused
        (`ParameterError` on the option), and nothing is replaced. Returns the destination path.
        """
        if self._lock is None:
            raise RuntimeError("publish() needs a claimed OutputDirectory")
        for name in files:
            if name == MANIFEST or "/" in name or name.startswith(".") or not name:
                raise ValueError(f"bad output file name {name!r}")
            if self.names is not None and self._complete and name not in self.names:
                raise ValueError(f"{self.command} declared the files it writes, and not {name!r}")
        try:
            return self._publish(files)
        except OSError as exc:
            raise OutputError(self.path, _reason(exc)) from None

    def _publish(self, files):
        path = self.path
        manifest = _read_manifest(path) if path.exists() else None
        outputs = {} if manifest is None else dict(manifest["outputs"])
        if manifest is not None:
            self._check_shared(manifest, files)
        outputs.pop(self.command, None)
        outputs[self.command] = {"command": self.command, "lincoulomb": __version__, "designs": self.designs,
                                 "files": sorted(files)}
        self._tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.{_TMP}", dir=path.parent))
        tmp = self._tmp
        (tmp / _BUILDING).write_bytes(b"")
        for command, entry in outputs.items():
            if command != self.command:
                for name in entry["files"]:
                    _carry(path / name, tmp / name)
        mode = 0o666 & ~_umask()
        for name, data in files.items():
            _write(tmp / name, data, mode, path / name)
        text = json.dumps({"lincoulomb_manifest": 1, "outputs": dict(sorted(outputs.items()))}, indent=2,
                          sort_keys=True)
        _write(tmp / MANIFEST, (text + "\n").encode("utf-8"), mode, path / MANIFEST)
        os.unlink(tmp / _BUILDING)
        os.chmod(tmp, 0o777 & ~_umask())
        with _signals_blocked():
            interrupt.check()          # a Ctrl-C swallowed somewhere: do not replace the previous results
            old = None
            if path.exists():
                old = path.parent / f".{path.name}.{_OLD}{os.getpid()}"
                os.rename(path, old)
            os.rename(tmp, path)
            self._tmp = None
            self._created = []
            _RUN["published"].append(path)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
        return path


def _only_files(folder):
    return all(p.is_file() and not p.is_symlink() for p in folder.iterdir())


def _carry(source, target):
    try:
        os.link(source, target)
    except OSError:
        shutil.copy2(source, target)


def _write(path, data, mode, shown):
    """Write a new file ``path``; a refused write is an `OutputError` naming ``shown`` (where it is going)."""
    try:
        with open(path, "xb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(path, mode)
    except OSError as exc:
        raise OutputError(shown, _reason(exc)) from None


@contextlib.contextmanager
def _signals_blocked():
    blockable = hasattr(signal, "pthread_sigmask")
    if blockable:
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, set(interrupt.SIGNALS))
    try:
        yield
    finally:
        if blockable:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def write_owned_file(path, data, marker, option="--out"):
    """Write one output file that lincoulomb owns: ``marker`` (bytes) must appear near its start.

    An existing file is replaced (atomically) only if it carries the same marker,
    i.e. lincoulomb wrote it; anything else at ``path`` is a `ForeignFileError`. A refused
    write is an `OutputError` naming the path.
    """
    path = Path(os.path.abspath(os.fspath(path)))
    if not str(path).strip() or path.is_dir():
        raise ParameterError(option, f"{one_line(path)} is a directory; give a file name")
    try:
        os.lstat(path)
    except FileNotFoundError:
        pass
    except OSError as exc:
        if exc.errno in _PATH_ERRORS:
            raise ParameterError(option, f"{one_line(path)} {_PATH_ERRORS[exc.errno]}") from None
        raise OutputError(path, _reason(exc)) from None
    if path.is_symlink() or (path.exists() and not path.is_file()):
        raise ForeignFileError(option, f"{one_line(path)} is not a regular file; lincoulomb will not replace it")
    if path.exists():
        try:
            with open(path, "rb") as handle:
                head = handle.read(4096)
        except OSError as exc:
            raise OutputError(path, _reason(exc)) from None
        if marker not in head:
            raise ForeignFileError(option, f"{one_line(path)} exists and was not written by lincoulomb; it will not "
                                           "overwrite it (choose another file)")
    if not path.parent.is_dir():
        raise ParameterError(option, f"{one_line(path.parent)} is not a directory")
    if marker not in data[:4096]:
        raise ValueError("an owned file must carry its marker")
    try:
        write_bytes_atomic(path, data)
    except OSError as exc:
        raise OutputError(path, _reason(exc)) from None
    _RUN["published"].append(path)
    return path


def write_bytes_atomic(path, data):
    """Write ``data`` to one file ``path`` through a temporary file beside it (for single-file outputs)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def jsonable(obj):
    """Plain-Python copy of ``obj`` for JSON: numpy scalars and arrays unwrapped, inf and nan as None."""
    import math

    import numpy as np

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


def _cell(value, spec):
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "pass" if value else "FAIL"
    if isinstance(value, (int, float)) and spec != "s":
        return format(float(value), spec)
    return str(value)


def _md_cell(text):
    return markdown_text(one_line(text), line_start=False).replace("|", "\\|")


def table_markdown(rows, columns):
    """A GitHub Markdown table of ``rows`` (dicts) for ``columns`` = (key, header, format) triples; every cell
    literal (`lincoulomb.core.text.markdown_text`: a design's name makes no link, image or emphasis)."""
    lines = ["| " + " | ".join(_md_cell(header) for _, header, _ in columns) + " |",
             "|" + "|".join("---" for _ in columns) + "|"]
    for row in rows:
        lines.append("| " + " | ".join(_md_cell(_cell(row.get(key), spec)) for key, _, spec in columns) + " |")
    return "\n".join(lines) + "\n"


def table_csv(rows, columns):
    """CSV text of ``rows`` for ``columns`` (keys as the header, shortest round-trip floats, empty for None)."""
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([key for key, _, _ in columns])
    for row in rows:
        writer.writerow(["" if row.get(key) is None else (repr(float(row[key])) if isinstance(row[key], float)
                                                           else row[key]) for key, _, _ in columns])
    return buffer.getvalue()
