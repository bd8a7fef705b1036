"""Engineering names and units for the studies' field paths and outputs on plots: µm and mm
instead of m, 1-based mount numbers, the foundation's mode names, no axis offsets."""

from __future__ import annotations

import re

#: output → (axis label, factor from its SI value)
OUTPUTS = {
    "rz_max_m": ("|RZ|max, passenger-compartment displacement [µm]", 1e6),
    "objective_m": ("Eq. 15 objective (|RZ|max + penalty) [µm]", 1e6),
    "penalty_m": ("Eq. 15 penalty [µm]", 1e6),
    "g_max": ("worst constraint g = value / limit − 1 [-]", 1.0),
}
_AXES = "xyz"
_FIELD_TEXT = {
    "engine.mass_kg": ("engine mass [kg]", 1.0),
    "rubber.shear_modulus_Pa": ("rubber shear modulus G [MPa]", 1e-6),
    "rubber.lindley_k": ("rubber Lindley k [-]", 1.0),
    "rubber.bulk_modulus_Pa": ("rubber bulk modulus [GPa]", 1e-9),
    "response.modal_damping_ratio": ("modal damping ratio [%]", 100.0),
    "excitation.reciprocating_mass_kg": ("reciprocating mass [kg]", 1.0),
    "excitation.crank_radius_m": ("crank radius [mm]", 1e3),
    "excitation.rod_length_m": ("rod length [mm]", 1e3),
    "excitation.moment_arm_m": ("moment arm l_r [mm]", 1e3),
}


def output_label(name: str) -> tuple:
    """(label, factor) of a study output."""
    return OUTPUTS.get(name, (name, 1.0))


def field_label(field: str, mode_names=()) -> tuple:
    """(label, factor) of a study input's field path, e.g. ``mounts[0].offset_m[2]`` →
    ("mount 1 offset z [mm]", 1e3), ``foundation.mode_freq_hz.14`` → ("foundation mode 14
    (Front bending) frequency [Hz]", 1)."""
    if field in _FIELD_TEXT:
        return _FIELD_TEXT[field]
    m = re.fullmatch(r"mounts\[(\d+)\]\.(\w+)(?:\[(\d)\])?", field)
    if m:
        i, key, j = int(m.group(1)) + 1, m.group(2), m.group(3)
        comp = "" if j is None else (" " + (_AXES[int(j)] if key == "offset_m" else "pqr"[int(j)]))
        what = {"offset_m": ("offset", "mm", 1e3), "incline_deg": ("incline", "deg", 1.0),
                "shape_factor": ("shape factor", "-", 1.0), "diameter_m": ("diameter", "mm", 1e3),
                "stiffness_N_per_m": ("stiffness", "kN/m", 1e-3)}.get(key, (key, "", 1.0))
        return f"mount {i} {what[0]}{comp} [{what[1]}]", what[2]
    if field == "foundation.mode_freq_hz.*":
        return "foundation mode frequencies (every mode, one group) [Hz]", 1.0
    m = re.fullmatch(r"foundation\.mode_freq_hz\.(\d+)", field)
    if m:
        k = int(m.group(1))
        name = mode_names[k - 1] if 0 < k <= len(mode_names) and mode_names[k - 1] else ""
        return f"foundation mode {k}{f' ({name})' if name else ''} frequency [Hz]", 1.0
    m = re.fullmatch(r"engine\.inertia_kg_m2\.(\w\w)", field)
    if m:
        return f"engine inertia I{m.group(1)} [kg m²]", 1.0
    return field, 1.0


def plain_axis(axis) -> None:
    """Numbers as they are on an axis: no 1e-5 offset, no scientific multiplier."""
    from matplotlib.ticker import ScalarFormatter

    f = ScalarFormatter(useOffset=False)
    f.set_scientific(False)
    axis.set_major_formatter(f)
