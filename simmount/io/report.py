"""Results → JSON-ready dicts and plain-text tables (the CLI's output layer).

Numbers in JSON carry `SIGNIFICANT_DIGITS` significant digits, never a fixed number
of decimals (a 4e-13 m displacement stays 4e-13, not 0), and a non-finite value
(an undamped resonance hit exactly) is written ``null``: `dumps` never emits
``NaN`` or ``Infinity``, which are not JSON.
"""

from __future__ import annotations

import json
import math

import numpy as np

from ..modes import SHARE_NAMES, Modes
from ..response import ForcedResponse

SIGNIFICANT_DIGITS = 7


def number(x, digits: int = SIGNIFICANT_DIGITS):
    """``x`` rounded to ``digits`` significant digits; None if not finite."""
    x = float(x)
    if not math.isfinite(x):
        return None
    return float(f"{x:.{digits}g}")


def _f(a, digits: int = SIGNIFICANT_DIGITS):
    return [number(x, digits) for x in np.ravel(a)]


def jsonable(obj):
    """A copy of ``obj`` with numpy values as Python ones and every float through `number`."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return number(obj)
    return obj


def dumps(obj) -> str:
    """One line of strict JSON (no NaN/Infinity) with significant-digit numbers."""
    return json.dumps(jsonable(obj), allow_nan=False, ensure_ascii=False)


def modes_dict(m: Modes) -> dict:
    return {
        "freq_hz": _f(m.freq_hz),
        "labels": list(m.labels),
        "energy_share": {k: _f(m.energy[:, j], 4) for j, k in enumerate(SHARE_NAMES)},  # shares: 4 digits
    }


def modes_json(engine: Modes, foundation: Modes, coupled: Modes) -> dict:
    return {
        "engine_rigid_hz": _f(engine.freq_hz),
        "foundation_hz": _f(foundation.freq_hz),
        "coupled_hz": _f(coupled.freq_hz),
        "engine_rigid": modes_dict(engine),
        "foundation": {"freq_hz": _f(foundation.freq_hz), "labels": list(foundation.labels)},
        "coupled": modes_dict(coupled),
    }


def energy_table(title: str, m: Modes, with_foundation=True) -> str:
    cols = SHARE_NAMES if with_foundation else SHARE_NAMES[:6]
    head = f"{'mode':>4} {'freq [Hz]':>10}  " + " ".join(f"{c:>6}" for c in cols) + "  label"
    lines = [title, "kinetic-energy share [%] per DOF", head, "-" * len(head)]
    for r, fr in enumerate(m.freq_hz):
        shares = " ".join(f"{100 * m.energy[r, j]:6.1f}" for j in range(len(cols)))
        lines.append(f"{r + 1:4d} {fr:10.3f}  {shares}  {m.labels[r]}")
    return "\n".join(lines)


def foundation_table(m: Modes) -> str:
    lines = ["Foundation alone (uncoupled)", f"{'mode':>4} {'freq [Hz]':>10}  label", "-" * 40]
    lines += [f"{r + 1:4d} {f:10.3f}  {lab}" for r, (f, lab) in enumerate(zip(m.freq_hz, m.labels))]
    return "\n".join(lines)


def response_dict(r: ForcedResponse) -> dict:
    return {
        "mount_force_N": {n: _f(r.mount_force_magnitude()[i]) for i, n in enumerate(r.mount_names)},
        "response_disp_m": {n: _f(r.response_vertical()[j]) for j, n in enumerate(r.response_names)},
        "response_disp_xyz_m": {
            n: {ax: _f(np.abs(r.response_disp[j, k])) for k, ax in enumerate("xyz")}
            for j, n in enumerate(r.response_names)
        },
    }


LOAD_NAMES = ("F_x", "F_y", "F_z", "M_x", "M_y", "M_z")


def order_name(order: float) -> str:
    """"2", "1.5": an order as printed and as a JSON key."""
    return f"{order:g}"


def orders_json(flex, rigid, speed_rpm) -> list:
    """``orders`` of ``frf --json``: per order, the excitation's force and moment amplitudes at the
    CG and the responses (`simmount.response.OrderResponses`, flexible and rigid foundation)."""
    out = []
    w = 2 * np.pi * np.asarray(speed_rpm, float) / 60.0
    for ld, fl, rg in zip(flex.loads, flex.per_order, rigid.per_order, strict=True):
        f6 = np.abs(ld.load6(w))
        entry = {"order": ld.order, "excitation_freq_hz": _f(fl.freq_hz),
                 "engine_load": {n: _f(f6[i]) for i, n in enumerate(LOAD_NAMES)}}
        entry.update(response_dict(fl))
        entry["rigid"] = response_dict(rg)
        out.append(entry)
    return out


def frf_json(flex: ForcedResponse, rigid: ForcedResponse, damping: str, scenario_name: str) -> dict:
    out = {
        "scenario": scenario_name,
        "damping": damping,
        "rpm": _f(flex.speed_rpm),
        "excitation_freq_hz": _f(flex.freq_hz),
        "quantities": {
            "mount_force_N": "|f| = sqrt(sum_k |f_k|^2) of the complex amplitudes, Eq. (3), force on the foundation",
            "response_disp_m": "vertical displacement amplitude |z| (|RZ| of Table 5)",
        },
    }
    out.update(response_dict(flex))
    out["rigid"] = response_dict(rigid)
    return out


def sampled_table(flex: ForcedResponse, rigid: ForcedResponse | None) -> str:
    """|F| per mount at about 12 speeds of the grid, flexible (rigid) foundation."""
    s = flex.speed_rpm
    fm = flex.mount_force_magnitude()
    rm = rigid.mount_force_magnitude() if rigid is not None else None
    step = max(1, len(s) // 12)
    lines = ["transmitted force |F| [N] on the grid" + (", flexible (rigid):" if rm is not None else ":"),
             f"{'rpm':>6} " + " ".join(f"{n:>20}" for n in flex.mount_names)]
    for k in range(0, len(s), step):
        if rm is None:
            lines.append(f"{s[k]:6.0f} " + " ".join(f"{fm[i, k]:20.4g}" for i in range(len(flex.mount_names))))
        else:
            lines.append(f"{s[k]:6.0f} " + " ".join(f"{fm[i, k]:9.4g} ({rm[i, k]:8.4g})"
                                                    for i in range(len(flex.mount_names))))
    return "\n".join(lines)


def frf_text(flex: ForcedResponse, rigid: ForcedResponse, damping: str, what: str | None = None) -> str:
    """The heading line and the sampled table (the refined peaks: `simmount.io.frf_report`)."""
    s = flex.speed_rpm
    what = what or "Forced response to the 2nd-order unbalance (Eqs. 12-14)"
    return "\n".join([f"{what}, {s[0]:.0f}-{s[-1]:.0f} rpm, {len(s)} speeds, damping model: {damping}", "",
                      sampled_table(flex, rigid)])


def orders_text(flex, peaks=None) -> str:
    """Peak |F| per mount and peak |z| per response point of every order (`OrderResponses`); the
    refined peaks of ``peaks`` (`simmount.response_peaks.ResponsePeaks` per order) when given."""
    names = flex.overall.mount_names
    head = f"{'order':>6} " + " ".join(f"{n + ' [N] (rpm)':>20}" for n in names)
    rn = flex.overall.response_names
    head += "".join(f" {p[:14] + ' [um] (rpm)':>26}" for p in rn)
    lines = ["peak of each order, flexible foundation" + (" (refined)" if peaks else " (on the grid)") + ":", head]
    for k, (ld, r) in enumerate(zip(flex.loads, flex.per_order, strict=True)):
        if peaks:
            pk = peaks[k]
            fpk = [(pk.mount_force_N[n].value, pk.mount_force_N[n].speed_rpm) for n in names]
            zpk = [(pk.response_disp_m[n].value, pk.response_disp_m[n].speed_rpm) for n in rn]
        else:
            fm, z, s = r.mount_force_magnitude(), r.response_vertical(), r.speed_rpm
            fpk = [(fm[i].max(), s[int(np.argmax(fm[i]))]) for i in range(len(names))]
            zpk = [(z[j].max(), s[int(np.argmax(z[j]))]) for j in range(len(rn))]
        row = f"{order_name(ld.order):>6} " + " ".join(f"{v:10.4g} ({at:7.1f})" for v, at in fpk)
        row += "".join(f" {1e6 * v:16.4g} ({at:7.1f})" for v, at in zpk)
        lines.append(row)
    return "\n".join(lines)


def tra_json(r) -> tuple:
    """``tra_axis`` and ``decoupling_pct`` of ``modes --json`` from a `simmount.tra.TRAResult`."""
    from ..tra import DIRECTIONS

    tra = {
        "direction": _f(r.tra),
        "through": "E/T CG",
        "crank_axis": _f(r.crank_axis),
        "angle_to_crank_deg": number(r.angle_to_crank_deg),
        "engine_mode_hz": _f(r.freq_hz),
        "mode_rotation_axis": [_f(a) for a in r.rotation_axes],
        "mode_angle_deg": _f(r.mode_angle_deg),
        "roll_mode": r.roll_mode + 1,
        "roll_mode_angle_deg": number(r.roll_mode_angle_deg),
        "frame": {"x": _f(r.frame[:, 0]), "y": _f(r.frame[:, 1]), "z": _f(r.frame[:, 2])},
    }
    dec = {
        "modes": "the six modes of the E/T on its mounts over rigid ground, ascending (engine_rigid)",
        "directions": list(DIRECTIONS),
        "tra_frame": [_f(100 * row, 4) for row in r.shares_tra],
        "vehicle": [_f(100 * row, 4) for row in r.shares_vehicle],
        "dominant_tra_frame": [number(100 * row.max(), 4) for row in r.shares_tra],
    }
    return tra, dec


def tra_text(r) -> str:
    """The TRA, each engine mode's rotation axis and angle to it, and the decoupling in the TRA frame."""
    from ..tra import DIRECTIONS

    v = lambda a: "(" + ", ".join(f"{x:+.3f}" for x in a) + ")"
    lines = [
        "Torque-roll axis (TRA) of the E/T: J^-1 a through the CG",
        f"  crank axis a {v(r.crank_axis)}, TRA {v(r.tra)}, {r.angle_to_crank_deg:.2f} deg apart",
        f"  TRA frame: x = TRA {v(r.frame[:, 0])}, y {v(r.frame[:, 1])}, z {v(r.frame[:, 2])}",
        "Engine modes on rigid ground: rotation axis, angle to the TRA, kinetic-energy share [%] in the TRA frame",
        f"{'mode':>4} {'freq [Hz]':>10} {'rotation axis':>26} {'to TRA':>7}  " + " ".join(f"{d:>6}" for d in DIRECTIONS),
    ]
    lines.append("-" * len(lines[-1]))
    for i in range(r.freq_hz.size):
        mark = "  <- roll mode" if i == r.roll_mode else ""
        lines.append(f"{i + 1:4d} {r.freq_hz[i]:10.3f} {v(r.rotation_axes[i]):>26} {r.mode_angle_deg[i]:6.1f}d  "
                     + " ".join(f"{100 * x:6.1f}" for x in r.shares_tra[i]) + mark)
    return "\n".join(lines)


