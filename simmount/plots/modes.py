"""Mode figures: each coupled mode's kinetic-energy distribution (the decoupling table)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._figure import finish, plt


def plot_energy_shares(modes, path: Path | None, title: str = ""):
    """Kinetic-energy share of each DOF (x … yaw, foundation) per mode, stacked bars.

    Parameters
    ----------
    modes : simmount.modes.Modes
    path : Path or None
        PNG to write (already claimed by the caller); None: return the figure.
    """
    from ..modes import SHARE_NAMES

    e = np.asarray(modes.energy)
    n = e.shape[0]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.32 * n + 2.0), 3.8))
    pos = np.arange(n)
    bottom = np.zeros(n)
    for j, name in enumerate(SHARE_NAMES[: e.shape[1]]):
        ax.bar(pos, 100 * e[:, j], bottom=bottom, label=name, width=0.8)
        bottom += 100 * e[:, j]
    ax.set_xticks(pos, [f"{f:.1f}" for f in modes.freq_hz], rotation=90, fontsize=7)
    ax.set_xlabel("mode frequency [Hz]")
    ax.set_ylabel("kinetic-energy share [%]")
    ax.set_ylim(0, 100)
    ax.legend(fontsize=7, ncol=7, loc="upper center", bbox_to_anchor=(0.5, -0.32))
    return finish(fig, path, title or "Kinetic-energy distribution per mode")


def plot_campbell(coupled, orders, speed_range_rpm, crossings, path: Path | None, title: str = ""):
    """Campbell (interference) diagram: each coupled natural frequency (horizontal: a linear model's
    modes do not move with speed) against engine speed, the excitation's order lines f = k rpm / 60,
    and a dot at each crossing inside the range (`simmount.peaks.Seed`s)."""
    lo, hi = speed_range_rpm
    fmax = max(orders) * hi / 60.0
    f = np.asarray(coupled.freq_hz)
    shown = np.flatnonzero(f <= 1.05 * fmax)
    fig, ax = plt.subplots(figsize=(9, 6))
    last = -np.inf
    for r in shown:
        ax.axhline(f[r], color="0.75", lw=0.8, zorder=0)
        if f[r] - last >= 0.015 * fmax:  # numbers closer than this would overprint
            last = f[r]
            ax.annotate(f"{r + 1}", xy=(1.0, f[r]), xycoords=("axes fraction", "data"), xytext=(3, 0),
                        textcoords="offset points", fontsize=6, va="center", color="0.35")
    rpm = np.array([lo, hi])
    for k in orders:
        ax.plot(rpm, k * rpm / 60.0, lw=1.4, label=f"order {k:g}")
    if crossings:
        ax.plot([c.speed_rpm for c in crossings], [c.freq_hz for c in crossings], "o", ms=4, color="tab:red",
                label=f"resonance speeds ({len(crossings)})")
    ax.set_xlim(lo, hi)
    ax.set_ylim(0, 1.05 * fmax)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("frequency [Hz]  (grey: coupled modes, numbered at the right)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return finish(fig, path, title or "Campbell diagram")
