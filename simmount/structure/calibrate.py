"""Calibration of the built-in structure to the paper's Table 1.

Run::

    python -m simmount.structure.calibrate [--structure scenarios/jeep_structure.toml] [--write] [--workers 2]

A handful of physical parameters (`KNOBS`), each bounded to a physically
credible range around its prior, are fitted by `scipy.optimize.least_squares`
on their logarithms. The residual of each Table 1 mode is ``ln(f_model /
f_paper)`` for the model mode assigned to it by type (`match_table1`), plus a
penalty ``0.3 (1 − similarity)`` when the assigned mode's type only partly
fits. The fit runs in two stages (suspension / body / axle knobs on modes 1–10;
then frame knobs on modes 11–24), each a differential-evolution search (the
mode types switch discretely, so gradients alone get stuck) followed by a
least-squares polish, then a joint polish; the best point over the whole
table seen anywhere is kept. 78-87 s on the committed file with ``--workers 2``
(and ``OMP_NUM_THREADS=1``) on 2 cores. ``--write`` puts the result into the
TOML file in place (values only; comments are kept). ``--rows`` fits a subset
of Table 1, to ask whether those modes can be matched at all (docs/structure.md).
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import scipy.optimize

from .classify import TABLE1, classify_modes, match_table1
from .eigen import lowest_modes
from .frame import build_structure
from .params import StructureParams, read_structure_params

#: Default engine-mount attach points (vehicle axes, m): engine CG (-0.30, 0, 0.70)
#: plus the Table 3 initial offsets of the default scenario. The rail stations
#: depend on them, so the calibration uses the same points as the default scenario.
DEFAULT_ATTACH_POINTS = {
    "mount1": np.array([-0.907, 0.0, 0.441]),
    "mount2": np.array([-0.22, 0.2096, 0.545]),
    "mount3": np.array([-0.22, -0.2325, 0.545]),
}
#: Passenger-compartment centre of the default scenario [m].
DEFAULT_RESPONSE_POINTS = {"passenger_centre": np.array([-1.50, 0.0, 1.05])}

# (TOML section, key, array index or None, lower bound, upper bound, stage) in SI units.
KNOBS = (
    ("front_axle", "spring_k_vertical_N_per_m", None, 1.5e4, 8.0e4, "A"),
    ("rear_axle", "spring_k_vertical_N_per_m", None, 1.5e4, 8.0e4, "A"),
    ("front_axle", "anti_roll_N_m_per_rad", None, 1.0e3, 5.0e5, "A"),
    ("rear_axle", "anti_roll_N_m_per_rad", None, 1.0e3, 5.0e5, "A"),
    ("front_axle", "tyre_k_vertical_N_per_m", None, 1.5e5, 4.0e5, "A"),
    ("rear_axle", "tyre_k_vertical_N_per_m", None, 1.5e5, 4.0e5, "A"),
    ("front_axle", "tyre_k_lateral_N_per_m", None, 1.0e5, 3.0e6, "A"),
    ("rear_axle", "tyre_k_lateral_N_per_m", None, 1.0e5, 3.0e6, "A"),
    ("front_axle", "tyre_k_longitudinal_N_per_m", None, 1.0e5, 3.0e6, "A"),
    ("rear_axle", "tyre_k_longitudinal_N_per_m", None, 1.0e5, 3.0e6, "A"),
    ("front_axle", "mass_kg", None, 80.0, 180.0, "A"),
    ("rear_axle", "mass_kg", None, 90.0, 200.0, "A"),
    ("front_axle", "radius_of_gyration_m", 0, 0.35, 0.70, "A"),
    ("rear_axle", "radius_of_gyration_m", 0, 0.35, 0.70, "A"),
    ("body", "mount_k_vertical_N_per_m", None, 3.0e5, 1.0e7, "A"),
    ("body", "mount_k_longitudinal_N_per_m", None, 1.0e5, 5.0e6, "A"),
    ("body", "mount_k_lateral_N_per_m", None, 1.0e5, 5.0e6, "A"),
    ("body", "radius_of_gyration_m", 0, 0.45, 0.80, "A"),
    ("body", "radius_of_gyration_m", 1, 0.70, 1.40, "A"),
    ("body", "radius_of_gyration_m", 2, 0.80, 1.50, "A"),
    ("frame.rail_front", "i_y_m4", None, 5.0e-7, 2.0e-5, "B"),
    ("frame.rail_mid", "i_y_m4", None, 5.0e-7, 2.0e-5, "B"),
    ("frame.rail_rear", "i_y_m4", None, 5.0e-7, 2.0e-5, "B"),
    ("frame.rail_front", "j_m4", None, 2.0e-7, 2.0e-5, "B"),
    ("frame.rail_mid", "j_m4", None, 2.0e-7, 2.0e-5, "B"),
    ("frame.rail_rear", "j_m4", None, 2.0e-7, 2.0e-5, "B"),
    ("frame.rail_front", "i_z_m4", None, 2.0e-7, 1.0e-5, "B"),
    ("frame.rail_front", "nsm_kg_per_m", None, 2.0, 60.0, "B"),
    ("frame.rail_rear", "nsm_kg_per_m", None, 2.0, 60.0, "B"),
    ("frame.rail_mid", "nsm_kg_per_m", None, 2.0, 40.0, "B"),
    ("frame.rail_mid", "i_z_m4", None, 2.0e-7, 1.0e-5, "B"),
    ("frame.rail_rear", "i_z_m4", None, 2.0e-7, 1.0e-5, "B"),
)

_FIELD = {  # TOML key -> dataclass attribute
    "spring_k_vertical_N_per_m": "spring_k_vertical", "anti_roll_N_m_per_rad": "anti_roll",
    "tyre_k_vertical_N_per_m": "tyre_k_vertical", "tyre_k_lateral_N_per_m": "tyre_k_lateral",
    "tyre_k_longitudinal_N_per_m": "tyre_k_longitudinal", "mass_kg": "mass",
    "radius_of_gyration_m": "radius_of_gyration", "mount_k_vertical_N_per_m": "mount_k_vertical",
    "mount_k_longitudinal_N_per_m": "mount_k_longitudinal",
    "mount_k_lateral_N_per_m": "mount_k_lateral", "i_y_m4": "i_y", "i_z_m4": "i_z", "j_m4": "j",
    "nsm_kg_per_m": "nsm",
}


def get_knob(p: StructureParams, knob) -> float:
    sec, key, idx = knob[:3]
    obj = _owner(p, sec)
    v = getattr(obj, _FIELD[key])
    return float(v[idx]) if idx is not None else float(v)


def _owner(p, sec):
    obj = p
    for part in sec.split("."):
        obj = getattr(obj, part)
    return obj


def set_knobs(p: StructureParams, values) -> StructureParams:
    """Copy of ``p`` with every `KNOBS` entry set to ``values`` (SI)."""
    for knob, v in zip(KNOBS, values):
        sec, key, idx = knob[:3]
        parts = sec.split(".")
        chain = [p]
        for part in parts:
            chain.append(getattr(chain[-1], part))
        attr = _FIELD[key]
        if idx is None:
            new = replace(chain[-1], **{attr: float(v)})
        else:
            arr = np.array(getattr(chain[-1], attr), float)
            arr[idx] = v
            new = replace(chain[-1], **{attr: arr})
        for parent, part in zip(reversed(chain[:-1]), reversed(parts)):
            new = replace(parent, **{part: new})
        p = new
    return p


def evaluate(p: StructureParams, n_search: int = 40) -> tuple:
    """Model modes, types and the Table 1 assignment for parameters ``p``."""
    fe = build_structure(p, DEFAULT_ATTACH_POINTS, DEFAULT_RESPONSE_POINTS)
    f, phi = lowest_modes(fe.k, fe.m, n_search)
    types = classify_modes(fe, phi)
    return f, types, match_table1(f, types)


def residuals(p: StructureParams, rows=None) -> np.ndarray:
    """ln(f_model / f_paper) per Table 1 row, then 0.3 (1 − type similarity) per row."""
    f, _types, match = evaluate(p)
    rows = range(len(TABLE1)) if rows is None else rows
    r1, r2 = [], []
    for i in rows:
        _, j, s = match[i]
        r1.append(np.log(f[j] / TABLE1[i][2]) if s > 0 else 1.0)
        r2.append(0.3 * (1.0 - s))
    return np.array(r1 + r2)


def _select(r: np.ndarray, rows) -> np.ndarray:
    """The (ln error, type) residual blocks of `residuals` restricted to ``rows`` (None: all)."""
    return r if rows is None else r.reshape(-1, len(TABLE1))[:, rows].ravel()


class _StageCost:
    """Sum of squared residuals with only the ``free`` knobs varied (picklable, for parallel DE)."""

    def __init__(self, p, x_base, free, rows):
        self.p, self.x_base, self.free, self.rows = p, x_base, free, rows

    def point(self, z) -> np.ndarray:
        """All knobs (log values) with the free ones set to ``z``."""
        xx = self.x_base.copy()
        xx[self.free] = z
        return xx

    def residuals(self, z):
        return _select(residuals(set_knobs(self.p, np.exp(self.point(z))), None), self.rows)

    def __call__(self, z):
        return float(np.sum(self.residuals(z) ** 2))


def calibrate(p: StructureParams, max_nfev: int = 60, de_maxiter: int = 25, verbose: bool = True,
              local: float | None = None, popsize: int = 8, workers: int = 1,
              stages: tuple | None = None, only_rows=None) -> StructureParams:
    """Fit `KNOBS` to Table 1. Returns the calibrated parameters.

    Default: two staged global searches and a joint polish (from the priors).
    ``local=F``: one joint differential-evolution search within a factor F of the
    current values (and the global bounds), then the polish — a refinement of an
    earlier calibration. ``stages`` picks the stages instead: "A" (suspension,
    body and axle knobs on modes 1–10) and "B" (frame knobs on modes 11–24)
    are each a DE search and a polish, "AB" a joint polish, "AB*" a joint DE
    search and polish; with ``local`` they search within the factor F. ``only_rows``
    (indices into `TABLE1`) fits those rows alone, e.g. to ask whether some
    modes can be matched at all within the knobs' bounds. ``workers`` > 1
    evaluates each DE generation in parallel processes (deferred updating).
    """
    lo = np.log([k[3] for k in KNOBS])
    hi = np.log([k[4] for k in KNOBS])
    x = np.log(np.clip([max(get_knob(p, k), 1e-9) for k in KNOBS], np.exp(lo) * 1.0001, np.exp(hi) * 0.9999))
    all_stages = {"A": list(range(10)), "B": list(range(10, len(TABLE1))), "AB": None, "AB*": None}
    if stages is None:
        stages = ("A", "B", "AB") if local is None else ("AB*",)
    table_rows = None if only_rows is None else sorted(set(only_rows))  # the "whole table" of this fit
    if table_rows is not None:
        all_stages = {k: table_rows if v is None else [i for i in v if i in table_rows]
                      for k, v in all_stages.items()}
    stages = tuple((name, all_stages[name]) for name in stages if all_stages[name] != [])
    if local is not None:
        lo = np.maximum(lo, x - np.log(local))
        hi = np.minimum(hi, x + np.log(local))

    def table_cost(r_all):
        return float(np.sum(_select(r_all, table_rows) ** 2))

    best = {"cost": table_cost(residuals(set_knobs(p, np.exp(x)))), "x": x.copy()}

    def keep(xx, r_all):  # the best whole-table point seen by any stage
        c = table_cost(r_all)
        if c < best["cost"]:
            best["cost"], best["x"] = c, xx.copy()

    for name, rows in stages:
        free = [i for i, k in enumerate(KNOBS) if k[5] in name.rstrip("*")]
        x = best["x"].copy()
        cost = _StageCost(p, x, free, rows)
        t0 = time.time()
        if name in ("A", "B", "AB*"):
            # mode types switch discretely with the frame sections: a global, derivative-free search first
            de = scipy.optimize.differential_evolution(
                cost, list(zip(lo[free], hi[free])), x0=x[free], popsize=popsize, maxiter=de_maxiter, tol=1e-6,
                seed=1, polish=False, workers=workers, updating="deferred" if workers != 1 else "immediate")
            x[free] = de.x
            keep(x, residuals(set_knobs(p, np.exp(x))))
            if verbose:
                print(f"stage {name} (differential evolution): cost {de.fun / 2:.4g}, {de.nfev} evaluations, "
                      f"{time.time() - t0:.0f} s", file=sys.stderr)
            t0 = time.time()

        def fun(z, cost=cost):
            xx = cost.point(z)
            r_all = residuals(set_knobs(p, np.exp(xx)))  # one solve serves the stage and the bookkeeping
            keep(xx, r_all)
            return _select(r_all, cost.rows)

        sol = scipy.optimize.least_squares(fun, x[free], bounds=(lo[free], hi[free]), diff_step=0.02,
                                           max_nfev=max_nfev, x_scale=1.0)
        if verbose:
            print(f"stage {name}: cost {sol.cost:.4g}, {sol.nfev} evaluations, {time.time() - t0:.0f} s; "
                  f"best full-table cost {best['cost'] / 2:.4g}", file=sys.stderr)
    return set_knobs(p, np.exp(best["x"]))


def _format_value(v) -> str:
    if isinstance(v, np.ndarray):
        return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"
    return f"{v:.4g}" if abs(v) < 1e-3 or abs(v) >= 1e4 else f"{v:.4f}".rstrip("0").rstrip(".")


def write_knobs(path, p: StructureParams) -> None:
    """Rewrite the `KNOBS` values of ``p`` into the TOML at ``path`` (comments kept)."""
    lines = Path(path).read_text().splitlines(keepends=True)
    section = ""
    wanted = {}
    for knob in KNOBS:
        sec, key, idx = knob[:3]
        obj = _owner(p, sec)
        wanted[(sec, key)] = np.asarray(getattr(obj, _FIELD[key]), float) if idx is not None else get_knob(p, knob)
    out = []
    for line in lines:
        m = re.match(r"\s*\[+([^\]]+)\]+", line)
        if m:
            section = m.group(1).strip()
        m = re.match(r"(\s*)([A-Za-z0-9_]+)(\s*=\s*)([^#\n]*?)(\s*)(#.*)?$", line.rstrip("\n"))
        if m and (section, m.group(2)) in wanted:
            v = wanted[(section, m.group(2))]
            comment = m.group(6) or ""
            text = f"{m.group(1)}{m.group(2)}{m.group(3)}{_format_value(v)}"
            line = f"{text:<33} {comment}\n" if comment else text + "\n"
        out.append(line)
    Path(path).write_text("".join(out))


def _rows(text):
    """Paper mode numbers "1,2,3" → indices into `TABLE1` (None: all)."""
    if text is None:
        return None
    numbers = [t[0] for t in TABLE1]
    try:
        return [numbers.index(int(n)) for n in text.split(",")]
    except ValueError:
        raise SystemExit(f"--rows: expected Table 1 mode numbers from {numbers}, got {text!r}") from None


def _stages(text):
    if text is None:
        return None
    names = tuple(text.split(","))
    bad = [n for n in names if n not in ("A", "B", "AB", "AB*")]
    if bad:
        raise SystemExit(f"--stages: expected names from A, B, AB, AB*, got {', '.join(bad)}")
    return names


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m simmount.structure.calibrate", description=__doc__.split("\n")[0])
    ap.add_argument("--structure", default=str(Path(__file__).resolve().parents[2] / "scenarios" / "jeep_structure.toml"))
    ap.add_argument("--write", action="store_true", help="write the calibrated values into the TOML file")
    ap.add_argument("--max-nfev", type=int, default=60, help="function evaluations per least-squares stage")
    ap.add_argument("--de-maxiter", type=int, default=25, help="generations of each global search")
    ap.add_argument("--local", type=float, default=None, metavar="F",
                    help="refine the file's values: one joint search within a factor F of them")
    ap.add_argument("--stages", default=None,
                    help="comma separated: A (suspension), B (frame), AB (joint polish), AB* (joint search); "
                         "default A,B,AB, or AB* with --local")
    ap.add_argument("--rows", default=None, metavar="N,N,...",
                    help="fit only these Table 1 modes (paper mode numbers), e.g. 1,2,3,4,5")
    ap.add_argument("--popsize", type=int, default=8, help="differential-evolution population per knob")
    ap.add_argument("--workers", type=int, default=1, help="parallel processes for the global searches")
    args = ap.parse_args(argv)
    from .report import format_table1, table1_rows

    p = read_structure_params(args.structure)
    p = calibrate(p, args.max_nfev, args.de_maxiter, local=args.local, popsize=args.popsize, workers=args.workers,
                  stages=_stages(args.stages), only_rows=_rows(args.rows))
    fe = build_structure(p, DEFAULT_ATTACH_POINTS, DEFAULT_RESPONSE_POINTS)
    print(format_table1(table1_rows(fe)))
    for knob in KNOBS:
        print(f"{knob[0]}.{knob[1]}" + (f"[{knob[2]}]" if knob[2] is not None else "") + f" = {get_knob(p, knob):.4g}")
    if args.write:
        write_knobs(args.structure, p)
        print(f"written to {args.structure}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