def static_json(cases, system, limits=None) -> list:
    """``load_cases`` of ``static --json``: per case the load, the E/T displacement and per mount the
    deflection, strains and force (`simmount.static.StaticCase`s)."""
    out = []
    for c in cases:
        mounts = {}
        for i, m in enumerate(system.mounts):
            d = {
                "deflection_m": _f(c.deflection[i]),
                "deflection_pqr_m": _f(c.deflection_local[i]),
                "deflection_norm_m": number(c.deflection_norm[i]),
                "force_N": _f(c.force[i]),
                "force_pqr_N": _f(c.force_local[i]),
                "compression_strain": number(c.compression_strain[i]),
                "shear_strain": number(c.shear_strain[i]),
            }
            if limits is not None:
                d["deflection_ok"] = bool(c.deflection_norm[i] <= limits.deflection) if c.case.check_deflection else None
                if c.case.check_strain and np.isfinite(c.compression_strain[i]):
                    d["strain_ok"] = bool(c.compression_strain[i] <= limits.compression_strain
                                          and c.shear_strain[i] <= limits.shear_strain)
            mounts[m.name] = d
        out.append({
            "name": c.case.name,
            "accel_g": _f(c.case.accel_g),
            "moment_N_m": _f(c.case.moment),
            "load": {n: number(v) for n, v in zip(LOAD_NAMES, c.load, strict=True)},
            "engine_disp": {n: number(v) for n, v in zip(("x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"),
                                                         c.engine_disp, strict=True)},
            "equilibrium_residual": number(c.residual(system)),
            "mounts": mounts,
        })
    return out


