"""Shared figure plumbing of the plots package (Agg backend, title, save, close)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def finish(fig, path: Path, title: str) -> Path:
    """Title, tight layout, write the PNG and free the figure."""
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def stacked_axes(n: int, height_each: float):
    """``n`` axes above each other sharing x (one per mount)."""
    fig, axes = plt.subplots(n, 1, figsize=(8, height_each * n), sharex=True, squeeze=False)
    return fig, axes[:, 0]
