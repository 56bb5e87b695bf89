"""Validated, immutable description of the charge actuators: spheres, voltage limit, charging dynamics.

An `ActuatorParams` is what the ``[actuator]`` section of a design file becomes
(`lincoulomb.tether.designfile`).  Each craft is one conductor made of one or more spheres (radii and
body-frame offsets of their centres, as Basilisk's multi-sphere models); it holds a potential bounded
by ``max_abs_voltage_kV``; its realised charge follows the commanded one with a first-order lag of
time constant ``charging_time_constant_s`` and/or at a rate bounded by the emitter current
``max_abs_current_uA``.
"""

from dataclasses import dataclass

import numpy as np

from ..core.errors import ParameterError
from ..core.validate import finite

__all__ = ["ActuatorParams"]


def _positive(field, value):
    v = finite(field, value)
    if v <= 0:
        raise ParameterError(field, f"must be positive, got {value!r}")
    return v


@dataclass(frozen=True)
class ActuatorParams:
    """The charge actuators of a formation (SI units unless the name says otherwise).

    Parameters
    ----------
    sphere_radii_m : tuple of tuple of float
        Per craft the radii of its spheres [m] (one sphere: a 1-tuple).
    sphere_offsets_m : tuple of tuple of (x, y, z)
        Per craft the body-frame offsets of its spheres' centres from the craft's centre of mass [m],
        one per radius.  Empty (default): every craft is a single sphere at its centre of mass.
    max_abs_voltage_kV : float, optional
        Largest potential magnitude a craft can hold [kV].
    charging_time_constant_s : float, optional
        Time constant of the first-order lag of the realised charge behind the commanded one [s].
    max_abs_current_uA : float, optional
        Largest emitter current [μA]: |dq/dt| ≤ I_max for each craft.
    """

    sphere_radii_m: tuple[tuple[float, ...], ...]
    sphere_offsets_m: tuple[tuple[tuple[float, float, float], ...], ...] = ()
    max_abs_voltage_kV: float | None = None
    charging_time_constant_s: float | None = None
    max_abs_current_uA: float | None = None

    def __post_init__(self):
        radii = self.sphere_radii_m
        if isinstance(radii, (str, bytes)) or not hasattr(radii, "__len__") or len(radii) == 0:
            raise ParameterError("sphere_radii_m", f"must list the sphere radii of each craft, got {radii!r}")
        clean = []
        for k, craft in enumerate(radii):
            if isinstance(craft, (int, float)) and not isinstance(craft, bool):
                craft = (craft,)
            if isinstance(craft, (str, bytes)) or not hasattr(craft, "__len__") or len(craft) == 0:
                raise ParameterError("sphere_radii_m", f"craft {k + 1}: must be a radius or a list of radii, got {craft!r}")
            row = []
            for r in craft:
                if isinstance(r, bool):
                    raise ParameterError("sphere_radii_m", f"craft {k + 1}: must be numbers, got {r!r}")
                row.append(_positive("sphere_radii_m", r))
            clean.append(tuple(row))
        object.__setattr__(self, "sphere_radii_m", tuple(clean))
        offsets = self.sphere_offsets_m
        if offsets is None or (hasattr(offsets, "__len__") and len(offsets) == 0):
            offsets = tuple(tuple((0.0, 0.0, 0.0) for _ in craft) for craft in clean)
        if isinstance(offsets, (str, bytes)) or not hasattr(offsets, "__len__") or len(offsets) != len(clean):
            raise ParameterError("sphere_offsets_m", f"must give the offsets of each of the {len(clean)} craft, got {offsets!r}")
        clean_offsets = []
        for k, (craft, radii_k) in enumerate(zip(offsets, clean)):
            if isinstance(craft, (str, bytes)) or not hasattr(craft, "__len__") or len(craft) != len(radii_k):
                raise ParameterError("sphere_offsets_m",
                                     f"craft {k + 1}: needs one [x, y, z] offset per sphere ({len(radii_k)}), got {craft!r}")
            row = []
            for vec in craft:
                if isinstance(vec, (str, bytes)) or not hasattr(vec, "__len__") or len(vec) != 3 \
                        or any(isinstance(x, bool) for x in vec):
                    raise ParameterError("sphere_offsets_m", f"craft {k + 1}: each offset must be [x, y, z], got {vec!r}")
                row.append(tuple(finite("sphere_offsets_m", x) for x in vec))
            clean_offsets.append(tuple(row))
        object.__setattr__(self, "sphere_offsets_m", tuple(clean_offsets))
        # spheres of one craft must not overlap (the model needs separate spheres)
        from .elastance import elastance_matrix

        for k, (r, o) in enumerate(zip(clean, clean_offsets)):
            try:
                elastance_matrix(np.array(o, dtype=float), np.array(r, dtype=float))
            except ParameterError as exc:
                raise ParameterError("sphere_offsets_m", f"craft {k + 1}: {exc.message}") from None
        for name in ("max_abs_voltage_kV", "charging_time_constant_s", "max_abs_current_uA"):
            value = getattr(self, name)
            if value is not None:
                if isinstance(value, bool):
                    raise ParameterError(name, f"must be a number, got {value!r}")
                object.__setattr__(self, name, _positive(name, value))

    @property
    def n_craft(self) -> int:
        """Number of craft."""
        return len(self.sphere_radii_m)

    @property
    def single_spheres(self) -> bool:
        """True when every craft is one sphere at its centre of mass."""
        return all(len(r) == 1 for r in self.sphere_radii_m) and all(
            all(x == 0.0 for x in o[0]) for o in self.sphere_offsets_m)

    @property
    def max_abs_voltage_V(self) -> float | None:
        """The voltage limit [V], or None."""
        return None if self.max_abs_voltage_kV is None else 1e3 * self.max_abs_voltage_kV

    @property
    def max_abs_current_A(self) -> float | None:
        """The emitter current limit [A], or None."""
        return None if self.max_abs_current_uA is None else 1e-6 * self.max_abs_current_uA

    def craft_spheres(self, positions, attitudes=None):
        """Per craft (centres (m_i, 3), radii (m_i,)) for craft at ``positions`` (n_craft, 3) [m].

        ``attitudes`` (optional, n_craft rotation matrices body -> common frame) rotates the body-frame
        offsets; without it the body frames are aligned with the common frame.  The result is the
        input of `lincoulomb.actuator.elastance.craft_charges_from_voltages` and ``msm_forces``.
        """
        positions = np.asarray(positions, dtype=float)
        if positions.shape != (self.n_craft, 3):
            raise ParameterError("positions", f"must be ({self.n_craft}, 3), got shape {positions.shape}")
        out = []
        for k in range(self.n_craft):
            offsets = np.array(self.sphere_offsets_m[k], dtype=float)
            if attitudes is not None:
                offsets = offsets @ np.asarray(attitudes[k], dtype=float).T
            out.append((positions[k] + offsets, np.array(self.sphere_radii_m[k], dtype=float)))
        return out

    def craft_elastance(self, positions, attitudes=None):
        """The craft elastance (n_craft x n_craft) [V/C] at ``positions``: craft potentials = S_c @ craft charges."""
        from .elastance import craft_elastance

        return craft_elastance(self.craft_spheres(positions, attitudes))

    def voltages_for_charges(self, charges, positions, attitudes=None):
        """Craft potentials [V] that hold the craft (total) ``charges`` [C] at ``positions``."""
        return self.craft_elastance(positions, attitudes) @ np.asarray(charges, dtype=float)

    def to_dict(self):
        """JSON-ready dictionary (the keys of the ``[actuator]`` section)."""
        return {
            "sphere_radii_m": [list(r) for r in self.sphere_radii_m],
            "sphere_offsets_m": [[list(v) for v in o] for o in self.sphere_offsets_m],
            "max_abs_voltage_kV": self.max_abs_voltage_kV,
            "charging_time_constant_s": self.charging_time_constant_s,
            "max_abs_current_uA": self.max_abs_current_uA,
        }
