"""Engine excitation: the 2nd-order unbalance of an in-line 4-cylinder, Eqs. (12)–(13)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Unbalance:
    """Crank-train data for Eqs. (12)–(13).

    Attributes
    ----------
    reciprocating_mass : float
        M_p, reciprocating mass per cylinder [kg].
    crank_radius : float
        R [m].
    rod_length : float
        L, connecting-rod length [m].
    moment_arm : float
        l_r of Eq. (13) [m], signed so that M_y = +l_r F_z (the mid-point of the
        cylinders lies at x = −l_r from the CG).
    """

    reciprocating_mass: float
    crank_radius: float
    rod_length: float
    moment_arm: float


def crank_speed(speed_rpm):
    """ω [rad/s] from engine speed [rpm]."""
    return np.asarray(speed_rpm, float) * (2 * np.pi / 60.0)


def excitation_frequency(speed_rpm):
    """Circular frequency of the 2nd order, Ω = 2ω [rad/s]."""
    return 2.0 * crank_speed(speed_rpm)


def second_order_force(u: Unbalance, omega):
    """Amplitude of Eq. (12), F_z = 4 M_p ω² R² / L [N] (times cos 2ωt).

    Parameters
    ----------
    omega : float or ndarray
        Crank angular speed ω [rad/s].
    """
    omega = np.asarray(omega, float)
    return 4.0 * u.reciprocating_mass * omega**2 * u.crank_radius**2 / u.rod_length


def pitch_moment(u: Unbalance, force):
    """Eq. (13): M_y = l_r F_z [N m]."""
    return u.moment_arm * np.asarray(force, float)


def engine_load_shape(u: Unbalance) -> np.ndarray:
    """Engine generalised force per newton of F_z: (0, 0, 1, 0, l_r, 0), shape (6,)."""
    return np.array([0.0, 0.0, 1.0, 0.0, u.moment_arm, 0.0])


def unbalance_force_history(u: Unbalance, omega_t, phase_t):
    """Time histories of Eqs. (12)–(13) with the integrated crank phase.

    Parameters
    ----------
    omega_t : ndarray
        Crank speed ω(t) [rad/s].
    phase_t : ndarray
        Crank angle φ(t) = ∫ ω dt [rad]; the force is cos(2φ), not cos(2ω t),
        so that a run-up stays in phase.

    Returns
    -------
    f_z, m_y : ndarray [N], [N m]
    """
    f = second_order_force(u, omega_t) * np.cos(2.0 * np.asarray(phase_t))
    return f, pitch_moment(u, f)
