"""The sampled histories of a run (`TimeHistory`), built chunk by chunk from the Exudyn
sensors (`history_from_chunk`) or from the exact solver's states (`exact_solver`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import MountSystem
from .speed_profile import SpeedProfile, force_z_history


@dataclass(frozen=True)
class TimeHistory:
    """Sampled histories of one run (vehicle axes, SI).

    Attributes
    ----------
    time_s, rpm, phase, force_z : ndarray, shape (S,)
        Time [s], engine speed [rpm], crank angle [rad], F_z of the excitation (Eq. 12 for
        the paper's model) [N].
    engine : ndarray, shape (6, S)
        x_cg [m] and θ_cg [rad] (the rotation vector of the engine's orientation, = θ of
        Eq. 5 for small motion).
    mount_force : ndarray, shape (n_mounts, 3, S)
        Force each mount transmits to the foundation, global axes [N].
    mount_force_local : ndarray, shape (n_mounts, 3, S)
        The same in the mount's principal axes p, q, r [N].
    mount_deflection_local : ndarray, shape (n_mounts, 3, S)
        x_m − x_mc along p, q, r [m]; ``mount_deflection`` the same in global axes.
    response_disp, response_acc : ndarray, shape (n_resp, 3, S)
        Response-point displacement [m] and acceleration [m/s²].
    modal : ndarray, shape (n_modes, S)
        Foundation modal coordinates q_c.
    """

    time_s: np.ndarray
    rpm: np.ndarray
    phase: np.ndarray
    force_z: np.ndarray
    engine: np.ndarray
    mount_force: np.ndarray
    mount_force_local: np.ndarray
    mount_deflection: np.ndarray
    mount_deflection_local: np.ndarray
    response_disp: np.ndarray
    response_acc: np.ndarray
    modal: np.ndarray

    @staticmethod
    def concat(parts) -> TimeHistory:
        names = TimeHistory.__dataclass_fields__.keys()
        return TimeHistory(**{k: np.concatenate([getattr(p, k) for p in parts], axis=-1) for k in names})

    @property
    def n_samples(self) -> int:
        return int(self.time_s.size)

    def mount_force_magnitude(self) -> np.ndarray:
        """|f(t)| per mount [N], shape (n_mounts, S)."""
        return np.sqrt(np.sum(self.mount_force**2, axis=1))


def history_from_chunk(system: MountSystem, model, profile: SpeedProfile, unbalance, raw: dict):
    t = raw["time_s"]
    rot = np.array([m.rotation for m in system.mounts])  # (nm, 3, 3)
    f_glob = raw["force"]  # (nm, 3, S)
    d_glob = raw["deflection"]
    f_loc = np.einsum("mia,mis->mas", rot, f_glob)  # components along p, q, r
    d_loc = np.einsum("mia,mis->mas", rot, d_glob)
    n = system.foundation.n_modes
    if n:
        # BLAS products (held to one thread by the run: see exudyn_solver.ChunkSolver._foundation_acceleration)
        q = model.t_found @ raw["z_f"]
        qtt = model.t_found @ raw["z_f_tt"]
        phi_r = np.array([system.foundation.shape_at(p) for p in system.response_points]).reshape(-1, n)
        rd = (phi_r @ q).reshape(-1, 3, t.size)
        ra = (phi_r @ qtt).reshape(-1, 3, t.size)
    else:
        q = np.zeros((0, t.size))
        rd = ra = np.zeros((len(system.response_points), 3, t.size))
    fz = force_z_history(unbalance, profile, t)
    return TimeHistory(
        t, profile.rpm(t), profile.phase(t), fz, raw["engine"], f_glob, f_loc, d_glob, d_loc, rd, ra, q
    )
