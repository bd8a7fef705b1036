"""Modal-model files (``.npz``): load/save a `Foundation`.

Layout (all arrays SI)::

    freq_hz        (n,)       natural frequencies [Hz]
    modal_mass     (n,)       modal masses [kg] (1 for mass-normalised shapes)
    damping_ratio  (n,)       modal damping ratios [-]
    point_names    (p,)       str, names of the points (mount attachments, response points)
    points         (p, 3)     positions in vehicle axes [m]
    phi            (p, 3, n)  translations of each point in each mode
    mode_names     (n,)       str, optional descriptions
    polyline_index (k,)       int, optional: point indices of the drawn lines, concatenated
    polyline_length (m,)      int, optional: number of points of each drawn line (drawing only)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model import Foundation

REQUIRED = ("freq_hz", "modal_mass", "damping_ratio", "point_names", "points", "phi")


def save_foundation(path, f: Foundation) -> None:
    np.savez(
        path, freq_hz=f.freq_hz, modal_mass=f.modal_mass, damping_ratio=f.damping_ratio,
        point_names=np.array(f.point_names, dtype=str), points=f.points, phi=f.phi,
        mode_names=np.array([f.mode_name(k) for k in range(f.n_modes)], dtype=str),
        polyline_index=np.concatenate([np.asarray(p, int) for p in f.polylines]) if f.polylines else np.zeros(0, int),
        polyline_length=np.array([len(p) for p in f.polylines], dtype=int),
    )


def load_foundation(path) -> Foundation:
    """Read a modal file; errors name the file and the array."""
    path = Path(path)
    try:
        data = np.load(path, allow_pickle=False)
    except FileNotFoundError:
        raise InputError(path, "<file>", "does not exist", "a .npz modal model") from None
    except (OSError, ValueError) as e:
        raise InputError(path, "<file>", f"cannot be read ({e})", "a .npz modal model") from None
    with data:
        for key in REQUIRED:
            if key not in data.files:
                raise InputError(path, key, "missing array", f"arrays {', '.join(REQUIRED)}")
        arrays = {k: data[k] for k in data.files}
    names = tuple(str(s) for s in arrays["point_names"])
    mode_names = tuple(str(s) for s in arrays.get("mode_names", ()))
    lengths = np.asarray(arrays.get("polyline_length", np.zeros(0, int)), int)
    index = np.asarray(arrays.get("polyline_index", np.zeros(0, int)), int)
    if lengths.sum() != index.size or (index.size and (index.min() < 0 or index.max() >= len(names))):
        raise InputError(path, "polyline_index", "does not match polyline_length and the points",
                         "point indices, as many as the lengths add up to")
    polylines = tuple(np.split(index, np.cumsum(lengths)[:-1])) if lengths.size else ()
    return check_foundation(
        Foundation(
            np.asarray(arrays["freq_hz"], float), np.asarray(arrays["modal_mass"], float),
            np.asarray(arrays["damping_ratio"], float), names, np.asarray(arrays["points"], float),
            np.asarray(arrays["phi"], float), mode_names, polylines,
        ),
        path, "",
    )


def check_foundation(f: Foundation, file, where: str) -> Foundation:
    """Validate shapes and signs of a foundation; ``where`` prefixes field names."""
    def err(field, problem, expected):
        return InputError(file, f"{where}{field}", problem, expected)

    n = f.freq_hz.shape[0] if f.freq_hz.ndim == 1 else -1
    if n < 0:
        raise err("freq_hz", f"has shape {f.freq_hz.shape}", "a 1-D array (n_modes,)")
    for key in ("modal_mass", "damping_ratio"):
        a = getattr(f, key)
        if a.shape != (n,):
            raise err(key, f"has shape {a.shape}", f"shape ({n},), one per mode")
    p = len(f.point_names)
    if len(set(f.point_names)) != p:
        raise err("point_names", "has duplicate names", "unique point names")
    if f.points.shape != (p, 3):
        raise err("points", f"has shape {f.points.shape}", f"shape ({p}, 3)")
    if f.phi.shape != (p, 3, n):
        raise err("phi", f"has shape {f.phi.shape}", f"shape ({p}, 3, {n}) = (points, xyz, modes)")
    for key in ("freq_hz", "modal_mass", "damping_ratio", "points", "phi"):
        if not np.all(np.isfinite(getattr(f, key))):
            raise err(key, "contains non-finite values", "finite numbers")
    if np.any(f.freq_hz <= 0):
        raise err("freq_hz", "has a value ≤ 0", "positive frequencies (rigid-body modes are not supported)")
    if np.any(f.modal_mass <= 0):
        raise err("modal_mass", "has a value ≤ 0", "positive modal masses")
    if np.any(f.damping_ratio < 0):
        raise err("damping_ratio", "has a negative value", "ratios ≥ 0")
    return f