def _verdict(value: float, limit: float, checked: bool) -> str:
    if not checked or not np.isfinite(value):
        return "-"
    return "pass" if value <= limit else "FAIL"


def static_text(cases, system, limits=None) -> str:
    """Per load case: the E/T's displacement and each mount's deflection, force and strains, each
    limit of ``[optimize] limits`` marked pass or FAIL where the case checks it ("-": not checked)."""
    lines = []
    if limits is not None:
        lines += [f"limits ([optimize] limits): |d| <= {1e3 * limits.deflection:g} mm in the cases that check "
                  f"\"deflection\", eps_c <= {100 * limits.compression_strain:g} % and gamma <= "
                  f"{100 * limits.shear_strain:g} % in those that check \"strain\"; - : not checked in this case", ""]
    else:
        lines += ["no [optimize] limits in the scenario: nothing is checked", ""]
    n_fail = 0
    for c in cases:
        x = c.engine_disp
        head = (f"  {'mount':<10} {'|d| [mm]':>9} {'d_p':>8} {'d_q':>8} {'d_r [mm]':>9} {'F_p':>8} {'F_q':>8} "
                f"{'F_r [N]':>9} {'eps_c [%]':>9} {'gamma [%]':>9}")
        if limits is not None:
            head += f" {'|d|':>5} {'eps_c':>5} {'gamma':>5}"
        lines += [
            (f"load case {c.case.name}: accel {np.round(c.case.accel_g, 4).tolist()} g, moment "
             f"{np.round(c.case.moment, 3).tolist()} N m (equilibrium residual {c.residual(system):.1e})"),
            (f"  E/T displacement x {1e3 * x[0]:+.3f} y {1e3 * x[1]:+.3f} z {1e3 * x[2]:+.3f} mm, roll "
             f"{1e3 * x[3]:+.3f} pitch {1e3 * x[4]:+.3f} yaw {1e3 * x[5]:+.3f} mrad"),
            head,
        ]
        for i, m in enumerate(system.mounts):
            dl, fl = 1e3 * c.deflection_local[i], c.force_local[i]
            row = (f"  {m.name:<10} {1e3 * c.deflection_norm[i]:9.3f} {dl[0]:8.3f} {dl[1]:8.3f} {dl[2]:9.3f} "
                   f"{fl[0]:8.1f} {fl[1]:8.1f} {fl[2]:9.1f} {100 * c.compression_strain[i]:9.2f} "
                   f"{100 * c.shear_strain[i]:9.2f}")
            if limits is not None:
                v = (_verdict(c.deflection_norm[i], limits.deflection, c.case.check_deflection),
                     _verdict(c.compression_strain[i], limits.compression_strain, c.case.check_strain),
                     _verdict(c.shear_strain[i], limits.shear_strain, c.case.check_strain))
                n_fail += v.count("FAIL")
                row += " " + " ".join(f"{t:>5}" for t in v)
            lines.append(row)
        lines.append("")
    if limits is not None:
        lines.append(f"{n_fail} limit(s) FAILED" if n_fail else "every checked limit passes")
    return "\n".join(lines).rstrip()
