r"""Sphere capacitance and mutual elastance: charges from voltages and back, and the multi-sphere forces.

A set of n conducting spheres (centres :math:`c_i`, radii :math:`R_i`) far enough apart that each
sphere's charge stays uniform (the multi-sphere method, MSM, of Stevenson & Schaub, as Basilisk's
``msmForceTorque`` implements it) has potentials linear in the charges:

.. math:: V = S\,q, \qquad S_{ii} = \frac{k_c}{R_i}, \qquad S_{ij} = \frac{k_c}{\lVert c_i - c_j\rVert}

S is the elastance matrix (the inverse of the capacitance matrix).  An isolated sphere has
:math:`q = V R / k_c`; two spheres of radii :math:`R_1, R_2` at distance :math:`r` have

.. math:: q = \frac{1}{k_c\,(1/(R_1 R_2) - 1/r^2)}
    \begin{pmatrix} V_1/R_2 - V_2/r \\ V_2/R_1 - V_1/r \end{pmatrix}.

All spheres of one spacecraft are one conductor: they share the craft's potential, and the craft's
charge is the sum of its spheres' charges.  The force on a sphere is the Coulomb force of the
spheres of the *other* craft (those of its own craft hold it to its body, not move it):

.. math:: F_i = k_c\, q_i \sum_{j \notin \mathrm{craft}(i)} q_j \frac{c_i - c_j}{\lVert c_i - c_j\rVert^3}

Pure NumPy functions (no CasADi, no Basilisk); SI units: metres, volts, coulombs, newtons.
"""

import numpy as np

from ..core.constants import COULOMB_CONSTANT
from ..core.errors import ParameterError

__all__ = [
    "K_C", "elastance_matrix", "charges_from_voltages", "voltages_from_charges",
    "craft_charges_from_voltages", "craft_elastance", "msm_forces", "two_sphere_voltages",
    "two_sphere_charges",
]

#: Coulomb's constant [N m^2 / C^2], the value lincoulomb uses everywhere (Natarajan & Schaub 2006).
K_C = COULOMB_CONSTANT


def _spheres(centres, radii):
    centres = np.asarray(centres, dtype=float)
    radii = np.asarray(radii, dtype=float)
    if centres.ndim != 2 or centres.shape[1] != 3:
        raise ParameterError("centres", f"must be an (n, 3) array, got shape {centres.shape}")
    if radii.ndim != 1 or radii.shape[0] != centres.shape[0]:
        raise ParameterError("radii", f"must have one radius per centre ({centres.shape[0]}), got shape {radii.shape}")
    if centres.shape[0] == 0:
        raise ParameterError("centres", "needs at least one sphere")
    if not np.all(np.isfinite(centres)):
        raise ParameterError("centres", "must be finite")
    if not np.all(np.isfinite(radii)) or np.any(radii <= 0):
        raise ParameterError("radii", f"must be positive and finite, got {radii.tolist()}")
    return centres, radii


def _distances(centres):
    diff = centres[:, None, :] - centres[None, :, :]
    return diff, np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))


def elastance_matrix(centres, radii, coulomb_constant=K_C):
    r"""Elastance matrix S [V/C] of spheres, V = S q (module docstring).

    Parameters
    ----------
    centres : array_like, shape (n, 3)
        Sphere centres [m] in one frame.
    radii : array_like, shape (n,)
        Sphere radii [m].
    coulomb_constant : float
        k_c [N m^2/C^2].

    Raises
    ------
    ParameterError
        On a malformed array, a non-positive radius, or two spheres that touch or overlap
        (:math:`\lVert c_i - c_j\rVert \le R_i + R_j`): the model needs separate conductors.

    >>> S = elastance_matrix([[0, 0, 0], [25, 0, 0]], [1, 1], coulomb_constant=1.0)
    >>> S.tolist()
    [[1.0, 0.04], [0.04, 1.0]]
    """
    centres, radii = _spheres(centres, radii)
    _, dist = _distances(centres)
    n = len(radii)
    touching = dist <= radii[:, None] + radii[None, :]
    np.fill_diagonal(touching, False)
    if np.any(touching):
        i, j = (int(k) for k in np.argwhere(touching)[0])
        raise ParameterError("radii", f"spheres {i} and {j} touch or overlap (centres {dist[i, j]:.6g} m apart, "
                                      f"radii {radii[i]:.6g} m and {radii[j]:.6g} m)")
    with np.errstate(divide="ignore"):
        S = 1.0 / dist
    S[np.arange(n), np.arange(n)] = 1.0 / radii
    return coulomb_constant * S


