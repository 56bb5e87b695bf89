"""CasADi Functions compiled to C (CasADi's code generator and the system C compiler), with a fallback.

`compiled` generates C for a CasADi Function (``casadi.CodeGenerator``), compiles it with ``cc``
into a shared library and loads it back (``casadi.external``). The generated code performs the
same floating-point operations in the same order as CasADi's virtual machine, and it is compiled
without floating-point contraction (``-ffp-contract=off``), so it returns the same numbers, bit
for bit (a test checks it); it only runs faster. Without a compiler, or when compiling fails, the
Function itself is returned.

The C source and the library live in a private temporary directory of the process, removed at
exit: nothing is written anywhere else, and nothing persists.
"""

import atexit
import contextlib
import hashlib
import os
import shutil
import subprocess
import tempfile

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


def compiled(function):
    """``function`` compiled to C and loaded back as a `casadi.Function`; ``function`` itself without a compiler.

    Compiled once per process and source (the library is keyed by a hash of the generated C).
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
            digest = hashlib.sha256(handle.read()).hexdigest()[:20]
        if digest in _LOADED:
            return _LOADED[digest]
        library = os.path.join(_directory(), f"{name}-{digest}.so")
        try:
            subprocess.run([cc, *FLAGS, path, "-o", library], check=True, capture_output=True, timeout=300)
            loaded = ca.external(name, library)
        except (OSError, subprocess.SubprocessError, RuntimeError):
            with contextlib.suppress(OSError):
                os.remove(library)
            return function
    _LOADED[digest] = loaded
    return loaded
