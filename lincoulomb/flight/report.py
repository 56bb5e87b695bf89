"""The flight-code section of a two-craft report (``[export] c = true``): the interface, the measured equality, the sizes.

Every number comes from `lincoulomb.flight.verify.flight_check`: the design's export compiled with
the system C compiler and compared with the Python law.
"""

from __future__ import annotations

from typing import Any

from ..core.document import Section, Table
from ..core.fmt import num
from .law import STATE_NAMES, STATE_UNITS

__all__ = ["section"]


def section(check: dict[str, Any]) -> Section:
    """The flight-code section from a `flight_check` result."""
    out = Section("Flight code: the law in C99")
    out.add("The command 'lincoulomb export c DESIGN.toml --out DIR' writes this design's " + check['law'].upper() + " law as "
            f"dependency-free C99 ({check['files']} files: the controller, a harness, a Makefile and a "
            "CMakeLists.txt), one call per control step, " + check["entry_point"] + ", the measured state "
            "(" + ", ".join(f"{n} [{u}]" for n, u in zip(STATE_NAMES, STATE_UNITS)) + ") in, the craft charges "
            "[μC] out. The law and the allocation are CasADi's generated code"
            + (", the MPC's QP OSQP's embedded solver" if check["law"] == "mpc" else "") + ".")
    if not check["compiled"]:
        out.add(f"Not compiled here: {check.get('reason', 'no C compiler')}; the equality with the Python law "
                "was not measured.")
        return out
    rows = [("random measured states compared", f"{check['states']}"),
            ("largest relative difference of the charges from the Python law",
             num(check["max_rel_error_charges"], ".2g")),
            ("largest difference of the held product, relative to |Q_ref|",
             num(check["max_error_product_rel_q_ref"], ".2g"))]
    if "max_rel_error_voltages" in check:
        rows.append(("largest relative difference of the craft voltages", num(check["max_rel_error_voltages"], ".2g")))
    if "qp_steps" in check:
        rows.append(("steps that called OSQP (a bound would bind)", f"{check['qp_steps']}"))
    if "loop_max_rel_error_dL" in check:
        rows.append((f"closed-loop δL, compiled against Python, sampled every {check['loop_period_s']:g} s "
                     "(relative to max |δL|)", num(check["loop_max_rel_error_dL"], ".2g")))
    size = check.get("size_bytes")
    if size is not None:
        rows.append(("static size: code / data / bss [bytes]", f"{size['text']} / {size['data']} / {size['bss']}"))
    out.add(Table(("figure", "value"), tuple(rows)))
    return out