def charges_from_voltages(centres, radii, voltages, coulomb_constant=K_C):
    """Sphere charges q = S⁻¹ V [C] for sphere potentials ``voltages`` [V] (one per sphere)."""
    S = elastance_matrix(centres, radii, coulomb_constant)
    voltages = np.asarray(voltages, dtype=float)
    if voltages.shape != (S.shape[0],):
        raise ParameterError("voltages", f"must have one value per sphere ({S.shape[0]}), got shape {voltages.shape}")
    return np.linalg.solve(S, voltages)


def voltages_from_charges(centres, radii, charges, coulomb_constant=K_C):
    """Sphere potentials V = S q [V] for sphere charges ``charges`` [C] (one per sphere)."""
    S = elastance_matrix(centres, radii, coulomb_constant)
    charges = np.asarray(charges, dtype=float)
    if charges.shape != (S.shape[0],):
        raise ParameterError("charges", f"must have one value per sphere ({S.shape[0]}), got shape {charges.shape}")
    return S @ charges


def _craft_layout(craft_spheres):
    centres, radii, owner = [], [], []
    for k, spheres in enumerate(craft_spheres):
        try:
            c, r = spheres
        except (TypeError, ValueError):
            raise ParameterError("craft_spheres", f"craft {k}: must be a pair (centres, radii)") from None
        c = np.atleast_2d(np.asarray(c, dtype=float))
        r = np.atleast_1d(np.asarray(r, dtype=float))
        if c.shape != (len(r), 3):
            raise ParameterError("craft_spheres", f"craft {k}: centres must be ({len(r)}, 3), got shape {c.shape}")
        centres.append(c)
        radii.append(r)
        owner.extend([k] * len(r))
    if not centres:
        raise ParameterError("craft_spheres", "needs at least one craft")
    return np.vstack(centres), np.concatenate(radii), np.asarray(owner)


def _incidence(owner, n_craft):
    B = np.zeros((len(owner), n_craft))
    B[np.arange(len(owner)), owner] = 1.0
    return B


def craft_elastance(craft_spheres, coulomb_constant=K_C):
    r"""The craft-level elastance :math:`S_c = (B^T S^{-1} B)^{-1}` [V/C]: craft potentials from craft charges.

    B (spheres x craft) marks which craft a sphere belongs to; :math:`C_c = B^T S^{-1} B` is the
    capacitance matrix of the craft (total charges Q = C_c V for craft potentials V).  For one
    sphere per craft S_c = S.
    """
    centres, radii, owner = _craft_layout(craft_spheres)
    S = elastance_matrix(centres, radii, coulomb_constant)
    B = _incidence(owner, owner.max() + 1)
    return np.linalg.inv(B.T @ np.linalg.solve(S, B))



def _sphere_charges(craft_spheres, voltages, coulomb_constant):
    """(centres, owner craft of each sphere, craft count, sphere charges) with each craft at its potential."""
    centres, radii, owner = _craft_layout(craft_spheres)
    n_craft = int(owner.max()) + 1
    voltages = np.asarray(voltages, dtype=float)
    if voltages.shape != (n_craft,):
        raise ParameterError("voltages", f"must have one value per craft ({n_craft}), got shape {voltages.shape}")
    return centres, owner, n_craft, charges_from_voltages(centres, radii, voltages[owner], coulomb_constant)

