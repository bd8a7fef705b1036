"""What ``simmount modes`` prints beyond the energy tables: the damped (complex) modes of both
damping models, the Campbell crossings and the note on negative energy shares."""

from __future__ import annotations

import numpy as np

from .report import _f

DAMPED_METHOD = ("state-space eigen-problem of M, C, K (no proportionality assumed); each damped mode paired "
                 "with the undamped mode it is mostly made of (purity: that share)")

ENERGY_NOTE = ("a DOF's share of a mode's kinetic energy is u_j (M u)_j / u^T M u: with products of inertia the "
               "rotational rows of M couple, and a share can be slightly negative (down to {min:.1f} % here) while "
               "the shares of each mode still add up to 100 %")


def damped_json(damped: dict) -> dict:
    out = {"method": DAMPED_METHOD}
    for model, d in damped.items():
        out[model] = {"natural_freq_hz": _f(d.natural_freq_hz), "damped_freq_hz": _f(d.damped_freq_hz),
                      "damping_ratio": _f(d.damping_ratio), "purity": _f(d.purity, 4), "overdamped": d.overdamped}
    return out


def damped_text(damped: dict) -> str:
    ph, mo = damped["physical"], damped["modal"]
    lines = ["Damped (complex) modes of the coupled system: state-space eigen-problem, both damping models",
             "  physical: mount dampers (rubber loss factor) + the foundation's modal damping, non-proportional;"
             " modal: Eq. 14's one zeta (proportional)",
             f"{'mode':>4} {'undamped [Hz]':>13} {'f_n phys [Hz]':>13} {'f_d phys [Hz]':>13} {'zeta phys [%]':>13} "
             f"{'purity':>6} {'zeta modal [%]':>14}"]
    lines.append("-" * len(lines[-1]))
    for r in range(ph.undamped_freq_hz.size):
        lines.append(f"{r + 1:4d} {ph.undamped_freq_hz[r]:13.3f} {ph.natural_freq_hz[r]:13.3f} "
                     f"{ph.damped_freq_hz[r]:13.3f} {100 * ph.damping_ratio[r]:13.3f} {ph.purity[r]:6.3f} "
                     f"{100 * mo.damping_ratio[r]:14.3f}")
    if ph.overdamped:
        lines.append(f"  {ph.overdamped} mode(s) over-damped under physical damping (real roots: no frequency, "
                     "zeta > 1)")
    return "\n".join(lines)


def energy_note(*modes) -> str | None:
    """The note on negative shares, or None when every share is ≥ −0.05 % (prints as 0.0)."""
    low = min(float(np.min(m.energy)) for m in modes if m.energy.size)
    return ENERGY_NOTE.format(min=100 * low) if low < -5e-4 else None


def campbell_json(res) -> dict:
    return {"orders": list(res.orders), "speed_range_rpm": list(res.speed_range_rpm),
            "crossings": [{"speed_rpm": s.speed_rpm, "mode": s.mode, "freq_hz": s.freq_hz, "order": s.order,
                           "what": s.label} for s in res.resonance_speeds()],
            "note": "a linear model: the coupled frequencies do not change with speed; order k meets mode n "
                    "at 60 f_n / k rpm"}


def campbell_text(res) -> str:
    lo, hi = res.speed_range_rpm
    seeds = res.resonance_speeds()
    orders = ", ".join(f"{k:g}" for k in res.orders)
    lines = [f"Resonance speeds (Campbell diagram), {lo:g}-{hi:g} rpm, order(s) {orders}: "
             f"{len(seeds)} crossing(s)"]
    lines += [f"  {s.speed_rpm:8.1f} rpm  {s.label}" for s in seeds]
    return "\n".join(lines)
