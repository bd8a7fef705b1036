"""Transfer-function figures: force transmissibility per mount and the response points'
accelerance per unit load at the E/T CG, with the coupled resonances marked."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._figure import finish, plt
from ._marks import mark_resonances


def plot_transfer(tf, i: int, coupled, path: Path | None, title: str = ""):
    """|T| of each mount [dB re 1 N/N] and, below, each response point's vertical accelerance
    [dB re 1 (m/s²)/N] for input ``i`` of ``tf`` (`simmount.transfer.TransferFunctions`)."""
    f = tf.freq_hz
    name = tf.inputs[i]
    unit = "N" if name.startswith("F") else "N m"
    n_rows = 2 if tf.response_names else 1
    fig, axes = plt.subplots(n_rows, 1, figsize=(9, 3.4 * n_rows), sharex=True, squeeze=False)
    axes = axes[:, 0]
    tot = tf.transmissibility_magnitude()
    with np.errstate(divide="ignore"):
        for m, mount in enumerate(tf.mount_names):
            axes[0].semilogx(f, 20 * np.log10(tot[m, i]), label=mount)
        axes[0].set_ylabel(f"|T| [dB re 1 N/{unit}]")
        if n_rows == 2:
            for p, point in enumerate(tf.response_names):
                acc = np.abs(tf.of_kind(tf.response[p, 2, i], "accelerance"))
                axes[1].semilogx(f, 20 * np.log10(acc), label=f"{point}, z")
            axes[1].set_ylabel(f"accelerance [dB re 1 (m/s²)/{unit}]")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="lower left")
    n = mark_resonances(axes, coupled.freq_hz, np.arange(1, coupled.freq_hz.size + 1), coupled.labels, f[0], f[-1],
                        log=True)
    axes[-1].set_xlabel(f"frequency [Hz]   (dotted: the {n} coupled modes in the band, numbered as in "
                        "`simmount modes`)")
    return finish(fig, path, title or f"Transfer functions per unit {name} at the E/T CG")
