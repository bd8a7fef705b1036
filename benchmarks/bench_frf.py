"""Frequency-domain core speed (issue 2 targets).

1. FRF of the coupled system (6 + 24 DOF) at 2,000 speeds: vectorised Eq. (14)
   (`unbalance_response`, eigen-solution included) vs a per-speed
   `numpy.linalg.solve` loop on the same matrices, measured in the same run.
   Targets: ≥ 30× faster, ≤ 2 ms.
2. The optimiser's inner loop: assemble + eigen + FRF at 81 speeds. Target ≤ 0.5 ms.

Run:  python benchmarks/bench_frf.py [SCENARIO]
Prints medians of repeats (machines here are noisy) and the ratio.
"""

from __future__ import annotations

import sys
import timeit
from pathlib import Path

import numpy as np

from simmount.assembly import assemble
from simmount.excitation import crank_speed, engine_load_shape, excitation_frequency, second_order_force
from simmount.io.scenario import load_scenario
from simmount.modes import undamped_modes
from simmount.response import engine_load, modal_damping_matrix, output_operator, unbalance_response

ROOT = Path(__file__).resolve().parents[1]


def median_time(fn, number, repeat=15) -> float:
    return float(np.median(timeit.repeat(fn, number=number, repeat=repeat)) / number)


def loop_solve(system, unbalance, speed_rpm):
    """Baseline: the same Eq. (14) response by one dense complex solve per speed."""
    mats = assemble(system)
    wn, u = undamped_modes(mats.m, mats.k)
    c = modal_damping_matrix(mats.m, u, wn, np.full(wn.shape, system.modal_damping_ratio))
    out = output_operator(mats)
    load = engine_load(system, engine_load_shape(unbalance))
    amp = second_order_force(unbalance, crank_speed(speed_rpm))
    y = np.empty((out.shape[0], len(speed_rpm)), complex)
    for j, w in enumerate(excitation_frequency(speed_rpm)):
        y[:, j] = out @ np.linalg.solve(mats.k - w**2 * mats.m + 1j * w * c, load * amp[j])
    return y


def main(argv) -> None:
    sc = load_scenario(argv[1] if len(argv) > 1 else ROOT / "scenarios" / "default.toml")
    s, ub = sc.system, sc.unbalance
    print(f"scenario {sc.name}: {s.foundation.n_modes} foundation modes + 6 engine DOF = {s.n_dof} DOF, "
          f"{len(s.mounts)} mounts, {len(s.response_points)} response points")

    rpm = np.linspace(600.0, 6000.0, 2000)
    vec = unbalance_response(s, ub, rpm)
    ref = loop_solve(s, ub, rpm)
    nm = len(s.mounts)
    defl = ref[6 : 6 + 3 * nm].reshape(nm, 3, -1)
    err = np.abs(vec.mount_deflection - defl).max() / np.abs(defl).max()
    t_vec = median_time(lambda: unbalance_response(s, ub, rpm), number=20)
    t_loop = median_time(lambda: loop_solve(s, ub, rpm), number=1, repeat=7)
    print(f"FRF at 2000 speeds: vectorised Eq. 14 {t_vec * 1e3:.3f} ms, per-speed solve loop {t_loop * 1e3:.1f} ms, "
          f"speed-up {t_loop / t_vec:.1f}x (target >= 30x, <= 2 ms); max rel. difference {err:.1e}")

    rpm81 = np.linspace(600.0, 1400.0, 81)

    def inner():
        r = unbalance_response(s, ub, rpm81)
        return r.response_vertical().max()

    t_inner = median_time(inner, number=200)
    print(f"optimiser inner loop (assemble + eigen + FRF at 81 speeds): {t_inner * 1e3:.3f} ms (target <= 0.5 ms)")
    t_asm = median_time(lambda: assemble(s), number=200)
    mats = assemble(s)
    t_eig = median_time(lambda: undamped_modes(mats.m, mats.k), number=200)
    print(f"  of which assemble {t_asm * 1e3:.3f} ms, eigen {t_eig * 1e3:.3f} ms")


if __name__ == "__main__":
    main(sys.argv)
