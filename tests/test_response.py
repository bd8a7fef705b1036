"""Eq. (14) modal superposition against independent solutions; reciprocity; invariance."""

import numpy as np
import pytest

from simmount.assembly import assemble
from simmount.excitation import Unbalance, engine_load_shape, second_order_force
from simmount.model import Engine, Foundation, Mount, MountSystem
from simmount.modes import coupled_modes, undamped_modes
from simmount.response import (
    direct_frf,
    engine_load,
    foundation_response_to_mount_forces,
    harmonic_response,
    modal_damping_matrix,
    modal_frf,
    rigid_foundation_response,
    unbalance_response,
)
from tests.conftest import paper_like_system


def test_modal_superposition_equals_direct_solve_with_equivalent_damping(system):
    # Eq. (14) is exact for C = M U diag(2ζω_n) U^T M; both must agree to round-off (~1e-9 relative
    # allows for the conditioning of K − Ω²M near the 0.3 %-damped resonances).
    mats = assemble(system)
    wn, u = undamped_modes(mats.m, mats.k)
    zeta = np.full(wn.shape, 0.003)
    c = modal_damping_matrix(mats.m, u, wn, zeta)
    load = engine_load(system, [0.3, -0.2, 1.0, 0.05, 0.1, -0.02])
    omega = 2 * np.pi * np.concatenate([np.linspace(1.0, 220.0, 400), wn[:5] / (2 * np.pi)])
    x_modal = modal_frf(np.eye(system.n_dof), u, wn, zeta, load, omega)
    x_direct = direct_frf(mats.m, mats.k, c, load, omega)
    err = np.abs(x_modal - x_direct).max(axis=0) / np.abs(x_direct).max(axis=0)
    assert err.max() < 1e-9


def test_reciprocity_engine_to_passenger(system):
    # Maxwell–Betti: z-displacement of the passenger point per unit vertical force at the engine CG
    # equals the engine CG's z-displacement per unit vertical force at the passenger point.
    omega = 2 * np.pi * np.linspace(5.0, 150.0, 50)
    n = system.foundation.n_modes
    for damping in ("modal", "physical"):
        r1 = harmonic_response(system, engine_load(system, [0, 0, 1.0, 0, 0, 0]), omega, damping=damping)
        load2 = np.zeros(system.n_dof)
        load2[:n] = system.foundation.shape_at("passenger_centre")[2]  # u_c^T f_c, Eq. (11) right side
        r2 = harmonic_response(system, load2, omega, damping=damping)
        # symmetric M, K, C: equal to round-off
        np.testing.assert_allclose(r1.response_disp[0, 2], r2.engine_disp[2], rtol=1e-9)


def _rotation(rx, ry, rz):
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    return (np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]]) @ np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
            @ np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]]))


def transformed(s: MountSystem, rot, shift) -> MountSystem:
    """The same physical system described in axes rotated by ``rot`` and shifted by ``shift``."""
    e = Engine(s.engine.mass, rot @ s.engine.inertia @ rot.T, rot @ s.engine.cg + shift)
    mounts = tuple(
        Mount(m.name, rot @ m.offset, rot @ m.rotation, m.stiffness, m.damping, m.foundation_point) for m in s.mounts
    )
    f = s.foundation
    f2 = Foundation(f.freq_hz, f.modal_mass, f.damping_ratio, f.point_names, f.points @ rot.T + shift,
                    np.einsum("ij,pjk->pik", rot, f.phi), f.mode_names)
    return MountSystem(e, mounts, f2, s.response_points, s.modal_damping_ratio)


