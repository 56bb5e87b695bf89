"""The measured agreement of an exported controller with the Python law: what the report's flight-code section states.

`flight_check` writes a design's export into a private temporary directory, compiles it
(`lincoulomb.flight.build.compile_export`), compares it with the Python law on random measured
states (`random_states`) and flies it in the loop on the nonlinear plant
(`lincoulomb.flight.loop.flown_response`) against `lincoulomb.tether.nonlinear.nonlinear_response`.
Without a C compiler it says so and measures nothing.
"""

from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path
from typing import Any

from .build import CompileError, CompiledLaw, compile_export, static_size
from .ccode import export_files, identifier
from .law import flight_law, mpc_policy, python_step

__all__ = ["DEFAULT_LOOP_PERIOD_S", "random_states", "flight_check"]

#: The control period the loop is flown at when the design sets none (continuous control) [s].
DEFAULT_LOOP_PERIOD_S = 60.0


def random_states(design: Any, count: int = 1000, seed: int = 21) -> Any:
    """``count`` measured SI states (count, 6), uniform: δL to ±2 m, ψ and θ to ±0.2 rad, δL̇ to
    ±0.002 L_ref Ω, ψ̇ and θ̇ to ±0.2 Ω. They span the saturated and unsaturated regions of the
    shipped bounded designs."""
    import numpy as np

    rng = np.random.default_rng(seed)
    f = design.formation
    scale = np.array([2.0, 0.2, 0.2, 2e-3 * f.separation * f.orbit_rate, 0.2 * f.orbit_rate, 0.2 * f.orbit_rate])
    return rng.uniform(-1.0, 1.0, (count, 6)) * scale


def flight_check(design: Any, sha256: str = "0" * 64, source: str = "design.toml", count: int = 1000,
                 loop: bool = True) -> dict[str, Any]:
    """Export, compile and compare a two-craft design's controller; a dict of what was measured.

    Keys: ``law``, ``entry_point``, ``files``, ``compiled`` (False with ``reason`` when there is no
    compiler or the C did not compile), ``states``, ``max_rel_error_charges`` (largest relative
    difference of the charges from the Python law's), ``max_error_product_rel_q_ref`` (of the held
    product, relative to \\|Q_ref\\|), ``qp_steps`` (MPC: steps that called OSQP), ``loop_period_s``,
    ``max_rel_error_voltages`` (with ``[actuator]``), ``loop_max_rel_error_dL`` (closed-loop δL
    against the Python law's, relative to its largest \\|δL\\|; with ``[actuator]`` the sampled actuator
    loop) and ``size_bytes`` (``size``: text, data, bss of the objects).
    """
    import numpy as np

    law = flight_law(design)
    prefix = identifier(law.name)
    files = export_files(design, sha256, source)
    out: dict[str, Any] = {"law": law.law, "entry_point": f"int {prefix}_step(const double state[6], double "
                                                          f"charges_uC[2], {prefix}_status *status)",
                           "files": len(files), "compiled": False}
    with tempfile.TemporaryDirectory(prefix="lincoulomb-flight-check-") as scratch:
        folder = Path(scratch)
        for name, data in files.items():
            (folder / name).write_bytes(data)
        try:
            built = compile_export(folder)
        except CompileError as exc:
            out["reason"] = str(exc).splitlines()[0]
            return out
        out["compiled"] = True
        states = random_states(design, count)
        policy = mpc_policy(law) if law.mpc is not None else None
        compiled = CompiledLaw(built)
        charge_err, product_err, voltage_err, solved = 0.0, 0.0, 0.0, 0
        for state in states:
            p, c = python_step(law, state, policy), compiled.step(state)
            charge_err = max(charge_err, float(np.max(np.abs(np.subtract(c["charges_uC"], p["charges_uC"]))
                                                      / np.abs(p["charges_uC"]))))
            if "voltages_kV" in p:
                voltage_err = max(voltage_err, float(np.max(np.abs(np.subtract(c["voltages_kV"], p["voltages_kV"]))
                                                            / np.abs(p["voltages_kV"]))))
            product_err = max(product_err, abs(c["applied_C2"] - p["applied_C2"]) / law.q_scale_C2)
            solved += c["qp_solved"]
        out.update(states=count, max_rel_error_charges=charge_err, max_error_product_rel_q_ref=product_err)
        if law.mpc is not None:
            out["qp_steps"] = solved
        if law.spheres is not None:
            out["max_rel_error_voltages"] = voltage_err
        if loop:
            flown_design = design
            if design.simulation.control_period is None:
                flown_design = dataclasses.replace(design, simulation=dataclasses.replace(
                    design.simulation, control_period=DEFAULT_LOOP_PERIOD_S))
            if law.spheres is not None:
                from ..actuator.closedloop import actuator_response
                from .loop import flown_actuator_response

                python = actuator_response(flown_design).signals["dL"]
                flown = flown_actuator_response(flown_design, CompiledLaw(built).step).signals["dL"]
            else:
                from ..tether.nonlinear.simulate import nonlinear_response
                from .loop import flown_response

                python = nonlinear_response(flown_design).signals["dL"]
                flown = flown_response(flown_design, CompiledLaw(built).step).signals["dL"]
            out.update(loop_period_s=float(flown_design.simulation.control_period),
                       loop_max_rel_error_dL=float(np.max(np.abs(flown - python)) / np.max(np.abs(python))))
        out["size_bytes"] = static_size(built)
    return out
