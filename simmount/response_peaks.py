"""Exact peaks of the forced response to an excitation (`simmount.peaks` over Eq. 14).

The channels are those ``simmount frf`` reports: each mount's transmitted force
|f| = √Σ|f_k|² [N], each response point's vertical displacement |z| [m] and acceleration
Ω²|z| [m/s²] — the overall level of every order (√Σ over the orders), or one order. The
seeds are the resonance speeds 60 f_n / k of the model's modes: the coupled modes (Eq. 11)
on the flexible foundation; on rigid ground (the paper's case-1 view) the engine's six modes
and the foundation's own modes, which its mount forces drive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .assembly import assemble
from .model import MountSystem
from .nvh import vertical_acceleration
from .order_response import order_response
from .peaks import METHOD, find_peaks, resonance_seeds
from .response import ForcedResponse, foundation_response_to_mount_forces

CHANNELS = ("mount_force_N", "response_disp_m", "response_accel_m_s2")


@dataclass(frozen=True)
class ResponsePeaks:
    """The refined peak of every channel, for one foundation, damping model and order set.

    Attributes
    ----------
    mount_force_N, response_disp_m, response_accel_m_s2 : dict
        Mount or response-point name → `simmount.peaks.Peak` (value in the channel's unit).
    foundation : str
        "flexible" or "rigid".
    damping : str
    orders : tuple of float
        The orders whose overall level the channels are (one: that order).
    n_seeds : int
        Resonance speeds added to the grid.
    """

    mount_force_N: dict
    response_disp_m: dict
    response_accel_m_s2: dict
    foundation: str
    damping: str
    orders: tuple
    n_seeds: int

    def channel(self, name: str) -> dict:
        return getattr(self, name)

    def to_json(self) -> dict:
        out = {c: {k: p.to_json() for k, p in self.channel(c).items()} for c in CHANNELS}
        out["method"] = METHOD
        out["resonance_speeds"] = self.n_seeds
        return out


def _parts(system: MountSystem, loads, speed_rpm, damping: str, rigid: bool, mats) -> list:
    """One `ForcedResponse` per load: on the flexible foundation, or the case-1 view."""
    if not rigid:
        return [order_response(system, ld, speed_rpm, damping, mats=mats) for ld in loads]
    rs = system.with_rigid_foundation()
    out = []
    for ld in loads:
        r = order_response(rs, ld, speed_rpm, damping, mats=mats)
        resp = foundation_response_to_mount_forces(system, r.mount_force, 2 * np.pi * r.freq_hz)
        out.append(ForcedResponse(r.speed_rpm, r.freq_hz, r.engine_disp, r.mount_deflection, r.mount_force, resp,
                                  r.mount_names, r.response_names))
    return out


def channel_values(parts) -> np.ndarray:
    """The channels stacked, shape (n_mounts + 2 n_resp, S): |F| per mount, |z| and |a| per point,
    each the overall √Σ over ``parts`` (one per order)."""
    f2 = sum(np.sum(np.abs(p.mount_force) ** 2, axis=1) for p in parts)
    z2 = sum(np.abs(p.response_disp[:, 2, :]) ** 2 for p in parts)
    return np.vstack([np.sqrt(f2), np.sqrt(z2), vertical_acceleration(parts)])


def seeds_for(system: MountSystem, orders, lo: float, hi: float, rigid: bool) -> tuple:
    """The resonance speeds of the modes that shape the response (see the module docstring)."""
    from .modes import coupled_modes, engine_rigid_modes, foundation_modes

    if not rigid:
        m = coupled_modes(system)
        return resonance_seeds(m.freq_hz, m.labels, orders, lo, hi, "coupled mode")
    e = engine_rigid_modes(system)
    seeds = resonance_seeds(e.freq_hz, e.labels, orders, lo, hi, "engine mode")
    if system.foundation.n_modes:
        f = foundation_modes(system)
        seeds += resonance_seeds(f.freq_hz, f.labels, orders, lo, hi, "foundation mode")
    return seeds


def response_peaks(system: MountSystem, loads, grid_rpm, damping: str = "modal", rigid: bool = False) -> ResponsePeaks:
    """Refined peaks of every channel of the response to ``loads`` (`OrderLoad`s) over the range of
    ``grid_rpm`` [rpm] (`simmount.peaks.find_peaks`).

    Parameters
    ----------
    system : MountSystem
    loads : sequence of OrderLoad
        The orders whose overall level is searched (one for a single order).
    grid_rpm : ndarray, shape (S,)
    damping : {"modal", "physical"}
    rigid : bool
        The case-1 view (engine on rigid ground, its mount forces driving the foundation).
    """
    loads = tuple(loads)
    grid = np.asarray(grid_rpm, float)
    target = system.with_rigid_foundation() if rigid else system
    mats = assemble(target, with_damping=damping == "physical")
    orders = tuple(ld.order for ld in loads)
    seeds = seeds_for(system, orders, float(grid.min()), float(grid.max()), rigid)

    def evaluate(s):
        with np.errstate(divide="ignore", invalid="ignore"):  # an undamped resonance hit exactly: inf, reported
            return channel_values(_parts(system, loads, s, damping, rigid, mats))

    peaks = find_peaks(evaluate, grid, seeds)
    nm = len(system.mounts)
    names = list(system.response_points)
    return ResponsePeaks(
        {m: peaks[i] for i, m in enumerate(system.mount_names)},
        {n: peaks[nm + j] for j, n in enumerate(names)},
        {n: peaks[nm + len(names) + j] for j, n in enumerate(names)},
        "rigid" if rigid else "flexible", damping, orders, len(seeds),
    )



@dataclass(frozen=True)
class FrfPeaks:
    """Every peak ``simmount frf`` reports.

    Attributes
    ----------
    flexible, rigid : ResponsePeaks
        The overall level on the flexible foundation and in the case-1 view, with the damping
        model asked for.
    other_damping : ResponsePeaks
        The flexible foundation with the other damping model (the comparison of
        ``frf``'s output, `damping_disagreements`).
    per_order : tuple of ResponsePeaks
        One per order (flexible foundation), when the excitation has more than one.
    """

    flexible: ResponsePeaks
    rigid: ResponsePeaks
    other_damping: ResponsePeaks
    per_order: tuple = ()


def other_model(damping: str) -> str:
    return "physical" if damping == "modal" else "modal"


def frf_peaks(system: MountSystem, excitation, grid_rpm, damping: str = "modal") -> FrfPeaks:
    """`FrfPeaks` of an excitation (``Unbalance`` or ``EngineExcitation``) over ``grid_rpm``."""
    loads = tuple(excitation.order_loads())
    flex = response_peaks(system, loads, grid_rpm, damping)
    rigid = response_peaks(system, loads, grid_rpm, damping, rigid=True) if system.foundation.n_modes else flex
    other = response_peaks(system, loads, grid_rpm, other_model(damping))
    per_order = tuple(response_peaks(system, (ld,), grid_rpm, damping) for ld in loads) if len(loads) > 1 else ()
    return FrfPeaks(flex, rigid, other, per_order)


#: Where the two damping models' peaks differ by more than this factor, both are printed.
DISAGREEMENT = 2.0


def damping_disagreements(peaks: FrfPeaks) -> list:
    """(channel, name, this peak, other model's peak, ratio) wherever the two damping models'
    flexible-foundation peaks differ by more than `DISAGREEMENT` (either way)."""
    out = []
    for ch in CHANNELS:
        for name, p in peaks.flexible.channel(ch).items():
            q = peaks.other_damping.channel(ch)[name]
            if q.value > 0 and p.value > 0:
                ratio = p.value / q.value
                if max(ratio, 1 / ratio) > DISAGREEMENT:
                    out.append((ch, name, p, q, ratio))
    return out


def steady_state_peaks(system: MountSystem, excitation, lo_rpm: float, hi_rpm: float, damping: str = "modal",
                       step_rpm: float = 10.0) -> ResponsePeaks | None:
    """The steady-state (Eq. 14) refined peaks over a run-up's speed range, to print beside its
    sweep peaks; None for a constant-speed run (no range)."""
    lo, hi = min(lo_rpm, hi_rpm), max(lo_rpm, hi_rpm)
    if hi - lo < 1e-9:
        return None
    grid = np.append(np.arange(lo, hi, step_rpm), hi)
    return response_peaks(system, tuple(excitation.order_loads()), grid, damping)
