"""Refined peaks for a batch of systems: the batched twin of `simmount.peaks.find_peaks`.

A study's |RZ|max and peak forces start, as the optimiser's do, from the speed grid plus each
member's 2nd-order resonance speeds (`optimize.batched.speeds_with_resonances`); then, as for
``simmount frf``, the highest local maxima of each member and channel are refined by zooming
(`N_ZOOM` points per step) until the bracket is narrower than
`simmount.peaks.MIN_WIDTH_RPM` or the parabola through the three samples around the maximum
predicts less than `RTOL` (relative) to gain from a finer bracket. Each step is one
stacked Eq. (14) evaluation over the batch (`optimize.batched.modal_sum`), on the modes the batch
already has: no extra eigen-solve.

Agreement with the scalar refined peaks (`simmount.response_peaks`) is tested member by member
(tests/test_study_batched.py).
"""

from __future__ import annotations

import numpy as np

from ..kinematics import transformation_matrix
from ..optimize import batched as bt
from ..peaks import MIN_WIDTH_RPM

#: Points per bracket and zoom step (the bracket shrinks 4x per step; 9 costs less per member than
#: `simmount.peaks.N_ZOOM`'s 17 here, measured, for the same result).
N_ZOOM = 9
#: Local maxima refined per member and channel (the highest ones on the seed speeds).
TOP = 3
MAX_STEPS = 40
#: A bracket stops zooming when a finer one can gain less than this (relative, by the parabola
#: through the three samples around its maximum).
RTOL = 1e-6


def _brackets(rpm, valid, values, top: int):
    """Sorted seed speeds → (lo, hi, best value, best speed) of the ``top`` highest local maxima of
    every member and channel, each shape (B, C, top)."""
    order = np.argsort(np.where(valid, rpm, np.inf), axis=1)
    s = np.take_along_axis(rpm, order, axis=1)  # (B, S)
    ok = np.take_along_axis(valid, order, axis=1)
    v = np.take_along_axis(values, order[:, None, :], axis=2)  # (B, C, S)
    v = np.where(ok[:, None, :], v, -np.inf)
    left = np.concatenate([np.ones(v.shape[:2] + (1,), bool), v[..., 1:] >= v[..., :-1]], axis=2)
    right = np.concatenate([v[..., :-1] >= v[..., 1:], np.ones(v.shape[:2] + (1,), bool)], axis=2)
    score = np.where(left & right, v, -np.inf)
    idx = np.argsort(-score, axis=2)[..., :top]  # (B, C, top)
    n_valid = ok.sum(axis=1)[:, None, None]
    lo_i = np.maximum(idx - 1, 0)
    hi_i = np.minimum(idx + 1, n_valid - 1)
    pick = lambda a, i: np.take_along_axis(np.broadcast_to(a[:, None, :], v.shape), i, axis=2)  # noqa: E731
    best = np.take_along_axis(score, idx, axis=2)
    return pick(s, lo_i), pick(s, hi_i), best, pick(s, idx)


