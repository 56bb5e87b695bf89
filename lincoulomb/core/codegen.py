"""CasADi Functions compiled to C (CasADi's code generator and the system C compiler), with a fallback.

`compiled` generates C for a CasADi Function (``casadi.CodeGenerator``), compiles it with ``cc``
into a shared library and loads it back (``casadi.external``). The generated code performs the
same floating-point operations in the same order as CasADi's virtual machine, and it is compiled
without floating-point contraction (``-ffp-contract=off``), so it returns the same numbers, bit
for bit (a test checks it); it only runs faster. Without a compiler, or when compiling fails, the
Function itself is returned.

The C source is generated in a private temporary directory of the process, removed at exit; the
library is kept in the persistent cache of compiled functions (`lincoulomb.core.cache`), keyed by
the generated C, the CasADi version, the compiler and its flags, so later processes load it instead
of compiling again (with the cache off, it lives in the temporary directory and goes with it).
"""

import atexit
import contextlib
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from . import cache

__all__ = ["FLAGS", "compiler", "compiled"]

#: Compiler flags: optimised, position-independent, no fused multiply-add (bit-identical to the VM).
FLAGS = ("-O2", "-fPIC", "-shared", "-ffp-contract=off")

_DIRECTORY = None
_LOADED: dict = {}


def compiler():
    """The C compiler used (``$CC``, else ``cc`` or ``gcc`` on the PATH), or None when there is none."""
    for name in (os.environ.get("CC"), "cc", "gcc"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def _directory():
    global _DIRECTORY
    if _DIRECTORY is None:
        _DIRECTORY = tempfile.mkdtemp(prefix="lincoulomb-codegen-")
        atexit.register(shutil.rmtree, _DIRECTORY, True)
    return _DIRECTORY


def _compiler_version(cc):
    try:
        return subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=30).stdout.splitlines()[0]
    except (OSError, subprocess.SubprocessError, IndexError):
        return cc


def compiled(function):
    """``function`` compiled to C and loaded back as a `casadi.Function`; ``function`` itself without a compiler.

    Compiled once per process and source, and kept across processes in the cache of compiled functions
    (`lincoulomb.core.cache`).
    """
    import casadi as ca

    cc = compiler()
    if cc is None:
        return function
    name = function.name()
    with tempfile.TemporaryDirectory(dir=_directory()) as scratch:
        generator = ca.CodeGenerator(f"{name}.c", {"with_header": False})
        generator.add(function)
        path = generator.generate(scratch + os.sep)
        with open(path, "rb") as handle:
            source = handle.read()
        entry = cache.key(hashlib.sha256(source).hexdigest(), ca.__version__, _compiler_version(cc), " ".join(FLAGS))
        if entry in _LOADED:
            return _LOADED[entry]
        kept = cache.lookup(entry)
        if kept is not None:
            try:
                loaded = ca.external(name, str(kept))
            except RuntimeError:
                cache.forget(entry)           # it does not load: rebuilt below, never trusted
            else:
                _LOADED[entry] = loaded
                return loaded
        library = os.path.join(_directory(), f"{name}-{entry}.so")
        try:
            subprocess.run([cc, *FLAGS, path, "-o", library], check=True, capture_output=True, timeout=300)
        except (OSError, subprocess.SubprocessError):
            with contextlib.suppress(OSError):
                os.remove(library)
            return function
        kept = cache.store(entry, Path(library))
        try:
            loaded = ca.external(name, str(kept if kept is not None else library))
        except RuntimeError:
            return function
    _LOADED[entry] = loaded
    return loaded
