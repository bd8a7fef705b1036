"""Fig. 4 of the paper: force transmissibility through mount 2, modal coupling vs full model."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_fig4(freq_hz, modal, full, path, residual=None, mount: str = "mount2") -> Path:
    """Write the Fig. 4 comparison as a PNG.

    Parameters
    ----------
    freq_hz : ndarray, shape (S,)
        Frequencies [Hz].
    modal : ndarray, shape (S,)
        |F_mount| / |F| from modal coupling (Eq. 11, 24 structure modes) [-].
    full : ndarray, shape (S,)
        The same from the full FE model [-].
    path : str or Path
        Output PNG.
    residual : ndarray, shape (S,), optional
        Modal coupling with the residual-flexibility correction [-].
    mount : str
        Name in the title.

    Returns
    -------
    Path
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=120)
    ax.semilogy(freq_hz, full, "k-", lw=1.6, label="full FE model (reference)")
    ax.semilogy(freq_hz, modal, "C3--", lw=1.2, label="modal coupling, 24 modes")
    if residual is not None:
        ax.semilogy(freq_hz, residual, "C0:", lw=1.4, label="modal coupling + residual flexibility")
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel(f"force transmissibility {mount} [-]")
    ax.set_title(f"Force transmissibility through {mount}, vertical force at the E/T CG (paper Fig. 4)")
    ax.title.set_fontsize(9)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_xlim(float(np.min(freq_hz)), float(np.max(freq_hz)))
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
