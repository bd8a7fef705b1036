"""The order analysis's checks of a run (`runup_orders.RunOrders.crosscheck`).

* **Whole sweep, numerical** (``order2_*``): the run's 2nd-order cut of each mount's |F|
  against the same cut of the exact linear transient of the same sweep (the state-space
  reference resampled by the same matrix), in every block the passband holds: the median
  ratio and the RMS relative difference over the blocks. Resonances and their ringing are
  in both, so no block needs masking; it checks the integration, not the physics.
* **Eq. (14) where quasi-stationary** (``eq14_*``): the cut over |F|(rpm) of Eq. (14) in the
  blocks away from every resonance the sweep passes faster than quasi-statically
  (`crosscheck.sweep_rates`), whose rates against the half-power bandwidths are reported
  beside it (``sweep_rate``).
* For an engine, every excited order's cut against its own frequency-domain response away
  from that order's resonances (``order_median_ratio``, ``order_median_ratio_worst``).
"""

from __future__ import annotations

import numpy as np

CIRCULAR = "not checked: the exact solver's run is the exact linear transient itself (circular)"


def run_checks(ro, exact: bool = False) -> dict:
    """All of the module docstring's checks of ``ro`` (a `RunOrders`) that apply."""
    out: dict = {}
    if 2.0 in ro.excited_orders:
        if ro.reference_cut is not None:
            out.update(whole_sweep(ro, 2.0))
        elif exact:
            out["order2_check"] = CIRCULAR
        out.update(eq14(ro))
    if ro.sweep:
        out["sweep_rate"] = [dict(d) for d in ro.sweep]
    if ro.paper:
        return out
    per, blocks = {}, {}
    for i, k in enumerate(ro.excited_orders):
        r = ro.order_ratio(k)[:, ro.excited_away[i]]
        ok = np.isfinite(r)
        if ok.any():
            per[f"{k:g}"] = float(np.median(r[ok]))
            blocks[f"{k:g}"] = int(ro.excited_away[i].sum())
    if per:
        out["order_median_ratio"] = per
        out["order_blocks"] = blocks
        out["order_median_ratio_worst"] = max(per.values(), key=lambda v: abs(v - 1.0))
    return out


def whole_sweep(ro, order: float) -> dict:
    """``order2_median_ratio`` (median over mounts and blocks of cut / reference cut),
    ``order2_rms_rel_err`` (per mount √(Σ_b (c − r)² / Σ_b r²), the worst), ``…_per_mount``,
    ``order2_blocks`` (blocks used: inside the passband, reference non-zero) of
    ``order2_blocks_total``."""
    i = ro.excited_orders.index(order)
    c, r = ro.excited_mount_cut[i], ro.reference_cut[i]
    used = np.all(np.isfinite(c) & np.isfinite(r) & (r > 0), axis=0)  # (B,)
    if not used.any():
        return {"order2_blocks": 0, "order2_blocks_total": int(used.size)}
    cu, ru = c[:, used], r[:, used]
    rms = np.sqrt(np.sum((cu - ru) ** 2, axis=1) / np.sum(ru**2, axis=1))
    return {
        "order2_median_ratio": float(np.median(cu / ru)),
        "order2_rms_rel_err": float(rms.max()),
        "order2_rms_rel_err_per_mount": {m: float(rms[j]) for j, m in enumerate(ro.mount_names)},
        "order2_blocks": int(used.sum()),
        "order2_blocks_total": int(used.size),
        "order2_reference": "the exact linear transient of the same sweep (state-space reference)",
    }


def eq14(ro) -> dict:
    """``eq14_median_ratio``: median of the 2nd-order cut / Eq. (14) over mounts and the blocks
    in ``ro.away``, per mount, ``eq14_blocks`` of ``eq14_blocks_total`` and ``eq14_mask``."""
    r = ro.order2_ratio()[:, ro.away]
    ok = np.isfinite(r)
    if not ok.any():
        return {}
    return {
        "eq14_median_ratio": float(np.median(r[ok])),
        "eq14_median_ratio_per_mount": {
            m: float(np.median(r[i][ok[i]])) for i, m in enumerate(ro.mount_names) if ok[i].any()
        },
        "eq14_blocks": int(ro.away.sum()),
        "eq14_blocks_total": int(ro.away.size),
        "eq14_mask": ro.mask_note,
    }
