"""The design layer: one registry of design kinds, one evaluation of a design, the gate over many.

A design file becomes a design of its kind (`read_design`, `load_design`, the
registry `KINDS`), a design becomes one `Evaluation` (`evaluate`: every verdict,
with the analysis it came from), and ``check``, ``report``, notebooks and the API
read that evaluation. `run_gate` evaluates many design files for a CI.
"""

from typing import TYPE_CHECKING

from ..core.lazy import lazy_exports

if TYPE_CHECKING:     # the names as type checkers see them; at run time each loads on first use
    from .evaluation import Evaluation, evaluate
    from .gate import GateEntry, design_paths, gate_status, run_gate
    from .registry import KINDS, LoadedDesign, kind_named, kind_of, load_design, read_design
    from .twocraft import TwoCraftAnalysis

__all__ = ["KINDS", "LoadedDesign", "kind_named", "kind_of", "read_design", "load_design", "Evaluation", "evaluate",
           "GateEntry", "run_gate", "gate_status", "design_paths", "TwoCraftAnalysis"]

lazy_exports(__name__, globals(), {
    "KINDS": "registry",
    "LoadedDesign": "registry",
    "kind_named": "registry",
    "kind_of": "registry",
    "read_design": "registry",
    "load_design": "registry",
    "Evaluation": "evaluation",
    "evaluate": "evaluation",
    "GateEntry": "gate",
    "run_gate": "gate",
    "gate_status": "gate",
    "design_paths": "gate",
    "TwoCraftAnalysis": "twocraft",
})
