"""What ``simmount frf`` prints beyond the response curves: the refined peaks and how they
were found, the damping model in use and where the other one disagrees, the NVH levels
(passenger acceleration in dB, per-mount isolation) and the notes on what the frequency
domain leaves out. Text and JSON (`simmount.results.FrfResult` calls these)."""

from __future__ import annotations

import numpy as np

from ..peaks import MIN_WIDTH_RPM
from ..response_peaks import CHANNELS, DISAGREEMENT, damping_disagreements, other_model

DAMPING_MODELS = {
    "modal": ("Eq. (14): the undamped coupled modes, each with the same viscous damping ratio zeta "
              "([response] modal_damping_ratio); proportional damping, the paper's model (zeta = 0.3 %) and "
              "the default, so that the paper's Figs. 5-10 and Table 5 are reproduced"),
    "physical": ("the mounts' rubber as viscous dampers c = eta k / (2 pi f_ref) ([rubber] loss_factor, "
                 "loss_ref_freq_hz; or damping_N_s_per_m) plus the foundation's own modal damping, solved directly "
                 "(K - W^2 M + i W C) X = F; non-proportional: each coupled mode gets its own damping ratio "
                 "(simmount modes, damped modes), larger where the mounts deflect"),
}
CHANNEL_TEXT = {"mount_force_N": ("|F|", "N", 1.0), "response_disp_m": ("|z|", "um", 1e6),
                "response_accel_m_s2": ("|a|", "m/s^2", 1.0)}


def damping_line(damping: str, zeta: float) -> str:
    head = (f"damping model: modal, zeta = {100 * zeta:.2g} % on every coupled mode (Eq. 14, the paper's; default)"
            if damping == "modal" else
            "damping model: physical (mount dampers from the rubber's loss factor + the foundation's modal damping)")
    return head + f"; the other model: --damping {other_model(damping)} (docs/nvh.md, 'Damping')"


def peak_method_line(peaks, n_grid: int) -> str:
    fl = peaks.flexible
    seeds = (f"plus the {fl.n_seeds} resonance speeds 60 f_n / k of the coupled modes inside it" if fl.n_seeds else
             "(no coupled resonance speed 60 f_n / k falls inside it)")
    return (f"peaks: the {n_grid}-speed grid {seeds}, each local maximum refined to a bracket "
            f"< {MIN_WIDTH_RPM:g} rpm (speeds printed to 0.1 rpm)")


def _fmt(p, scale: float) -> str:
    return f"{scale * p.value:11.5g} {p.speed_rpm:8.1f}"


def peaks_text(peaks, isolation_at_peak: dict, rigid_ground: bool) -> str:
    """The refined peaks: per mount |F|, per response point |z| and |a|, flexible and case 1."""
    fl, rg = peaks.flexible, peaks.rigid
    if rigid_ground:
        head = f"{'mount':<12} {'peak |F| [N]':>11} {'at rpm':>8} {'isol. [dB]':>10}  found"
    else:
        head = (f"{'mount':<12} {'|F| flex [N]':>11} {'at rpm':>8} {'isol. [dB]':>10} "
                f"{'|F| rigid [N]':>13} {'at rpm':>8}  found (flexible)")
    lines = [head]
    for name, p in fl.mount_force_N.items():
        iso = isolation_at_peak.get(name, np.nan)
        rigid = "" if rigid_ground else f"   {_fmt(rg.mount_force_N[name], 1.0)}"
        lines.append(f"{name:<12} {_fmt(p, 1.0)} {iso:10.1f}{rigid}  {p.how()}")
    for name in fl.response_disp_m:
        for ch in ("response_disp_m", "response_accel_m_s2"):
            sym, unit, scale = CHANNEL_TEXT[ch]
            p = fl.channel(ch)[name]
            extra = f" ({20 * np.log10(max(p.value, 1e-300) / 1e-6):.1f} dB re 1e-6 m/s^2)" if ch.endswith("s2") else ""
            case1 = "" if rigid_ground else (f"; case 1 (rigid-foundation forces) {scale * rg.channel(ch)[name].value:.5g}"
                                             f" {unit} at {rg.channel(ch)[name].speed_rpm:.1f} rpm")
            lines.append(f"{name} {sym}: {scale * p.value:.5g} {unit}{extra} at {p.speed_rpm:.1f} rpm, "
                         f"{p.how()}{case1}")
    return "\n".join(lines)


