"""Lazy package exports: a package lists its public names and loads each module on first use.

This keeps ``import lincoulomb`` (and the start of every command) free of
python-control, matplotlib, SymPy, OSQP and CasADi until they are needed.
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(package: str, namespace: dict[str, Any], exports: dict[str, str]) -> None:
    """Install module-level ``__getattr__`` and ``__dir__`` for ``exports`` (name -> submodule).

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    namespace : dict
        The package's ``globals()``; loaded names are cached there.
    exports : dict
        Public name -> module path relative to the package (``"formation"``,
        ``"tether.check"``).
    """

    def __getattr__(name: str) -> Any:
        try:
            module = exports[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(exports))

    namespace["__getattr__"] = __getattr__
    namespace["__dir__"] = __dir__
    namespace.setdefault("__all__", list(exports))
