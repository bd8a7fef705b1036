"""Forced-response figures (paper Figs. 5–10 and the NVH views): transmitted forces, response
points, per-order curves and isolation, with the refined peaks and the resonance speeds marked."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._figure import finish, plt, stacked_axes
from ._marks import mark_resonances


def _xlabel(orders) -> str:
    if len(orders) == 1:
        k = orders[0]
        return f"engine speed [rpm]  (order {k:g}: f = {k:g} × rpm / 60 Hz)"
    return "engine speed [rpm]  (overall level of orders " + ", ".join(f"{k:g}" for k in orders) + ")"


def _marks(axes, resonances, speed):
    """Resonance speeds (`simmount.peaks.Seed`s) as dotted lines labelled "mode n: type"."""
    if resonances:
        mark_resonances(axes, [s.speed_rpm for s in resonances], [s.mode for s in resonances],
                        [s.label.split("(", 1)[1].split(",")[0] if "(" in s.label else s.label for s in resonances],
                        float(speed[0]), float(speed[-1]))


def _peak_dot(ax, peak, scale: float = 1.0, color="k"):
    if peak is not None and np.isfinite(peak.value):
        ax.plot([peak.speed_rpm], [scale * peak.value], "v", color=color, ms=5, zorder=5)


def plot_mount_forces(flexible, rigid, path: Path | None, title: str = "", orders=(2.0,), resonances=(),
                      peaks=None, rigid_peaks=None):
    """Transmitted force per mount vs rpm, flexible vs rigid foundation (Figs. 5–10); ``rigid`` None for
    a rigid-ground scenario (one model). Refined peaks (▼) and resonance speeds (dotted) marked.

    Parameters
    ----------
    flexible, rigid : simmount.response.ForcedResponse
    path : Path or None
        PNG to write (already claimed by the caller); None: return the figure instead.
    orders : sequence of float
        The excitation's orders (the x label says what the curves are).
    resonances : sequence of simmount.peaks.Seed
    peaks, rigid_peaks : dict, optional
        Mount name → `simmount.peaks.Peak`.
    """
    fm = flexible.mount_force_magnitude()
    rm = rigid.mount_force_magnitude() if rigid is not None else None
    fig, axes = stacked_axes(len(flexible.mount_names), 2.6)
    for i, (ax, name) in enumerate(zip(axes, flexible.mount_names)):
        if rm is None:
            ax.semilogy(flexible.speed_rpm, fm[i], label="rigid ground (the scenario's foundation)")
        else:
            ax.semilogy(flexible.speed_rpm, fm[i], label="flexible foundation (coupled, Eq. 11/14)")
            ax.semilogy(rigid.speed_rpm, rm[i], "--", label="rigid foundation")
            _peak_dot(ax, (rigid_peaks or {}).get(name), color="tab:orange")
        _peak_dot(ax, (peaks or {}).get(name))
        ax.set_ylabel(f"|F| {name} [N]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    _marks(axes, resonances, flexible.speed_rpm)
    axes[-1].set_xlabel(_xlabel(orders) + "   ▼ refined peak, dotted: resonance speeds")
    return finish(fig, path, title or "Transmitted mount forces")


def plot_response_points(flexible, rigid, accel, rigid_accel, path: Path | None, title: str = "", orders=(2.0,),
                         resonances=(), peaks=None):
    """Vertical displacement [µm] and acceleration [dB re 1e-6 m/s²] of each response point vs rpm,
    coupled and case 1 (``rigid`` None for a rigid-ground scenario).

    ``accel``, ``rigid_accel``: (n_resp, S) [m/s²] (`simmount.nvh.vertical_acceleration`).
    ``peaks``: `simmount.response_peaks.ResponsePeaks` of the flexible foundation, or None.
    """
    fz = flexible.response_vertical()
    rz = rigid.response_vertical() if rigid is not None else None
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    s = flexible.speed_rpm
    with np.errstate(divide="ignore"):
        for j, name in enumerate(flexible.response_names):
            axes[0].semilogy(s, fz[j] * 1e6, label=f"{name}, coupled" if rz is not None else name)
            axes[1].plot(s, 20 * np.log10(accel[j] / 1e-6), label=f"{name}, coupled" if rz is not None else name)
            if rz is not None:
                axes[0].semilogy(s, rz[j] * 1e6, "--", label=f"{name}, rigid-foundation forces (case 1)")
                axes[1].plot(s, 20 * np.log10(rigid_accel[j] / 1e-6), "--", label=f"{name}, case 1")
            if peaks is not None:
                _peak_dot(axes[0], peaks.response_disp_m[name], 1e6)
                p = peaks.response_accel_m_s2[name]
                axes[1].plot([p.speed_rpm], [20 * np.log10(p.value / 1e-6)], "v", color="k", ms=5, zorder=5)
    axes[0].set_ylabel("|z| [µm]")
    axes[1].set_ylabel("|a_z| [dB re 1e-6 m/s²]")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    _marks(axes, resonances, s)
    axes[-1].set_xlabel(_xlabel(orders) + "   ▼ refined peak")
    return finish(fig, path, title or "Response-point displacement and acceleration")


def plot_isolation(speed_rpm, isolation_db, mount_names, path: Path | None, title: str = "", orders=(2.0,),
                   resonances=()):
    """Per-mount isolation 20 log10(|F| of a rigidly held E/T / |F| transmitted) [dB] vs rpm."""
    fig, ax = plt.subplots(figsize=(8, 3.8))
    for i, name in enumerate(mount_names):
        ax.plot(speed_rpm, isolation_db[i], label=name)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_ylabel("isolation [dB]  (> 0: the mount isolates)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    _marks([ax], resonances, speed_rpm)
    ax.set_xlabel(_xlabel(orders))
    return finish(fig, path, title or "Per-mount isolation")


def plot_orders(orders, path: Path | None, title: str = "", resonances_by_order=None):
    """Each engine order's transmitted force per mount, with the overall level (engine scenarios).

    ``orders``: `simmount.order_response.OrderResponses` (flexible foundation).
    """
    names = orders.overall.mount_names
    fig, axes = stacked_axes(len(names), 2.6)
    s = orders.overall.speed_rpm
    ov = orders.overall.mount_force_magnitude()
    for i, (ax, name) in enumerate(zip(axes, names)):
        for ld, r in zip(orders.loads, orders.per_order):
            ax.semilogy(s, r.mount_force_magnitude()[i], lw=1.0, label=f"order {ld.order:g}")
        ax.semilogy(s, ov[i], "k", lw=1.6, label="overall √Σ")
        ax.set_ylabel(f"|F| {name} [N]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7, ncol=4, loc="upper right")
    axes[-1].set_xlabel("engine speed [rpm]  (order k at f = k × rpm / 60 Hz)")
    return finish(fig, path, title or "Transmitted force per engine order")
