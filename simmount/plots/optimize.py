"""Optimisation figures: response vs rpm per case, mount forces, convergence."""

from __future__ import annotations

from pathlib import Path

from ._figure import finish, plt, stacked_axes


def plot_response_cases(speed_rpm, curves: dict, path: Path, title: str = "") -> Path:
    """Passenger-compartment |z| vs rpm; ``curves`` maps a label to an array [m]."""
    fig, ax = plt.subplots(figsize=(8, 4))
    for label, z in curves.items():
        ax.plot(speed_rpm, z * 1e6, label=label, lw=1.6 if label == "initial" else 1.2)
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("|z| passenger-compartment centre [µm]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return finish(fig, path, title or "Objective of Eq. (15) vs rpm")


def plot_force_comparison(initial, optimum, path: Path, title: str = "") -> Path:
    """Transmitted force per mount vs rpm, initial vs optimal design (ForcedResponse each)."""
    fi, fo = initial.mount_force_magnitude(), optimum.mount_force_magnitude()
    n = len(initial.mount_names)
    fig, axes = stacked_axes(n, 2.4)
    for ax, name, a, b in zip(axes, initial.mount_names, fi, fo):
        ax.plot(initial.speed_rpm, a, label="initial")
        ax.plot(optimum.speed_rpm, b, label="optimum")
        ax.set_ylabel(f"|F| {name} [N]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("engine speed [rpm]")
    return finish(fig, path, title or "Transmitted mount forces, initial vs optimum")


def plot_convergence(histories: dict, path: Path, title: str = "") -> Path:
    """Best Eq. (15) value per iteration; ``histories`` maps a label to an array [m]."""
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for label, h in histories.items():
        ax.semilogy(range(1, len(h) + 1), h, label=label)
    ax.set_xlabel("iteration")
    ax.set_ylabel("Eq. (15) objective [m]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return finish(fig, path, title or "Convergence history")
