"""Design-study figures: histogram and CDF, Sobol and tornado bars, grid maps."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._figure import finish, plt
from .labels import field_label, output_label, plain_axis


def plot_distribution(y, name: str, path: Path, limit: float | None = None, title: str = "") -> Path:
    """Histogram (density) and empirical CDF of one output over the samples (NaN left out), in the
    output's engineering unit (`labels.output_label`: µm for a displacement)."""
    label, scale = output_label(name)
    unit = label.rsplit("[", 1)[1].rstrip("]") if "[" in label else ""
    y = scale * np.sort(np.asarray(y, float)[np.isfinite(y)])
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    a.hist(y, bins=min(80, max(10, int(np.sqrt(y.size)))), density=True, color="tab:blue", alpha=0.75)
    a.set_xlabel(label)
    a.set_ylabel(f"probability density [1/{unit}]" if unit and unit != "-" else "probability density")
    b.step(y, np.arange(1, y.size + 1) / y.size, where="post")
    b.set_xlabel(label)
    b.set_ylabel("cumulative probability")
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
        plain_axis(ax.xaxis)
        if limit is not None:
            ax.axvline(scale * limit, color="tab:red", ls="--", lw=1.2, label=f"limit {scale * limit:.4g} {unit}")
    if limit is not None:
        b.legend(fontsize=8)
    return finish(fig, path, title or f"{label.split(' [')[0]}: distribution over {y.size} samples")


def _barh(ax, labels, values, err=None, **kw):
    pos = np.arange(len(labels))
    ax.barh(pos, values, xerr=err, **kw)
    ax.set_yticks(pos, labels, fontsize=7)
    ax.invert_yaxis()


def plot_sobol(indices: dict, output: str, path: Path, top: int = 15, title: str = "", mode_names=()) -> Path:
    """First- (S1) and total-order (ST) Sobol indices of one output with their 95 % intervals,
    the ``top`` inputs by ST. ``indices``: input → {S1, S1_conf, ST, ST_conf}."""
    items = sorted(indices.items(), key=lambda kv: -kv[1]["ST"])[:top]
    labels = [_input_name(k, mode_names) for k, _ in items]
    fig, ax = plt.subplots(figsize=(10, 0.35 * len(labels) + 1.5))
    pos = np.arange(len(labels))
    ax.barh(pos - 0.2, [v["S1"] for _, v in items], 0.4, xerr=[v["S1_conf"] for _, v in items], label="S1 (first order)")
    ax.barh(pos + 0.2, [v["ST"] for _, v in items], 0.4, xerr=[v["ST_conf"] for _, v in items], label="ST (total)")
    ax.set_yticks(pos, labels, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("Sobol index")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return finish(fig, path, title or f"Sobol indices of {output_label(output)[0].split(' [')[0]}")


def _input_name(field: str, mode_names=()) -> str:
    """An input's label without its unit (bars of indices are dimensionless)."""
    return field_label(field, mode_names)[0].rsplit(" [", 1)[0]


def plot_tornado(correlation: dict, output: str, path: Path, top: int = 15, title: str = "",
                 mode_names=()) -> Path:
    """Spearman rank correlation of one output with each input (Monte Carlo), largest first."""
    items = sorted(correlation.items(), key=lambda kv: -abs(kv[1]))[:top]
    fig, ax = plt.subplots(figsize=(10, 0.35 * len(items) + 1.5))
    vals = [v for _, v in items]
    _barh(ax, [_input_name(k, mode_names) for k, _ in items], vals,
          color=["tab:red" if v > 0 else "tab:blue" for v in vals])
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlim(-1, 1)
    ax.set_xlabel("Spearman rank correlation with the output")
    ax.grid(True, axis="x", alpha=0.3)
    return finish(fig, path, title or f"Tornado: what drives {output_label(output)[0].split(' [')[0]}")


def plot_grid(axes: list, labels: list, z: np.ndarray, zlabel: str, path: Path, title: str = "",
              mode_names=()) -> Path:
    """An output over a grid sweep: a curve for one grid input, a 2D map over the first two
    (further grid inputs at their middle value); inputs and output in engineering units."""
    zname = zlabel
    zlabel, zscale = output_label(zlabel)
    named = [field_label(a, mode_names) for a in labels]
    axes = [s * np.asarray(a, float) for a, (_, s) in zip(axes, named)]
    labels = [n for n, _ in named]
    z = zscale * np.asarray(z, float)
    while z.ndim > 2:
        z = z.take(z.shape[-1] // 2, axis=-1)
    if z.ndim == 1:
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(axes[0], z, "o-")
        ax.set_xlabel(labels[0])
        ax.set_ylabel(zlabel)
        ax.grid(True, alpha=0.3)
    else:
        fig, ax = plt.subplots(figsize=(7, 5))
        m = ax.pcolormesh(axes[1], axes[0], z, shading="nearest")
        fig.colorbar(m, ax=ax, label=zlabel)
        ax.set_xlabel(labels[1])
        ax.set_ylabel(labels[0])
    return finish(fig, path, title or f"{output_label(zname)[0].split(' [')[0]} over the grid")