def _nearest_mode(damped, freq_hz: float) -> int:
    return int(np.nanargmin(np.abs(damped.undamped_freq_hz - freq_hz)))


def disagreement_text(peaks, damping: str, damped=None, order_of=None) -> str:
    """Both damping models' peaks where they differ by more than 2x (empty if nowhere)."""
    rows = damping_disagreements(peaks)
    if not rows:
        return ""
    other = other_model(damping)
    lines = [f"the two damping models differ by more than {DISAGREEMENT:g}x at these peaks (flexible foundation):"]
    for ch, name, p, q, ratio in rows:
        sym, unit, scale = CHANNEL_TEXT[ch]
        line = (f"  {name} {sym}: {damping} {scale * p.value:.5g} {unit} at {p.speed_rpm:.1f} rpm, {other} "
                f"{scale * q.value:.5g} {unit} at {q.speed_rpm:.1f} rpm (ratio {ratio:.3g})")
        if damped is not None and order_of is not None:
            f = order_of * p.speed_rpm / 60.0
            r = _nearest_mode(damped, f)
            line += (f"; at coupled mode {r + 1} ({damped.undamped_freq_hz[r]:.2f} Hz) zeta is "
                     f"{100 * damped.damping_ratio[r]:.2f} % with physical damping")
        lines.append(line)
    return "\n".join(lines)


def peaks_json(peaks) -> dict:
    out = peaks.flexible.to_json()
    out["damping"] = peaks.flexible.damping
    out["rigid"] = {c: peaks.rigid.to_json()[c] for c in CHANNELS}
    if peaks.per_order:
        out["orders"] = [{"order": p.orders[0], **{c: p.to_json()[c] for c in CHANNELS}} for p in peaks.per_order]
    return out


def damping_json(peaks, damping: str, damped=None) -> tuple:
    """``damping_models`` and ``damping_comparison`` of ``frf --json``."""
    models = {"used": damping, "default": "modal", **DAMPING_MODELS}
    other = peaks.other_damping
    comp = {"model": other.damping, "threshold_ratio": DISAGREEMENT,
            "peaks": {c: {k: {"value": p.value, "speed_rpm": p.speed_rpm} for k, p in other.channel(c).items()}
                      for c in CHANNELS},
            "differ": [{"channel": ch, "name": n, "value": p.value, "speed_rpm": p.speed_rpm,
                        "other_value": q.value, "other_speed_rpm": q.speed_rpm, "ratio": r}
                       for ch, n, p, q, r in damping_disagreements(peaks)]}
    if damped is not None:
        comp["physical_damping_ratio_by_coupled_mode"] = list(damped.damping_ratio)
    return models, comp


def frf_text(res) -> str:
    """Everything ``simmount frf`` prints for a `FrfResult` (but the written files)."""
    from .report import order_name, orders_text, sampled_table

    fl = res.flexible
    s = fl.speed_rpm
    if res.excitation == "engine":
        what = ("Forced response to every engine order (overall level sqrt(sum |X_k|^2)), orders "
                + ", ".join(order_name(o) for o in res.orders.orders))
    else:
        what = "Forced response to the 2nd-order unbalance (Eqs. 12-14)"
    where = "rigid ground" if res.rigid_ground else "flexible foundation (coupled, Eq. 11) and rigid ground (case 1)"
    lines = [f"note: {n}" for n in res.notes]
    lines += [f"{what}, {s[0]:.0f}-{s[-1]:.0f} rpm, {len(s)} speeds, {where}",
              damping_line(res.damping, res.modal_damping_ratio)]
    if res.peaks is not None:
        lines += [peak_method_line(res.peaks, len(s)), "",
                  peaks_text(res.peaks, (res.nvh or {}).get("isolation_at_peak_dB", {}), res.rigid_ground)]
        order = res.orders.orders[0] if len(res.orders.orders) == 1 else None
        dis = disagreement_text(res.peaks, res.damping, res.damped, order)
        if dis:
            lines += ["", dis]
    lines += ["", "isolation [dB] = 20 log10(|F| of a rigidly held E/T / |F| transmitted): > 0 the mount isolates, "
                  "< 0 it amplifies (near a resonance)"]
    lines += ["", sampled_table(fl, None if res.rigid_ground else res.rigid)]
    if res.excitation == "engine":
        lines += ["", orders_text(res.orders, res.peaks.per_order if res.peaks is not None else None)]
    return "\n".join(lines)
