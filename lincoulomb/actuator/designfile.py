"""The ``[actuator]`` section of a two-craft design file: the craft's spheres and their limits.

::

    [actuator]
    sphere_radii_m = [1.0, 1.0]       # per craft a radius, or a list of radii (multi-sphere craft)
    sphere_offsets_m = [[[0, 0, 0]], [[0, 0, 0]]]   # optional: per craft one [x, y, z] per sphere
    max_abs_voltage_kV = 30.0         # optional
    charging_time_constant_s = 60.0   # optional: first-order charging lag
    max_abs_current_uA = 1.0          # optional: emitter current limit, |dq/dt| <= I_max
"""

from ..core.designfile import context
from ..core.text import show
from .params import ActuatorParams
from ..core.errors import ParameterError

__all__ = ["KEYS", "BOUNDS", "actuator_from_table"]

KEYS = ("sphere_radii_m", "sphere_offsets_m", "max_abs_voltage_kV", "charging_time_constant_s",
        "max_abs_current_uA")
#: Shortest charging time constant [s]: shorter lags are indistinguishable from none on orbital time scales
#: and make the actuator loop too stiff for its integrator (omit the key for an instantaneous actuator).
MIN_CHARGING_TIME_S = 0.01
#: Most spheres one craft may have.
MAX_SPHERES = 100

#: The documented range of every numeric key.
BOUNDS = {
    "actuator.sphere_radii_m": (1e-3, "half the closest approach of two craft's sphere centres"),
    "actuator.sphere_offsets_m": (-1e3, 1e3),
    "actuator.max_abs_voltage_kV": (1e-3, 1e4),
    "actuator.charging_time_constant_s": (0.01, 1e9),
    "actuator.max_abs_current_uA": (1e-6, 1e9),
}


def actuator_from_table(t, formation):
    """The ``[actuator]`` section as `ActuatorParams` (None when absent)."""
    if t is None:
        return None
    raw = t.raw("sphere_radii_m", required=True)
    if not isinstance(raw, list) or len(raw) != 2:
        raise t.error("sphere_radii_m", f"must list the two craft's sphere radii (a number or a list of numbers "
                                        f"per craft), got {show(raw)}")
    radii = []
    for craft in raw:
        values = craft if isinstance(craft, list) else [craft]
        if not 1 <= len(values) <= MAX_SPHERES:
            raise t.error("sphere_radii_m", f"must give each craft 1 to {MAX_SPHERES} radii, got {show(craft)}")
        radii.append(tuple(t._number("sphere_radii_m", v, minimum=1e-3, maximum=formation.separation)
                           for v in values))
    offsets = ()
    if t.has("sphere_offsets_m"):
        raw = t.raw("sphere_offsets_m")
        if not isinstance(raw, list) or len(raw) != 2:
            raise t.error("sphere_offsets_m", f"must list the two craft's sphere offsets, got {show(raw)}")
        rows = []
        for k, (craft, r) in enumerate(zip(raw, radii)):
            if not isinstance(craft, list) or len(craft) != len(r):
                raise t.error("sphere_offsets_m", f"craft {k + 1}: must give one [x, y, z] per sphere ({len(r)} "
                                                  f"in sphere_radii_m), got {show(craft)}")
            row = []
            for vec in craft:
                if not isinstance(vec, list) or len(vec) != 3:
                    raise t.error("sphere_offsets_m", f"craft {k + 1}: each offset must be [x, y, z] in metres, "
                                                      f"got {show(vec)}")
                row.append(tuple(t._number("sphere_offsets_m", x, minimum=-1e3, maximum=1e3) for x in vec))
            rows.append(tuple(row))
        offsets = tuple(rows)
    with context(t, {name: name for name in KEYS}):
        actuator = ActuatorParams(
            sphere_radii_m=tuple(radii), sphere_offsets_m=offsets,
            max_abs_voltage_kV=t.number("max_abs_voltage_kV", minimum=1e-3, maximum=1e4),
            charging_time_constant_s=t.number("charging_time_constant_s", minimum=MIN_CHARGING_TIME_S, maximum=1e9),
            max_abs_current_uA=t.number("max_abs_current_uA", minimum=1e-6, maximum=1e9),
        )
    # the spheres of the two craft must stay apart at the reference separation (craft 1 outward)
    from .elastance import elastance_matrix

    spheres = actuator.craft_spheres([[formation.separation, 0.0, 0.0], [0.0, 0.0, 0.0]])
    try:
        elastance_matrix([c for s in spheres for c in s[0]], [r for s in spheres for r in s[1]])
    except ParameterError as exc:
        key = "sphere_offsets_m" if t.has("sphere_offsets_m") else "sphere_radii_m"
        raise t.error(key, f"at the reference separation {exc.message}") from None
    return actuator