def refine(evaluate, rpm, valid, values, top: int = TOP) -> np.ndarray:
    """The refined maximum of every member and channel [the channel's unit], shape (B, C).

    Parameters
    ----------
    evaluate : callable(rpm (B, C, P)) -> ndarray, shape (B, C, P)
        Channel k of each member at its own speeds ``rpm[:, k]`` [rpm].
    rpm, valid : ndarray, shape (B, S)
        Seed speeds (grid and resonances) and which of them count (`speeds_with_resonances`).
    values : ndarray, shape (B, C, S)
        The channels at the seed speeds.
    """
    lo, hi, best, at = _brackets(rpm, valid, values, top)
    b, c, t = best.shape
    moving = np.ones(best.shape, bool)
    for _ in range(MAX_STEPS):
        width = hi - lo
        active = np.isfinite(best) & (width > MIN_WIDTH_RPM) & moving
        if not active.any():
            break
        frac = np.linspace(0.0, 1.0, N_ZOOM)
        x = lo[..., None] + width[..., None] * frac  # (B, C, T, Z)
        y = evaluate(x.reshape(b, c, -1)).reshape(b, c, t, N_ZOOM)
        j = np.argmax(y, axis=3)
        ymax = np.take_along_axis(y, j[..., None], axis=3)[..., 0]
        xmax = np.take_along_axis(x, j[..., None], axis=3)[..., 0]
        # the parabola through the samples around the max predicts what a finer bracket can still gain
        yl = np.take_along_axis(y, np.maximum(j - 1, 0)[..., None], axis=3)[..., 0]
        yr = np.take_along_axis(y, np.minimum(j + 1, N_ZOOM - 1)[..., None], axis=3)[..., 0]
        curv = 2 * ymax - yl - yr
        interior = (j > 0) & (j < N_ZOOM - 1) & (curv > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            gain = np.where(interior, (yr - yl) ** 2 / (8 * curv), np.inf)
        better = active & (ymax >= best)
        best = np.where(better, ymax, best)
        at = np.where(better, xmax, at)
        moving &= ~(active & (gain <= RTOL * np.abs(ymax)))  # converged: a finer bracket gains < RTOL
        step = width / (N_ZOOM - 1)
        lo = np.where(active, np.maximum(at - step, lo), lo)
        hi = np.where(active, np.minimum(at + step, hi), hi)
    return best.max(axis=2)


def refined_rz(ctx, p, omega_n, u, rpm, valid, z) -> np.ndarray:
    """|RZ|max of every member [m], shape (B,): `optimize.batched.batched_rz`'s seeds refined."""
    n = ctx.modal_mass.size
    part = (ctx.phi_response @ u[:, :n, :]) * bt.engine_load_modal(p, u)  # (B, N)

    def evaluate(x):
        x = x[:, 0]
        zr, zi = bt.modal_sum(part, omega_n, p.zeta, 2.0 * x * (2 * np.pi / 60.0))
        return (np.hypot(zr, zi) * bt.second_order_amplitude(p, x))[:, None, :]

    return refine(evaluate, rpm, valid, z[:, None, :])[:, 0]


def refined_forces(ctx, p, k_m, omega_n, u, rpm, valid, f) -> np.ndarray:
    """Peak |f| of every member and mount [N], shape (B, n_mounts): the seeds of
    `optimize.batched.batched_mount_forces` refined, each mount at its own brackets only."""
    b, nm = p.size, p.offset.shape[1]
    n = ctx.modal_mass.size
    # the modal force participations of `optimize.batched.batched_mount_forces`, kept per mount
    t = transformation_matrix(p.offset)
    bu = -(ctx.phi_mount.reshape(nm * 3, n) @ u[:, :n, :]).reshape(b, nm, 3, -1)
    bu = bu + u[:, None, n : n + 3, :] + t @ u[:, None, n + 3 :, :]
    fu = (k_m @ bu) * bt.engine_load_modal(p, u)[:, None, None, :]  # (B, nm, 3, N)

    def evaluate(x):  # x (B, nm, P): mount k at x[:, k]
        out = np.empty_like(x)
        for k in range(nm):
            fr, fi = bt.modal_sum(fu[:, k], omega_n, p.zeta, 2.0 * x[:, k] * (2 * np.pi / 60.0))  # (B, 3, P)
            out[:, k] = np.sqrt((fr * fr + fi * fi).sum(axis=1)) * bt.second_order_amplitude(p, x[:, k])
        return out

    return refine(evaluate, rpm, valid, f)


def evaluate_refined(ctx, p, forces: bool) -> dict:
    """`optimize.batched.evaluate_batch`'s outputs with ``rz_max`` (and ``peak_force``) refined, and
    ``total`` = refined |RZ|max + penalty. Composed from the batched building blocks so the modes
    are solved once (the same steps as `optimize.batched._evaluate_chunk`, plus the refinement)."""
    parts = []
    for a in range(0, p.size, bt.CHUNK):
        q = p.take(slice(a, a + bt.CHUNK))
        k_m = bt.mount_stiffness_matrices(q)
        wn, u = bt.batched_modes(ctx, q, bt.coupled_stiffness_batch(ctx, q, k_m))
        rpm, valid, z = bt.batched_rz(ctx, q, wn, u)
        rz = refined_rz(ctx, q, wn, u, rpm, valid, z)
        defl, values, g = bt.batched_constraints(ctx, q, k_m)
        pen = bt.exterior_penalty_batch(ctx, g)
        out = {"rz_max": rz, "rz_max_grid": np.where(valid, z, -np.inf).max(axis=1), "penalty": pen,
               "total": rz + pen, "g": g, "values": values, "omega": wn, "deflection": defl}
        if forces:
            f = bt.batched_mount_forces(ctx, q, k_m, wn, u, rpm)
            out["peak_force"] = refined_forces(ctx, q, k_m, wn, u, rpm, valid, f)
        parts.append(out)
    return {k: np.concatenate([q[k] for q in parts]) for k in parts[0]}