def test_invariance_under_rigid_motion_of_the_axes(system):
    rot = _rotation(0.3, -0.7, 1.1)
    s2 = transformed(system, rot, np.array([3.0, -2.0, 0.5]))
    f1, f2 = coupled_modes(system).freq_hz, coupled_modes(s2).freq_hz
    np.testing.assert_allclose(f2, f1, rtol=1e-10)  # eigenvalues of a similar pencil: round-off
    # a load rotated with the axes gives rotated responses and equal force magnitudes
    load6 = np.array([0.2, 0.1, 1.0, 0.0, 0.05, 0.0])
    load6r = np.concatenate([rot @ load6[:3], rot @ load6[3:]])
    omega = 2 * np.pi * np.linspace(5, 150, 40)
    for damping in ("modal", "physical"):
        r1 = harmonic_response(system, engine_load(system, load6), omega, damping=damping)
        r2 = harmonic_response(s2, engine_load(s2, load6r), omega, damping=damping)
        np.testing.assert_allclose(r2.mount_force_magnitude(), r1.mount_force_magnitude(), rtol=1e-8)
        np.testing.assert_allclose(r2.response_disp[0], rot @ r1.response_disp[0], rtol=1e-8,
                                   atol=1e-8 * np.abs(r1.response_disp).max())


def test_eq12_eq13_hand_calculation():
    # Eq. (12) by hand: M_p = 0.5 kg, R = 0.04 m, L = 0.16 m at 3000 rpm: ω = 100π rad/s,
    # F = 4 · 0.5 · (100π)² · 0.04² / 0.16 = 1973.92 N; M_y = l_r F (Eq. 13).
    u = Unbalance(0.5, 0.04, 0.16, 0.07)
    w = 3000 * 2 * np.pi / 60
    assert second_order_force(u, w) == pytest.approx(4 * 0.5 * (100 * np.pi) ** 2 * 0.04**2 / 0.16, rel=1e-14)
    assert second_order_force(u, w) == pytest.approx(1973.92088, rel=1e-8)
    np.testing.assert_array_equal(engine_load_shape(u), [0, 0, 1, 0, 0.07, 0])


def test_unbalance_response_is_linear_in_load_and_scales_with_rpm_squared(system, unbalance):
    # Response at speed n is F(n) × receptance at Ω = 2ω: check against harmonic_response with a unit load.
    rpm = np.array([700.0, 1300.0, 2900.0])
    r = unbalance_response(system, unbalance, rpm)
    unit = harmonic_response(system, engine_load(system, engine_load_shape(unbalance)), 4 * np.pi * rpm / 60)
    amp = second_order_force(unbalance, 2 * np.pi * rpm / 60)
    np.testing.assert_allclose(r.mount_force, unit.mount_force * amp, rtol=1e-12)
    np.testing.assert_allclose(r.freq_hz, rpm / 30.0, rtol=1e-14)  # 2nd order: f = 2 · rpm / 60


def test_rigid_case_matches_coupled_with_infinitely_stiff_foundation(unbalance):
    # Case-1 view: with a foundation 1e4× stiffer than the mounts the coupled response tends to the
    # rigid-ground response whose forces drive the foundation. Residual ~ k_mount/k_foundation.
    s = paper_like_system(n_modes=6)
    f = s.foundation
    stiff = Foundation(f.freq_hz * 100.0, f.modal_mass, f.damping_ratio, f.point_names, f.points, f.phi, f.mode_names)
    s = s.with_foundation(stiff)
    rpm = np.linspace(600, 3000, 25)
    coupled = unbalance_response(s, unbalance, rpm)
    rigid = rigid_foundation_response(s, unbalance, rpm)
    np.testing.assert_allclose(coupled.mount_force_magnitude(), rigid.mount_force_magnitude(), rtol=2e-3)
    np.testing.assert_allclose(np.abs(coupled.response_disp), np.abs(rigid.response_disp), rtol=5e-3,
                               atol=1e-3 * np.abs(rigid.response_disp).max())


def test_foundation_response_to_point_force_closed_form(system):
    # One mount force f at one point on the bare foundation: q_k = φ_k·f / (m_k(ω_k² − Ω² + 2iζω_kΩ)).
    f = system.foundation
    force = np.zeros((3, 3, 1), complex)
    force[1, 2, 0] = 10.0  # 10 N vertical on mount2
    omega = np.array([2 * np.pi * 33.0])
    x = foundation_response_to_mount_forces(system, force, omega)
    phi_m, phi_p = f.shape_at("mount2")[2], f.shape_at("passenger_centre")
    q = phi_m * 10.0 / (f.modal_mass * (f.omega**2 - omega[0] ** 2 + 2j * 0.003 * f.omega * omega[0]))
    np.testing.assert_allclose(x[0, :, 0], phi_p @ q, rtol=1e-12)
