"""Quasi-static constraints of the mount design (paper §IV): rubber strains and mount deflections.

Each load case is a static load on the E/T at its CG, the engine resting on its
mounts over rigid ground (the usual quasi-static mount check; the foundation's
own static flexibility is not a mount deflection). The constraints are written
g ≤ 0 in normalised form, g = value / limit − 1, so one weight scale serves all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assembly import engine_mount_stiffness
from ..kinematics import transformation_matrix
from ..model import MountSystem
from ..rubber import disc_strains

G = 9.80665  # standard gravity [m/s^2]


@dataclass(frozen=True)
class LoadCase:
    """A quasi-static load on the E/T.

    Attributes
    ----------
    name : str
    accel_g : ndarray, shape (3,)
        Acceleration field in units of g acting on the E/T mass ((0, 0, −1) is gravity).
    moment : ndarray, shape (3,)
        Extra moment about the CG [N m] (e.g. the driveline torque reaction).
    check_strain : bool
        Whether the rubber strain limits apply in this case.
    check_deflection : bool
        Whether the deflection limit applies in this case.
    """

    name: str
    accel_g: np.ndarray
    moment: np.ndarray
    check_strain: bool = True
    check_deflection: bool = True

    def load(self, mass: float) -> np.ndarray:
        """Generalised force (F, M) on the CG [N, N m], shape (6,)."""
        return np.concatenate([mass * G * np.asarray(self.accel_g, float), np.asarray(self.moment, float)])


@dataclass(frozen=True)
class Limits:
    """Paper §IV: compression strain ≤ 20 %, shear strain ≤ 30 %, deflection ≤ 17 mm."""

    compression_strain: float = 0.20
    shear_strain: float = 0.30
    deflection: float = 0.017


def static_mount_deflections(system: MountSystem, load6: np.ndarray) -> np.ndarray:
    """Mount deflections x_m − x_mc [m] under static loads on rigid ground.

    Solves Σ K_e,i x_e = F (Eq. 4 with ẍ = 0 and x_mc = 0), then Eq. (1).

    Parameters
    ----------
    load6 : ndarray, shape (6,) or (n_cases, 6)
        Generalised loads (F, M) on the CG [N, N m].

    Returns
    -------
    ndarray, shape (n_mounts, 3) or (n_cases, n_mounts, 3)
    """
    k = np.array([m.stiffness_matrix() for m in system.mounts])
    r = np.array([m.offset for m in system.mounts])
    loads = np.atleast_2d(load6)
    x = np.linalg.solve(engine_mount_stiffness(k, r).sum(axis=0), loads.T).T  # (n_cases, 6)
    d = x[:, None, :3] + np.einsum("mij,cj->cmi", transformation_matrix(r), x[:, 3:])
    return d[0] if np.ndim(load6) == 1 else d


def constraint_values(system: MountSystem, design: dict, load_cases, limits: Limits) -> dict:
    """Normalised constraints g (≤ 0 is feasible) and the raw values behind them.

    Parameters
    ----------
    design : dict
        Mount name → (shape_factor, diameter) for the strain checks.

    Returns
    -------
    dict
        ``{"<case>/<mount>/<kind>": (g, value)}`` with kind ``compression_strain``,
        ``shear_strain`` or ``deflection_m``.
    """
    out = {}
    defl = static_mount_deflections(system, np.array([lc.load(system.engine.mass) for lc in load_cases]))
    size = np.linalg.norm(defl, axis=2)  # (n_cases, n_mounts)
    for c, lc in enumerate(load_cases):
        for i, m in enumerate(system.mounts):
            if lc.check_deflection:
                v = float(size[c, i])
                out[f"{lc.name}/{m.name}/deflection_m"] = (v / limits.deflection - 1.0, v)
            if lc.check_strain and m.name in design:
                s, dia = design[m.name]
                eps, gam = disc_strains(m.rotation.T @ defl[c, i], s, dia)
                out[f"{lc.name}/{m.name}/compression_strain"] = (float(eps) / limits.compression_strain - 1.0, float(eps))
                out[f"{lc.name}/{m.name}/shear_strain"] = (float(gam) / limits.shear_strain - 1.0, float(gam))
    return out


def exterior_penalty(g: dict, weights: dict) -> float:
    """Σ W_i (|g_i| + g_i) of Eq. (15): zero inside the feasible set, 2 W_i g_i outside.

    ``weights`` maps a constraint kind (``compression_strain``, ``shear_strain``,
    ``deflection_m``) to W [m, the objective's unit, per unit normalised violation].
    """
    total = 0.0
    for key, (gi, _) in g.items():
        total += weights[key.rsplit("/", 1)[1]] * (abs(gi) + gi)
    return total
