"""Compile an exported controller with the system C compiler, and call it from Python (``ctypes``).

`compile_export` builds a directory written by `lincoulomb.flight.ccode.export_files` with the
flags its Makefile states (lincoulomb's files with ``-std=c99 -Wall -Wextra -Werror -pedantic``):
the ``harness`` program and a shared library. `CompiledLaw` loads that library and calls its
``<p>_step``; `run_harness` feeds states to the harness and reads its 17-digit charges back.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..core.codegen import compiler
from ..core.errors import LincoulombError
from .ccode import FLAGS, OSQP_FLAGS

__all__ = ["CompileError", "Built", "compile_export", "CompiledLaw", "run_harness", "static_size"]


class CompileError(LincoulombError):
    """The exported C did not compile (the compiler's message), or there is no compiler."""


@dataclass(frozen=True)
class Built:
    """A compiled export: its directory, prefix, harness program and shared library."""

    folder: Path
    prefix: str
    harness: Path
    library: Path
    objects: tuple


def _prefix(folder: Path) -> str:
    names = [p.name[: -len("_controller.h")] for p in folder.glob("*_controller.h")]
    if len(names) != 1:
        raise CompileError(f"{folder} holds {len(names)} controller headers, not one")
    return names[0]


def _run(command: list[str], cwd: Path) -> None:
    try:
        subprocess.run(command, cwd=cwd, check=True, capture_output=True, text=True, timeout=600)
    except subprocess.CalledProcessError as exc:
        raise CompileError(f"{' '.join(command)} failed:\n{exc.stderr.strip()}") from None


def compile_export(folder: str | os.PathLike[str], cc: str | None = None) -> Built:
    """Compile the export in ``folder`` (in place): object files, ``harness`` and ``lib<p>.so``.

    Raises
    ------
    CompileError
        Without a C compiler, or with the compiler's message when a file does not compile.
    """
    folder = Path(folder)
    cc = cc or compiler()
    if cc is None:
        raise CompileError("no C compiler (cc, gcc or $CC) on the PATH")
    prefix = _prefix(folder)
    own = {f"{prefix}_controller.c", f"{prefix}_law.c"}
    objects = []
    for source in sorted(folder.glob("*.c")):
        if source.name == "harness.c":
            continue
        flags = FLAGS if source.name in own else OSQP_FLAGS
        target = source.with_suffix(".o")
        _run([cc, *flags, "-fPIC", "-c", source.name, "-o", target.name], folder)
        objects.append(target.name)
    _run([cc, *FLAGS, "-o", "harness", "harness.c", *objects, "-lm"], folder)
    _run([cc, "-shared", "-o", f"lib{prefix}.so", *objects, "-lm"], folder)
    return Built(folder, prefix, folder / "harness", folder / f"lib{prefix}.so", tuple(objects))


class _Status(ctypes.Structure):
    _fields_ = [("commanded_C2", ctypes.c_double), ("applied_C2", ctypes.c_double), ("saturated", ctypes.c_int),
                ("qp_solved", ctypes.c_int), ("voltages_kV", ctypes.c_double * 2)]


class CompiledLaw:
    """The compiled ``<p>_step`` of a `Built` export, called through ``ctypes``.

    Every instance loads its own copy of the library, so an MPC's solver workspace starts afresh
    (as a new `lincoulomb.tether.laws.mpc.MPCPolicy` does).
    """

    def __init__(self, built: Built) -> None:
        self._scratch = tempfile.mkdtemp(prefix="lincoulomb-flight-")
        copy = Path(self._scratch) / built.library.name
        shutil.copyfile(built.library, copy)
        self._lib = ctypes.CDLL(str(copy))
        self._step = getattr(self._lib, f"{built.prefix}_step")
        self._step.restype = ctypes.c_int
        self._step.argtypes = [ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double),
                               ctypes.POINTER(_Status)]
        self._state = (ctypes.c_double * 6)()
        self._charges = (ctypes.c_double * 2)()
        self._status = _Status()

    def __del__(self) -> None:
        shutil.rmtree(getattr(self, "_scratch", ""), ignore_errors=True)

    def step(self, state: Any) -> dict[str, Any]:
        """One control step on a measured SI state: charges [μC], products [C²], return code and flags."""
        for i in range(6):
            self._state[i] = float(state[i])
        code = self._step(self._state, self._charges, ctypes.byref(self._status))
        return {"charges_uC": (self._charges[0], self._charges[1]), "commanded_C2": self._status.commanded_C2,
                "applied_C2": self._status.applied_C2, "saturated": bool(self._status.saturated),
                "qp_solved": bool(self._status.qp_solved), "code": int(code),
                "voltages_kV": (self._status.voltages_kV[0], self._status.voltages_kV[1])}

    def steps(self, states: Any) -> Any:
        """The charges (n, 2) [μC] of the rows of ``states`` (n, 6), in order."""
        import numpy as np

        return np.array([self.step(row)["charges_uC"] for row in np.atleast_2d(states)])


def run_harness(built: Built, states: Any) -> Any:
    """The harness's charges (n, 2) [μC] for the rows of ``states`` (n, 6), written with ``repr`` (exact)."""
    import numpy as np

    text = "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in np.atleast_2d(states))
    out = subprocess.run([str(built.harness)], input=text, capture_output=True, text=True, check=True, timeout=600)
    return np.array([[float(v) for v in line.split()] for line in out.stdout.splitlines()])


def static_size(built: Built) -> dict[str, int] | None:
    """``size`` of the export's objects summed: text, data and bss [bytes]; None without ``size``."""
    tool = shutil.which("size")
    if tool is None:
        return None
    out = subprocess.run([tool, *built.objects], cwd=built.folder, capture_output=True, text=True, check=True)
    total = {"text": 0, "data": 0, "bss": 0}
    for line in out.stdout.splitlines()[1:]:
        parts = line.split()
        total["text"] += int(parts[0])
        total["data"] += int(parts[1])
        total["bss"] += int(parts[2])
    return total
