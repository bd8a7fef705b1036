"""Resonance marks on FRF axes: a dotted line at each resonance, labelled with its mode number
and type where the labels do not overlap."""

from __future__ import annotations

import numpy as np

MIN_GAP = 0.018  # axis fraction between two labels (a rotated 6-pt label is ~0.01 wide on an 8" axis)


def short_label(label: str) -> str:
    """"engine pitch 72%" → "engine pitch"; "Front bending 98%" → "Front bending"."""
    parts = label.rsplit(" ", 1)
    return parts[0] if len(parts) == 2 and parts[1].endswith("%") else label


def mark_resonances(axes, x, numbers, labels, lo: float, hi: float, log: bool = False) -> int:
    """Dotted verticals at ``x`` (Hz or rpm) inside [lo, hi] on every axis of ``axes``, labelled
    "n: type" along the top of the first where a label keeps `MIN_GAP` from the previous one.

    Returns the number of resonances marked."""
    x = np.asarray(x, float)
    pos = (lambda v: (np.log(v) - np.log(lo)) / (np.log(hi) - np.log(lo))) if log else (
        lambda v: (v - lo) / (hi - lo))
    inside = [k for k in np.argsort(x) if lo <= x[k] <= hi]
    for ax in axes:
        for k in inside:
            ax.axvline(x[k], color="0.6", ls=":", lw=0.8, zorder=0)
    last = -1.0
    for k in inside:
        if pos(x[k]) - last < MIN_GAP:
            continue
        last = pos(x[k])
        axes[0].annotate(f"{numbers[k]}: {short_label(labels[k])}", xy=(x[k], 1.0),
                         xycoords=("data", "axes fraction"), xytext=(1, -2), textcoords="offset points",
                         rotation=90, fontsize=6, va="top", ha="left", color="0.35")
    return len(inside)
