"""Order analysis of a run's histories, and its 2nd order against Eq. (14).

The channels of a `TimeHistory` — mount forces (three components each), the
response points' vertical displacement and the engine's six DOFs — go through
`simmount.orders` once (one resampling matrix for all of them):

* order spectra of blocks of `REVS_PER_BLOCK` revolutions, whence the rpm × order
  colormaps and the cuts of `ORDERS` (the 2nd order of the unbalance and the even
  harmonics the nonlinear mounts add);
* short-time spectra in time, the rpm × frequency colormaps;
* the whole-sweep check: the 2nd-order cut of each mount's |F| = √Σ|F_k|² against the
  same cut of the exact linear transient of the same sweep (`runup_checks.reference_forces`,
  resampled by the same matrix), over every block: ``order2_*`` (`order_checks`);
* the 2nd-order cut over |F|(rpm) of Eq. (14) at the block's speed where the sweep is
  quasi-stationary, with each resonance's sweep rate against its half-power bandwidth:
  ``eq14_*``, ``sweep_rate`` (`order_checks`);
* every order of the excitation (an engine's orders, `simmount.excitation.OrderLoad`)
  cut the same way against its own frequency-domain response (`order_response.order_response`):
  ``order_median_ratio`` per order, away from the resonances of that order.

Amplitudes are peak values; dB are re `FORCE_REF_N` for forces and `DISP_REF_M` for
displacements.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import orders as od
from ..assembly import assemble
from ..order_response import order_response
from . import crosscheck as xc
from . import order_checks

ORDERS = (2, 4, 6, 8)
REVS_PER_BLOCK = 8  # order resolution 1/8; at 600 rpm a block lasts 0.8 s
SAMPLES_PER_REV = 32  # angle Nyquist order 16: the maps show up to MAP_MAX_ORDER
MAP_MAX_ORDER = 12.0
MAP_WINDOW_S = 0.25  # rpm × frequency map: 4 Hz bins
MAP_HOP_S = 0.1  # its window step: 27 rpm of the default sweep, finer than a window's own 67 rpm
FORCE_REF_N = 1.0
DISP_REF_M = 1.0e-6


@dataclass(frozen=True)
class RunOrders:
    """Order analysis of one run (SI; peak amplitudes).

    Attributes
    ----------
    orders : tuple of int
        Orders cut, e.g. (2, 4, 6, 8).
    time_s, rpm : ndarray, shape (B,)
        Block centre time [s] and speed [rpm].
    mount_cut : ndarray, shape (n_orders, n_mounts, B)
        |F| of each order per mount [N], √Σ|F_k|² over the global components; NaN
        where the order lies beyond the block's passband.
    response_cut : ndarray, shape (n_orders, n_resp, B)
        |u_z| of each order per response point [m].
    engine_cut : ndarray, shape (n_orders, 6, B)
        |x_cg| [m] and |θ_cg| [rad] per order and DOF.
    mount_eq14, response_eq14 : ndarray, shape (n_mounts, B), (n_resp, B)
        |F| [N] and |u_z| [m] of Eq. (14) at the block speeds.
    away : ndarray of bool, shape (B,)
        Blocks whose whole speed span is away from every coupled mode the sweep passes
        faster than quasi-stationary (`crosscheck.resonance_mask` at the block's first,
        centre and last speed): where Eq. (14) applies.
    mask_note : str
        Which blocks the Eq. (14) ratio uses ("away from resonances" or all).
    order_axis : ndarray, shape (O,)
        Orders of the rpm × order maps [-].
    order_valid : ndarray of bool, shape (O, B)
        Map bins inside the passband.
    mount_order_map, response_order_map : ndarray, shape (n_mounts, O, B), (n_resp, O, B)
        |F| [N] and |u_z| [m] per order bin and block.
    freq_hz : ndarray, shape (F,)
    map_time_s, map_rpm : ndarray, shape (T,)
        Window centres of the rpm × frequency maps [s], [rpm].
    mount_freq_map, response_freq_map : ndarray, shape (n_mounts, F, T), (n_resp, F, T)
        |F| [N] and |u_z| [m] per frequency bin and window.
    mount_names, response_names : tuple of str
    revs_per_block : int
    window_s : float
        Length of the rpm × frequency windows [s].
    excited_orders : tuple of float
        The excitation's orders (up to `MAP_MAX_ORDER`); (2.0,) for Eqs. 12–13.
    excited_mount_cut, excited_mount_frf : ndarray, shape (n_exc, n_mounts, B)
        |F| of each excited order from the run [N] (NaN beyond the passband) and from
        `order_response.order_response` at the block speeds [N].
    excited_response_cut, excited_response_frf : ndarray, shape (n_exc, n_resp, B)
        The same for |u_z| of the response points [m].
    excited_away : ndarray of bool, shape (n_exc, B)
        Blocks whose speed span keeps that order away from every coupled mode.
    paper : bool
        The excitation is Eqs. 12–13 (its cross-check keeps the ``order2_*`` keys only).
    reference_cut : ndarray, shape (n_exc, n_mounts, B), or None
        |F| of each excited order in the exact linear transient of the same sweep [N] (NaN
        beyond the passband); None without one (the exact solver's run, nonlinear mounts).
    sweep : tuple of dict
        Each (order, coupled mode) the sweep crosses: its half-power bandwidth, the sweep
        rate there and η = ḟ / Δf² (`crosscheck.sweep_rates`).
    """

    orders: tuple
    time_s: np.ndarray
    rpm: np.ndarray
    mount_cut: np.ndarray
    response_cut: np.ndarray
    engine_cut: np.ndarray
    mount_eq14: np.ndarray
    response_eq14: np.ndarray
    away: np.ndarray
    mask_note: str
    order_axis: np.ndarray
    order_valid: np.ndarray
    mount_order_map: np.ndarray
    response_order_map: np.ndarray
    freq_hz: np.ndarray
    map_time_s: np.ndarray
    map_rpm: np.ndarray
    mount_freq_map: np.ndarray
    response_freq_map: np.ndarray
    mount_names: tuple
    response_names: tuple
    revs_per_block: int
    window_s: float
    excited_orders: tuple = (2.0,)
    excited_mount_cut: np.ndarray = None
    excited_mount_frf: np.ndarray = None
    excited_response_cut: np.ndarray = None
    excited_response_frf: np.ndarray = None
    excited_away: np.ndarray = None
    paper: bool = True
    reference_cut: np.ndarray = None
    sweep: tuple = ()

    def cut(self, order: int) -> np.ndarray:
        """|F| of one order per mount [N], shape (n_mounts, B)."""
        return self.mount_cut[self.orders.index(order)]

    def order2_ratio(self) -> np.ndarray:
        """2nd-order cut / Eq. (14), shape (n_mounts, B)."""
        return self.cut(2) / self.mount_eq14

    def order_ratio(self, order: float) -> np.ndarray:
        """Cut of an excited order / its frequency-domain response, shape (n_mounts, B)."""
        i = self.excited_orders.index(order)
        return self.excited_mount_cut[i] / self.excited_mount_frf[i]

    def crosscheck(self, exact: bool = False) -> dict:
        """The order checks (`order_checks.run_checks`): the whole-sweep ``order2_*`` check
        against the exact transient (``exact``: the run is that transient — circular, not
        done), Eq. (14) where quasi-stationary ``eq14_*`` with ``sweep_rate``, and for an
        engine ``order_median_ratio`` per excited order and ``order_median_ratio_worst``."""
        return order_checks.run_checks(self, exact)


def analyse_run(
    system, unbalance, hist, profile, damping: str, modes_hz, start: str = "harmonic", ramp_s: float = 0.0,
    reference=None, zeta=None,
) -> RunOrders | None:
    """Order analysis of ``hist`` (a `TimeHistory`) and the Eq. (14) comparison.

    Parameters
    ----------
    system : MountSystem
    unbalance : Unbalance or EngineExcitation
        The excitation (its orders are cut and compared).
    hist : TimeHistory
    profile : SpeedProfile
        Gives the speed at block centres.
    damping : {"modal", "physical"}
        Damping model of Eq. (14)'s reference, as in the run.
    modes_hz : ndarray, shape (n,)
        Coupled natural frequencies [Hz] (resonance mask).
    start, ramp_s :
        A ramped start excludes the blocks before 3 ramp_s from the comparison.
    reference : ndarray, shape (n_mounts, 3, S), optional
        Mount forces of the exact linear transient on the same samples (the whole-sweep check).
    zeta : ndarray, shape (n,), optional
        Damping ratio of each coupled mode (default the system's modal ζ): the half-power
        bandwidths of the sweep-rate report.

    Returns
    -------
    RunOrders, or None when the run is shorter than one block of revolutions.
    """
    nm, nr = len(system.mounts), len(system.response_points)
    revs = (hist.phase[-1] - hist.phase[0]) / (2 * np.pi)
    if hist.n_samples < 8 or revs < REVS_PER_BLOCK + 1:
        return None
    blocks = [hist.mount_force.reshape(3 * nm, -1), hist.response_disp[:, 2, :], hist.engine]
    if reference is not None:  # the same resampling matrix for the reference: one product
        blocks.append(np.asarray(reference).reshape(3 * nm, -1))
    ch = np.concatenate(blocks, axis=0)
    ang = od.resample_to_angle(hist.time_s, hist.phase, ch, SAMPLES_PER_REV)
    spec = od.order_spectra(ang, profile.rpm, REVS_PER_BLOCK, max_order=MAP_MAX_ORDER)
    amp = spec.amplitude  # (channels, O, B)
    mount_map = od.magnitude(amp[: 3 * nm].reshape(nm, 3, *amp.shape[1:]), axis=1)
    resp_map = np.abs(amp[3 * nm : 3 * nm + nr])
    eng = np.abs(amp[3 * nm + nr : 3 * nm + nr + 6])
    bins = [spec.bin_of(k) for k in ORDERS]
    valid = spec.valid[bins]  # (n_orders, B)
    nan = lambda a: np.where(valid[:, None, :], a, np.nan)
    mount_cut = nan(mount_map[:, bins].transpose(1, 0, 2))
    resp_cut = nan(resp_map[:, bins].transpose(1, 0, 2))
    eng_cut = nan(eng[:, bins].transpose(1, 0, 2))

    mats = assemble(system, with_damping=damping == "physical")
    loads = [ld for ld in unbalance.order_loads() if ld.order <= MAP_MAX_ORDER + 1e-9]
    responses = [order_response(system, ld, spec.rpm, damping, mats=mats) for ld in loads]
    exc_orders = tuple(float(ld.order) for ld in loads)
    paper = getattr(unbalance, "kind", "") == "inline4_secondary"
    if 2.0 in exc_orders:
        core = responses[exc_orders.index(2.0)]
    else:  # no 2nd order in this engine: the Eq. 14 line of the cut plots is empty
        core = None
    rate_rpm = float(np.max(np.abs(np.diff(profile.speed_rpm) / np.diff(profile.time_s))))
    span = (profile.rpm(spec.span_s[:, 0]), spec.rpm, profile.rpm(spec.span_s[:, 1]))
    zeta = np.full(np.shape(modes_hz), system.modal_damping_ratio) if zeta is None else np.asarray(zeta)
    sweep = xc.sweep_rates(profile, exc_orders, modes_hz, zeta)

    def away_of(order):
        f_exc = lambda rpm: order * np.asarray(rpm) / 60.0
        # a resonance the sweep passes quasi-statically needs no mask: Eq. (14) holds through it
        slow = {d["mode"] - 1 for d in sweep if d["order"] == order and d["quasi_stationary"]}
        fn = np.array([f for i, f in enumerate(np.asarray(modes_hz)) if i not in slow])
        a = np.logical_and.reduce([
            xc.resonance_mask(f_exc(r), fn, rate_rpm * order / 60, system.modal_damping_ratio,
                              start_hz=f_exc(profile.speed_rpm[0]))
            for r in span
        ])
        if start == "ramp":
            a &= spec.time_s > 3 * ramp_s
        if a.sum() < max(5, 0.05 * a.size):
            return np.ones_like(a), "all blocks (none away from resonances)"
        return a, "away from resonances"

    away, note = away_of(2.0)
    exc_away = np.array([away_of(k)[0] for k in exc_orders]).reshape(len(exc_orders), -1)
    exc_bins = [spec.bin_of(k) for k in exc_orders]
    exc_valid = spec.valid[exc_bins].reshape(len(exc_orders), -1)
    exc_nan = lambda a: np.where(exc_valid[:, None, :], a, np.nan)
    exc_mount = exc_nan(mount_map[:, exc_bins].transpose(1, 0, 2))
    exc_resp = exc_nan(resp_map[:, exc_bins].transpose(1, 0, 2))
    exc_mount_frf = np.array([r.mount_force_magnitude() for r in responses]).reshape(exc_mount.shape)
    ref_cut = None
    if reference is not None:
        ref_rows = amp[3 * nm + nr + 6 :]
        ref_map = od.magnitude(ref_rows.reshape(nm, 3, *ref_rows.shape[1:]), axis=1)
        ref_cut = exc_nan(ref_map[:, exc_bins].transpose(1, 0, 2))
    exc_resp_frf = np.array([r.response_vertical() for r in responses]).reshape(exc_resp.shape)

    window = min(MAP_WINDOW_S, 0.25 * (hist.time_s[-1] - hist.time_s[0]))
    fmap_ch = np.concatenate([hist.mount_force.reshape(3 * nm, -1), hist.response_disp[:, 2, :]], axis=0)
    fm = od.frequency_map(
        hist.time_s, fmap_ch, profile.rpm, window_s=window, hop_s=window * MAP_HOP_S / MAP_WINDOW_S
    )
    mount_fmap = np.sqrt(np.sum(fm.amplitude[: 3 * nm].reshape(nm, 3, *fm.amplitude.shape[1:]) ** 2, axis=1))

    return RunOrders(
        orders=tuple(ORDERS),
        time_s=spec.time_s,
        rpm=spec.rpm,
        mount_cut=mount_cut,
        response_cut=resp_cut,
        engine_cut=eng_cut,
        mount_eq14=core.mount_force_magnitude() if core is not None else np.full((nm, spec.rpm.size), np.nan),
        response_eq14=core.response_vertical() if core is not None else np.full((nr, spec.rpm.size), np.nan),
        away=away,
        mask_note=note,
        order_axis=spec.order,
        order_valid=spec.valid,
        mount_order_map=mount_map,
        response_order_map=resp_map,
        freq_hz=fm.freq_hz,
        map_time_s=fm.time_s,
        map_rpm=fm.rpm,
        mount_freq_map=mount_fmap,
        response_freq_map=fm.amplitude[3 * nm :],
        mount_names=tuple(system.mount_names),
        response_names=tuple(system.response_points),
        revs_per_block=REVS_PER_BLOCK,
        window_s=float(fm.window_s),
        excited_orders=exc_orders,
        excited_mount_cut=exc_mount,
        excited_mount_frf=exc_mount_frf,
        excited_response_cut=exc_resp,
        excited_response_frf=exc_resp_frf,
        excited_away=exc_away,
        paper=paper,
        reference_cut=ref_cut,
        sweep=tuple(sweep),
    )