def craft_charges_from_voltages(craft_spheres, voltages, coulomb_constant=K_C):
    """Charges of craft held at potentials ``voltages`` [V], each a conductor made of spheres.

    Parameters
    ----------
    craft_spheres : sequence of (centres, radii)
        Per craft its sphere centres (m_i, 3) [m] in a common frame and radii (m_i,) [m].
    voltages : array_like, shape (n_craft,)
        Craft potentials [V]; every sphere of a craft has its craft's potential.

    Returns
    -------
    total : ndarray, shape (n_craft,)
        Total charge of each craft [C].
    per_sphere : list of ndarray
        Charge of each sphere of each craft [C].
    """
    centres, owner, n_craft, q = _sphere_charges(craft_spheres, voltages, coulomb_constant)
    per_sphere = [q[owner == k] for k in range(n_craft)]
    return np.array([s.sum() for s in per_sphere]), per_sphere


def msm_forces(craft_spheres, voltages, coulomb_constant=K_C, origins=None):
    """Multi-sphere forces and torques on each craft, as Basilisk's ``msmForceTorque`` computes them.

    The charges of all spheres of all craft come from one elastance matrix with each craft's spheres at
    its potential; each sphere feels the Coulomb force of the spheres of the other craft.

    Parameters
    ----------
    craft_spheres : sequence of (centres, radii)
        Per craft its sphere centres (m_i, 3) [m] in a common (inertial) frame and radii [m].
    voltages : array_like, shape (n_craft,)
        Craft potentials [V].
    origins : array_like, shape (n_craft, 3), optional
        The point of each craft the torque is taken about [m], in the same frame (each craft's body
        origin, as Basilisk's torque about the body frame origin B).  Default: the frame origin.

    Returns
    -------
    forces : ndarray, shape (n_craft, 3)
        Total electrostatic force on each craft [N], in the common frame.
    torques : ndarray, shape (n_craft, 3)
        Torque about each craft's ``origins`` point [N m], in the common frame (Basilisk reports it in
        the body frame: rotate by the craft's attitude to compare).
    """
    centres, owner, n_craft, q = _sphere_charges(craft_spheres, voltages, coulomb_constant)
    diff, dist = _distances(centres)
    other = owner[:, None] != owner[None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        weight = np.where(other, coulomb_constant * q[:, None] * q[None, :] / np.where(other, dist, 1.0) ** 3, 0.0)
    sphere_forces = np.einsum("ij,ijk->ik", weight, diff)
    if origins is None:
        origins = np.zeros((n_craft, 3))
    origins = np.asarray(origins, dtype=float)
    if origins.shape != (n_craft, 3):
        raise ParameterError("origins", f"must be ({n_craft}, 3), got shape {origins.shape}")
    arms = centres - origins[owner]
    sphere_torques = np.cross(arms, sphere_forces)
    B = _incidence(owner, n_craft)
    return B.T @ sphere_forces, B.T @ sphere_torques


def two_sphere_elastance(radius1, radius2, separation, coulomb_constant=K_C):
    """The 2x2 elastance S of two single-sphere craft (V = S q, `two_sphere_voltages`) as a NumPy array."""
    return coulomb_constant * np.array([[1.0 / radius1, 1.0 / separation], [1.0 / separation, 1.0 / radius2]])


def two_sphere_voltages(q1, q2, radius1, radius2, separation, coulomb_constant=K_C):
    r"""Potentials of two single-sphere craft [V]: :math:`V_i = k_c (q_i/R_i + q_j/L)` (works on arrays).

    With the tether's equal-magnitude charges :math:`q_1 = -q_2 = \sqrt{|Q|}` (Natarajan & Schaub 2006,
    Eqs. 21-22) this is :math:`V_{1,2} = \pm k_c \sqrt{|Q|}\,(1/R - 1/L)` for equal radii R.
    """
    return (coulomb_constant * (q1 / radius1 + q2 / separation),
            coulomb_constant * (q2 / radius2 + q1 / separation))


def two_sphere_charges(v1, v2, radius1, radius2, separation, coulomb_constant=K_C):
    """Charges [C] of two single-sphere craft at potentials v1, v2: the 2x2 inverse of `two_sphere_voltages`."""
    det = coulomb_constant * (1.0 / (radius1 * radius2) - 1.0 / separation ** 2)
    return ((v1 / radius2 - v2 / separation) / det, (v2 / radius1 - v1 / separation) / det)
