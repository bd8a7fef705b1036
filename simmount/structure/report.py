"""Comparison data for the paper's Table 1 (structure modes) and Table 2
(coupled modes, modal coupling vs full model), and their plain-text tables."""

from __future__ import annotations

import numpy as np

from ..model import MountSystem
from ..modes import coupled_modes
from .classify import TABLE1, classify_modes, match_table1
from .eigen import lowest_modes
from .frame import StructureModel
from .full_model import full_model
from .reduction import reduce_structure

#: Table 2 of the paper (mode, MATLAB modal coupling [Hz], NASTRAN [Hz], error [%]); rows 15–29 not printed.
TABLE2 = (
    (1, 1.544, 1.543, -0.02), (2, 2.173, 2.172, -0.06), (3, 3.205, 3.204, -0.02),
    (4, 4.467, 4.432, -0.79), (5, 4.494, 4.474, -0.44), (6, 4.892, 4.891, -0.03),
    (7, 6.419, 6.410, -0.14), (8, 8.572, 8.567, -0.06), (9, 9.091, 8.888, -2.28),
    (10, 10.176, 10.178, 0.02), (11, 10.276, 10.280, 0.03), (12, 11.239, 11.079, -1.44),
    (13, 12.841, 12.524, -2.53), (14, 13.993, 13.991, -0.01), (30, 195.952, 195.837, -0.06),
)


def table1_rows(fe: StructureModel, n_search: int = 40) -> list:
    """Table 1 paper vs model: one dict per listed paper mode.

    Keys: ``mode`` (paper number), ``paper_name``, ``paper_hz``, ``model_mode``
    (1-based index among the model's modes), ``model_hz``, ``error_pct``
    (100 (model − paper) / paper), ``model_type`` (classifier label),
    ``type_match`` (1 full, 0.5 partial, 0 none).
    """
    f, phi = lowest_modes(fe.k, fe.m, n_search)
    types = classify_modes(fe, phi)
    rows = []
    for i, j, s in match_table1(f, types):
        num, name, fp = TABLE1[i]
        rows.append({"mode": num, "paper_name": name, "paper_hz": fp, "model_mode": j + 1, "model_hz": float(f[j]),
                         "error_pct": 100.0 * (f[j] - fp) / fp, "model_type": types[j].label, "type_match": s})
    return rows


def coupling_error_pct(f_modal: np.ndarray, f_full: np.ndarray) -> np.ndarray:
    """The paper's Table 2 percent error, 100 (f_full − f_modal) / f_full."""
    return 100.0 * (f_full - f_modal) / f_full


def table2_rows(fe: StructureModel, system: MountSystem, n: int = 30, n_modes: int = 24,
                correction: str = "none") -> list:
    """Table 2: coupled frequencies, modal coupling (``n_modes`` structure modes,
    Eq. 11) vs the full model, one dict per coupled mode.

    ``system``'s own foundation is replaced by the reduced structure. Keys:
    ``mode``, ``modal_hz``, ``full_hz``, ``error_pct`` (`coupling_error_pct`),
    ``label`` (dominant contribution of the modal-coupling mode).
    """
    fnd = reduce_structure(fe, n_modes, correction)
    cm = coupled_modes(system.with_foundation(fnd))
    ff = full_model(fe, system).coupled_freq_hz(n)
    fm = cm.freq_hz[:n]
    err = coupling_error_pct(fm, ff)
    return [{"mode": i + 1, "modal_hz": float(fm[i]), "full_hz": float(ff[i]), "error_pct": float(err[i]),
                 "label": cm.labels[i]} for i in range(n)]


def format_table1(rows: list) -> str:
    """Plain-text Table 1 comparison."""
    lines = ["Table 1: structure modes, paper (NASTRAN) vs built-in model",
             (f"{'paper':>5} {'mode shape (paper)':<34} {'paper Hz':>9} {'model':>5} {'model Hz':>9} "
             f"{'err %':>7}  model type (classifier)")]
    for r in rows:
        flag = "" if r["type_match"] == 1.0 else ("  [partial type match]" if r["type_match"] > 0 else "  [no type match]")
        lines.append(f"{r['mode']:>5} {r['paper_name']:<34} {r['paper_hz']:>9.2f} {r['model_mode']:>5} "
                     f"{r['model_hz']:>9.2f} {r['error_pct']:>+7.2f}  {r['model_type']}{flag}")
    worst = max(abs(r["error_pct"]) for r in rows)
    lines.append(f"largest |error| {worst:.2f} %")
    return "\n".join(lines)


def format_table2(rows: list, title: str = "Table 2: coupled modes, modal coupling vs full model") -> str:
    """Plain-text Table 2 comparison."""
    lines = [title, f"{'mode':>4} {'modal Hz':>10} {'full Hz':>10} {'err %':>8}  dominant (modal coupling)"]
    for r in rows:
        lines.append(f"{r['mode']:>4} {r['modal_hz']:>10.3f} {r['full_hz']:>10.3f} {r['error_pct']:>+8.3f}  {r['label']}")
    e = np.array([r["error_pct"] for r in rows])
    k = int(np.argmax(np.abs(e)))
    lines.append(f"largest |error| {abs(e[k]):.3f} % at mode {rows[k]['mode']} (paper: -2.53 % at mode 13)")
    return "\n".join(lines)


def fig4_data(fe: StructureModel, system: MountSystem, freq_hz, mount: str = "mount2", n_modes: int = 24) -> dict:
    """Force transmissibility through ``mount`` for a unit vertical force at the E/T CG (paper Fig. 4).

    Returns
    -------
    dict with ``freq_hz``, ``modal`` (Eq. 11 with ``n_modes`` structure modes),
    ``residual`` (the same + residual-flexibility correction) and ``full`` (full
    FE model), each ndarray, shape (S,) [-]; modal damping ζ =
    ``system.modal_damping_ratio`` on the coupled modes of each model.
    """
    from ..response import force_transmissibility

    freq_hz = np.asarray(freq_hz, float)
    i = system.mount_names.index(mount)
    modal = force_transmissibility(system.with_foundation(reduce_structure(fe, n_modes)), freq_hz)[i]
    resid = force_transmissibility(system.with_foundation(reduce_structure(fe, n_modes, "residual")), freq_hz)[i]
    full = full_model(fe, system).force_transmissibility(freq_hz, mount)
    return {"freq_hz": freq_hz, "modal": modal, "residual": resid, "full": full}
