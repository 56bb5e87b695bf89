"""The installed version of lincoulomb."""

from importlib.metadata import PackageNotFoundError, version

__all__ = ["__version__"]

try:
    __version__ = version("lincoulomb")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"
