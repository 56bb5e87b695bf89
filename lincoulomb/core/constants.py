"""Physical constants used throughout lincoulomb (SI units)."""

__all__ = ["COULOMB_CONSTANT", "MU_EARTH", "J2_EARTH", "R_EARTH"]

#: Coulomb's constant k_c [N m^2 / C^2], the value of Natarajan & Schaub (2006), Sec. II.
COULOMB_CONSTANT = 8.99e9

#: Earth's gravitational parameter mu [m^3 / s^2] (EGM96 / WGS-84).
MU_EARTH = 3.986004418e14

#: Earth's second zonal harmonic J2 (EGM96) and equatorial radius [m] (WGS-84).
J2_EARTH = 1.08262668e-3
R_EARTH = 6378137.0
