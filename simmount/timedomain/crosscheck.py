"""Cross-checks of a time-domain run against the frequency-domain core.

* eigenfrequencies of the linearised Exudyn model vs `modes.coupled_modes`;
* order tracking: the 2nd-order amplitude of each channel over each excitation
  period (least-squares fit of a cos 2φ + b sin 2φ + c over the period, φ the
  integrated crank angle), compared with |FRF| of Eq. (14) at the period's mean
  speed — at constant speed this is the steady-state amplitude, in a run-up the
  envelope;
* the history against the independent state-space integration (`statespace`);
* an engine's level over each engine cycle against the overall level of all its orders
  at constant speed (`engine_level_check`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import MountSystem
from ..order_response import excitation_response


def eig_rel_errors(freq_hz: np.ndarray, ref_hz: np.ndarray) -> np.ndarray:
    """|f − f_ref| / f_ref per mode, both sorted ascending."""
    a, b = np.sort(np.asarray(freq_hz)), np.sort(np.asarray(ref_hz))
    if a.shape != b.shape:
        raise ValueError(f"{a.size} eigenfrequencies against {b.size} reference ones")
    return np.abs(a - b) / b


@dataclass(frozen=True)
class OrderTrack:
    """2nd-order amplitude per excitation period.

    Attributes
    ----------
    time_s, rpm : ndarray, shape (W,)
        Window mean time [s] and mean engine speed [rpm].
    amplitude : ndarray, shape (..., W), complex
        Complex amplitude a − i b (phasor of Eq. 14's convention relative to e^{2iφ}).
    """

    time_s: np.ndarray
    rpm: np.ndarray
    amplitude: np.ndarray


def order_track(time_s, phase, rpm, y, periods_per_window: int = 1) -> OrderTrack:
    """Fit y ≈ Re(Y e^{2iφ}) + const over each window of whole excitation periods.

    Parameters
    ----------
    time_s, phase, rpm : ndarray, shape (S,)
        Sample times [s], crank angle φ [rad], speed [rpm].
    y : ndarray, shape (..., S)
        Channels.
    """
    t = np.asarray(time_s)
    th = 2.0 * np.asarray(phase)
    cyc = np.floor((th - th[0]) / (2 * np.pi * periods_per_window)).astype(int)
    starts = np.flatnonzero(np.diff(cyc, prepend=cyc[0] - 1))
    # drop the last, partial window
    starts, last = starts[:-1], starts[-1]
    cs, sn = np.cos(th[:last]), np.sin(th[:last])
    yy = np.asarray(y)[..., :last]
    red = lambda a: np.add.reduceat(a, starts, axis=-1)
    n = red(np.ones_like(cs))
    scc, sss, scs, sc, ss = red(cs * cs), red(sn * sn), red(cs * sn), red(cs), red(sn)
    g = np.stack([np.stack([scc, scs, sc], -1), np.stack([scs, sss, ss], -1), np.stack([sc, ss, n], -1)], -2)
    rhs = np.stack([red(yy * cs), red(yy * sn), red(yy)], -1)  # (..., W, 3)
    coef = np.linalg.solve(np.broadcast_to(g, rhs.shape[:-1] + (3, 3)), rhs[..., None])[..., 0]
    amp = coef[..., 0] - 1j * coef[..., 1]
    return OrderTrack(red(t[:last]) / n, red(np.asarray(rpm)[:last]) / n, amp)


def cycle_level(time_s, phase, rpm, y, cycle_rad: float) -> OrderTrack:
    """The level √(2 · mean (y − ȳ)²) of each channel over each window of one engine cycle.

    For a sum of orders whose periods divide the cycle (``cycle_rad`` = 4π for a 4-stroke's
    half orders), at steady speed this is √Σ_k |Y_k|², the overall level of the orders'
    amplitudes (`simmount.order_response.overall_response`): the cross terms average out.

    Returns
    -------
    OrderTrack
        ``amplitude`` real, shape (..., W).
    """
    t = np.asarray(time_s)
    ph = np.asarray(phase)
    cyc = np.floor((ph - ph[0]) / cycle_rad).astype(int)
    starts = np.flatnonzero(np.diff(cyc, prepend=cyc[0] - 1))
    starts, last = starts[:-1], starts[-1]
    yy = np.asarray(y)[..., :last]
    red = lambda a: np.add.reduceat(a, starts, axis=-1)
    n = red(np.ones(last))
    mean = red(yy) / n
    msq = red(yy * yy) / n - mean**2
    return OrderTrack(red(t[:last]) / n, red(np.asarray(rpm)[:last]) / n, np.sqrt(2 * np.clip(msq, 0, None)))


def engine_level_check(system, excitation, settings, profile, hist) -> dict:
    """An engine's level check at constant speed from the harmonic state: the level over each
    engine cycle, √(2 · mean |F|²), against the overall √Σ_k |F_k|² of every order's Eq. (14).

    Not in a run-up: there the lightly damped modes that any of the orders passes ring for
    seconds beside the forced response, which the per-order cuts of the order analysis
    separate (``order_median_ratio``) and a cycle level cannot.
    """
    if not (profile.is_constant and settings.start == "harmonic"):
        return {}
    orders = [ld.order for ld in excitation.order_loads()]
    cycle = 4 * np.pi if any(abs(k - round(k)) > 1e-9 for k in orders) else 2 * np.pi
    tr = cycle_level(hist.time_s, hist.phase, hist.rpm, hist.mount_force, cycle)
    env = np.sqrt(np.sum(tr.amplitude**2, axis=1))  # (nm, W)
    core = excitation_response(system, excitation, tr.rpm[:1], settings.damping).overall
    ratio = env / core.mount_force_magnitude()
    return {
        "envelope_mask": "all engine cycles (constant speed)",
        "envelope_median_ratio": float(np.median(ratio)),
        "envelope_median_ratio_per_mount": {m: float(np.median(ratio[i])) for i, m in enumerate(system.mount_names)},
        "envelope_windows": int(ratio.shape[1]),
    }


def resonance_mask(
    freq_exc_hz, modes_hz, sweep_rate_hz_s: float, zeta: float, start_hz: float | None = None
) -> np.ndarray:
    """True where the excitation is away from every coupled mode.

    A window at excitation frequency f is near mode f_n when

    * |f − f_n| < 3 √|ḟ| + 2 % f_n — √|ḟ| is the frequency scale on which a swept
      resonance is distorted (peak lag and loss), 2 % covers a slow sweep's
      half-power band (2ζ = 0.6 %) several times; or
    * the sweep passed f_n less than two decay times 1/(ζ ω_n) ago, i.e.
      0 < ±(f − f_n) < 2 |ḟ| / (ζ ω_n): the passed mode still rings (amplitude
      > e⁻² of its peak) and beats with the forced response. Only modes the sweep
      crossed count (those beyond ``start_hz`` in the sweep direction).
    """
    f = np.asarray(freq_exc_hz)[:, None]
    fn = np.asarray(modes_hz)[None, :]
    rate = float(sweep_rate_hz_s)
    band = 3.0 * np.sqrt(abs(rate)) + 0.02 * fn
    near = np.abs(f - fn) < band
    if rate != 0.0 and zeta > 0:
        ring = 2.0 * abs(rate) / (zeta * 2 * np.pi * fn)
        past = (f - fn) * np.sign(rate)
        crossed = np.ones_like(fn, dtype=bool) if start_hz is None else (fn - start_hz) * np.sign(rate) > 0
        near |= (past > 0) & (past < ring) & crossed
    return ~np.any(near, axis=1)


# A resonance is passed quasi-statically when crossing its half-power band Δf takes ≥ 30 of the
# mode's response times 1/(π Δf), i.e. η = ḟ / Δf² ≤ π/30: then the swept response follows the
# steady state (Eq. 14) through the peak.
QUASI_STATIONARY_ETA = np.pi / 30


def sweep_rates(profile, orders, modes_hz, zeta) -> list:
    """How fast each excited order sweeps through each coupled mode it crosses.

    For order k crossing mode n (f_n, ζ_n) in a profile segment of crank acceleration α:
    the half-power bandwidth Δf = 2 ζ_n f_n [Hz], the sweep rate ḟ = k |α| / 2π [Hz/s] and
    η = ḟ / Δf²; quasi-stationary when η ≤ `QUASI_STATIONARY_ETA`.

    Returns
    -------
    list of dict
        ``order``, ``mode`` (1-based, as `coupled_modes` numbers them), ``freq_hz``,
        ``half_power_bandwidth_hz``, ``sweep_rate_hz_s``, ``eta``, ``quasi_stationary``;
        the first crossing of each (order, mode), by order then mode.
    """
    f_n = np.asarray(modes_hz, float)
    z = np.broadcast_to(np.asarray(zeta, float), f_n.shape)
    segs = [sg for sg in profile.segments() if sg[0] < profile.duration_s] or profile.segments()[:1]
    out = []
    for k in orders:
        for n, (fn, zn) in enumerate(zip(f_n, z, strict=True)):
            for t0, t1, w0, a, _ in segs:
                if a == 0:
                    continue
                w1 = w0 + a * (min(t1, profile.duration_s) - t0)
                lo, hi = sorted((k * w0 / (2 * np.pi), k * w1 / (2 * np.pi)))
                if lo <= fn <= hi:
                    bw = 2.0 * zn * fn
                    rate = k * abs(a) / (2 * np.pi)
                    eta = rate / bw**2 if bw > 0 else np.inf
                    out.append({"order": float(k), "mode": n + 1, "freq_hz": float(fn),
                                "half_power_bandwidth_hz": float(bw), "sweep_rate_hz_s": float(rate),
                                "eta": float(eta), "quasi_stationary": bool(eta <= QUASI_STATIONARY_ETA)})
                    break
    return out


def rms_rel_error(y, ref, axis=-1) -> np.ndarray:
    """RMS(y − ref) / RMS(ref) along `axis`."""
    y, ref = np.asarray(y), np.asarray(ref)
    return np.sqrt(np.mean((y - ref) ** 2, axis=axis) / np.mean(ref**2, axis=axis))


def system_modal_zeta(system: MountSystem) -> float:
    return float(system.modal_damping_ratio)
