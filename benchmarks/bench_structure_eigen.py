"""Benchmark: lowest 50 modes of the built-in structure, sparse shift-invert vs dense.

Run::

    python benchmarks/bench_structure_eigen.py [--dof 100000] [--repeats 3]

Prints the median wall time of each solve and its ratio to a baseline measured
in the same run (dense LAPACK ``eigh`` of a small model, and shift-invert on that
same small model), so the figures compare across machines. No assertions.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from simmount.structure.calibrate import DEFAULT_ATTACH_POINTS, DEFAULT_RESPONSE_POINTS
from simmount.structure.eigen import lowest_modes
from simmount.structure.frame import build_structure
from simmount.structure.params import read_structure_params

STRUCTURE = Path(__file__).resolve().parents[1] / "scenarios" / "jeep_structure.toml"


def model(params, n_el):
    return build_structure(params.with_elements_per_member(n_el), DEFAULT_ATTACH_POINTS, DEFAULT_RESPONSE_POINTS)


def timed(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--dof", type=int, default=100_000, help="target size of the large model")
    ap.add_argument("--modes", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    params = read_structure_params(STRUCTURE)
    per_el = model(params, 4).n_dof / 4.0
    n_big = max(4, round(args.dof / per_el))

    small = model(params, 8)
    t_dense, (f_dense, _) = timed(lambda: lowest_modes(small.k, small.m, args.modes, method="dense"), args.repeats)
    t_si_small, (f_si, _) = timed(lambda: lowest_modes(small.k, small.m, args.modes, method="shift-invert"),
                                  args.repeats)
    t0 = time.perf_counter()
    big = model(params, n_big)
    t_build = time.perf_counter() - t0
    t_big, (f_big, _) = timed(lambda: lowest_modes(big.k, big.m, args.modes, method="shift-invert"), args.repeats)

    print(f"baseline: {small.n_dof} DOF (8 elements/member), {args.modes} modes")
    print(f"  dense scipy.linalg.eigh      {t_dense:8.3f} s  (1.00)")
    print(f"  sparse shift-invert eigsh    {t_si_small:8.3f} s  ({t_si_small / t_dense:.3f} of dense); "
          f"max |Δf|/f vs dense {np.max(np.abs(f_si[6:] - f_dense[6:]) / f_dense[6:]):.1e}")
    print(f"large: {big.n_dof} DOF ({n_big} elements/member), assembly {t_build:.2f} s")
    print(f"  sparse shift-invert eigsh    {t_big:8.3f} s  ({t_big / t_dense:.1f} x the small dense solve, "
          f"{t_big / t_si_small:.1f} x the small shift-invert); median of {args.repeats}")
    print(f"  f_1 … f_5 [Hz]: {np.round(f_big[:5], 3).tolist()}, f_{args.modes} = {f_big[-1]:.2f} Hz "
          f"(small model: {f_dense[-1]:.2f} Hz)")
    print(f"  target: first {args.modes} modes of a ~100k-DOF model in < 60 s: "
          f"{'met' if t_big < 60 else 'NOT met'} ({t_big:.1f} s)")


if __name__ == "__main__":
    main()
