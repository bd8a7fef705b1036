"""Mount kinematics: paper Eqs. (1)–(3)."""

from __future__ import annotations

import numpy as np


def transformation_matrix(r: np.ndarray) -> np.ndarray:
    """``[T]_i`` of Eq. (2) for a mount at offset ``r = (x, y, z)`` from the CG.

    ``T = -skew(r)``, so that ``T θ = θ × r`` (small rotations)::

        [[ 0,  z, -y],
         [-z,  0,  x],
         [ y, -x,  0]]

    Parameters
    ----------
    r : ndarray, shape (..., 3)
        Mount offsets from the E/T CG [m].

    Returns
    -------
    ndarray, shape (..., 3, 3)
    """
    r = np.asarray(r, float)
    t = np.zeros(r.shape + (3,))
    t[..., 0, 1], t[..., 0, 2] = r[..., 2], -r[..., 1]
    t[..., 1, 0], t[..., 1, 2] = -r[..., 2], r[..., 0]
    t[..., 2, 0], t[..., 2, 1] = r[..., 1], -r[..., 0]
    return t


def mount_point_displacement(x_cg: np.ndarray, theta_cg: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Eq. (1) as corrected in the reading notes: ``x_m = x_cg + θ_cg × r_m = x_cg + T θ_cg``.

    Parameters
    ----------
    x_cg, theta_cg : ndarray, shape (3,) [m], [rad]; complex amplitudes allowed.
    r : ndarray, shape (3,)
        Mount offset [m].
    """
    return x_cg + transformation_matrix(r) @ theta_cg


def mount_force(k: np.ndarray, x_m: np.ndarray, x_mc: np.ndarray) -> np.ndarray:
    """Eq. (3): force the mount transmits to the foundation, ``f = K (x_m − x_mc)``.

    Parameters
    ----------
    k : ndarray, shape (3, 3)
        Mount stiffness in vehicle axes [N/m].
    x_m, x_mc : ndarray, shape (3, ...)
        Engine-side and foundation-side displacement of the mount [m].
    """
    return np.tensordot(k, x_m - x_mc, axes=1)


def relative_displacement_operator(r: np.ndarray, phi_point: np.ndarray) -> np.ndarray:
    """Row block ``B_i`` with ``x_m − x_mc = B_i {q_c; x_e}`` (Eq. 1 minus ``u_c q_c``).

    Parameters
    ----------
    r : ndarray, shape (..., 3)
        Mount offset(s) [m].
    phi_point : ndarray, shape (..., 3, n_modes)
        Foundation mode shapes at the mount's attachment point(s).

    Returns
    -------
    ndarray, shape (..., 3, n_modes + 6)
        DOF order of Eq. (11): foundation modal coordinates, then x_cg, θ_cg.
    """
    phi_point = np.asarray(phi_point, float)
    t = transformation_matrix(r)
    eye = np.broadcast_to(np.eye(3), t.shape)
    return np.concatenate([-phi_point, eye, t], axis=-1)
