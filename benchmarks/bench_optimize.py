"""Optimiser cost (issue 5 targets).

* one Eq. (15) evaluation (design → system → constraints → eigen → |RZ| over
  600–1400 rpm + resonance speeds): target ≤ 1 ms; printed beside a naive evaluation
  of the same objective by a per-speed dense solve, measured in the same run;
* each case with Nelder–Mead: target ≤ 60 s;
* the global option (differential evolution + polish) beside Nelder–Mead on case 2.

Run:  python benchmarks/bench_optimize.py [SCENARIO] [--no-global]
"""

from __future__ import annotations

import sys
import time
import timeit
from pathlib import Path

import numpy as np

from simmount.assembly import assemble
from simmount.excitation import crank_speed, engine_load_shape, excitation_frequency, second_order_force
from simmount.io.scenario import load_scenario
from simmount.modes import undamped_modes
from simmount.optimize.cases import run_case
from simmount.optimize.objective import evaluate
from simmount.optimize.problem import build_problem
from simmount.optimize.variables import apply_design
from simmount.response import engine_load, modal_damping_matrix

ROOT = Path(__file__).resolve().parents[1]


def naive_rz_max(problem, x) -> float:
    """Baseline: the same |RZ|max on the grid by one dense complex solve per speed."""
    s = apply_design(problem.space, problem.system, x)
    mats = assemble(s)
    wn, u = undamped_modes(mats.m, mats.k)
    c = modal_damping_matrix(mats.m, u, wn, np.full(wn.shape, s.modal_damping_ratio))
    load = engine_load(s, engine_load_shape(problem.unbalance))
    row = mats.response_phi[s.response_points.index(problem.response_point), 2]
    amp = second_order_force(problem.unbalance, crank_speed(problem.speed_rpm))
    z = [row @ np.linalg.solve(mats.k - w**2 * mats.m + 1j * w * c, load * a)
         for w, a in zip(excitation_frequency(problem.speed_rpm), amp)]
    return float(np.abs(z).max())


def main(argv) -> None:
    args = [a for a in argv[1:] if not a.startswith("--")]
    sc = load_scenario(args[0] if args else ROOT / "scenarios" / "default.toml")
    p = build_problem(sc, 2)
    x0 = p.space.initial
    t_eval = float(np.median(timeit.repeat(lambda: evaluate(p, x0), number=50, repeat=11)) / 50)
    t_naive = float(np.median(timeit.repeat(lambda: naive_rz_max(p, x0), number=5, repeat=7)) / 5)
    print(f"Eq. 15 evaluation: {t_eval * 1e3:.3f} ms (target <= 1 ms); naive per-speed solve of |RZ| alone "
          f"{t_naive * 1e3:.2f} ms; ratio {t_naive / t_eval:.1f}x")
    walls = {}
    for case in (1, 2, 3):
        t0 = time.perf_counter()
        _, r = run_case(sc, case)
        walls[case] = time.perf_counter() - t0
        print(f"case {case} Nelder-Mead: {walls[case]:.1f} s wall (target <= 60 s), {r.evaluations} evaluations, "
              f"reduction {r.reduction_pct:.1f} %, feasible {r.feasible}")
    if "--no-global" not in argv:
        t0 = time.perf_counter()
        _, g = run_case(sc, 2, "global")
        tg = time.perf_counter() - t0
        print(f"case 2 global (DE + polish): {tg:.1f} s wall, {g.evaluations} evaluations, reduction "
              f"{g.reduction_pct:.1f} % — {tg / walls[2]:.1f}x the Nelder-Mead cost")


if __name__ == "__main__":
    main(sys.argv)
