"""Flight code: a two-craft design's controller as dependency-free C99, verified against the Python law.

`lincoulomb.flight.ccode.export_files` writes the files of ``lincoulomb export c`` (CasADi's code
generator for the law, OSQP's for the MPC); `lincoulomb.flight.build` compiles them and calls the
compiled step through ``ctypes``; `lincoulomb.flight.law.python_step` is the Python law they are
compared with, and `lincoulomb.flight.loop.flown_response` flies the compiled law on the nonlinear
plant through the shared sampled-data engine.
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:
    from .build import CompiledLaw, compile_export
    from .ccode import export_files
    from .law import FlightLaw, flight_law, python_step
    from .loop import flown_response

__all__ = ["CompiledLaw", "compile_export", "export_files", "FlightLaw", "flight_law", "python_step",
           "flown_response"]

lazy_exports(__name__, globals(), {
    "CompiledLaw": "build",
    "compile_export": "build",
    "export_files": "ccode",
    "FlightLaw": "law",
    "flight_law": "law",
    "python_step": "law",
    "flown_response": "loop",
})
