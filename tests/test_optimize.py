"""Optimiser (Eq. 15): penalties, bounds, constraints by hand, known optima, reproducibility."""

import numpy as np
import pytest

from simmount.model import Engine, Foundation, Mount, MountSystem
from simmount.optimize.constraints import (
    G,
    Limits,
    LoadCase,
    constraint_values,
    exterior_penalty,
    static_mount_deflections,
)
from simmount.optimize.search import global_search, nelder_mead

M, KS, KR, A, B = 200.0, 6.0e4, 2.5e5, 0.4, 0.3


def four_mounts():
    mounts = tuple(
        Mount(f"m{i}", np.array([sx * A, sy * B, 0.0]), np.eye(3), np.array([KS, KS, KR]), np.zeros(3), f"m{i}")
        for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)])
    )
    f = Foundation.rigid_ground([m.name for m in mounts], [m.offset for m in mounts])
    return MountSystem(Engine(M, np.diag([10.0, 25.0, 20.0])), mounts, f)


def test_penalty_zero_inside_and_growing_outside():
    w = {"deflection_m": 1e-4, "compression_strain": 2e-4, "shear_strain": 3e-4}
    inside = {"a/m/deflection_m": (-0.5, 0.0), "a/m/shear_strain": (0.0, 0.0)}
    assert exterior_penalty(inside, w) == 0.0
    # Eq. (15): W (|g| + g) = 2 W g for g > 0, strictly increasing in g
    vals = [exterior_penalty({"a/m/compression_strain": (g, 0.0)}, w) for g in (0.01, 0.1, 1.0)]
    np.testing.assert_allclose(vals, [2 * 2e-4 * g for g in (0.01, 0.1, 1.0)], rtol=1e-14)
    assert vals[0] < vals[1] < vals[2]


def test_static_deflection_and_strain_by_hand():
    s = four_mounts()
    # gravity: each mount carries m g / 4 in compression → δ = m g / (4 k_r)
    d = static_mount_deflections(s, np.array([0, 0, -M * G, 0, 0, 0]))
    np.testing.assert_allclose(d[:, 2], -M * G / (4 * KR), rtol=1e-12)
    np.testing.assert_allclose(d[:, :2], 0.0, atol=1e-15)
    # roll moment M_x: θ = M_x / (4 k_r b²), each mount moves ±θ b vertically
    mx = 300.0
    d = static_mount_deflections(s, np.array([0, 0, 0, mx, 0, 0]))
    np.testing.assert_allclose(np.abs(d[:, 2]), mx / (4 * KR * B**2) * B, rtol=1e-12)
    # strains on a disc d = 0.068, S = 0.5 (h = 0.034 m): ε = δ / h
    lc = LoadCase("g", np.array([0, 0, -1.0]), np.zeros(3))
    g = constraint_values(s, {"m0": (0.5, 0.068)}, [lc], Limits())
    eps = M * G / (4 * KR) / 0.034
    assert g["g/m0/compression_strain"][1] == pytest.approx(eps, rel=1e-12)
    assert g["g/m0/compression_strain"][0] == pytest.approx(eps / 0.20 - 1, rel=1e-12)
    assert g["g/m1/deflection_m"][1] == pytest.approx(M * G / (4 * KR), rel=1e-12)
    assert "g/m1/compression_strain" not in g  # no rubber geometry given for m1


def shifted_quadratic(target):
    t = np.asarray(target)
    return lambda u: float(np.sum((np.asarray(u) - t) ** 2 * np.arange(1, len(t) + 1)))


@pytest.mark.parametrize("target", [[0.3, 0.7, 0.5], [1.0, 0.2, 0.0]])
def test_both_methods_find_a_known_optimum(target):
    # A convex quadratic with its minimum inside the box, and one with the minimum on two bounds
    # (the active-bound case of a constrained design). Tolerance: the searches' xatol of 1e-4.
    fun = shifted_quadratic(target)
    seen = []

    def recorded(u):
        seen.append(np.array(u))
        return fun(u)

    r = nelder_mead(recorded, [0.5, 0.5, 0.5])
    np.testing.assert_allclose(r.x_unit, target, atol=2e-3)
    assert np.all(np.array(seen) >= 0.0) and np.all(np.array(seen) <= 1.0)  # bounds never left
    g = global_search(fun, [0.5, 0.5, 0.5], popsize=8, maxiter=40)
    np.testing.assert_allclose(g.x_unit, target, atol=2e-3)
    assert len(r.history) > 0 and np.all(np.diff(r.history) <= 0)  # best-so-far never rises


def test_global_escapes_a_local_minimum_nelder_mead_keeps():
    # Two wells: a shallow one at u = 0.2 (where Nelder–Mead starts) and the global one at u = 0.8.
    def fun(u):
        x = u[0]
        return float(min((x - 0.2) ** 2 + 0.1, 2 * (x - 0.8) ** 2) + 0.01 * u[1] ** 2)

    nm = nelder_mead(fun, [0.2, 0.5], initial_step=0.05)
    gl = global_search(fun, [0.2, 0.5], popsize=8, maxiter=40)
    assert nm.x_unit[0] == pytest.approx(0.2, abs=1e-2)
    assert gl.x_unit[0] == pytest.approx(0.8, abs=1e-3) and gl.f < nm.f


def test_reproducible():
    fun = shifted_quadratic([0.3, 0.6, 0.1, 0.9])
    a, b = nelder_mead(fun, [0.5] * 4), nelder_mead(fun, [0.5] * 4)
    assert np.array_equal(a.x_unit, b.x_unit) and a.evaluations == b.evaluations
    a, b = global_search(fun, [0.5] * 4, popsize=6, maxiter=10), global_search(fun, [0.5] * 4, popsize=6, maxiter=10)
    assert np.array_equal(a.x_unit, b.x_unit)
