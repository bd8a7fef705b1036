"""Eqs. (1)–(3), (6)–(7), (11): kinematics and assembly against independent forms."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from simmount.assembly import (
    coupled_mass,
    coupled_stiffness,
    engine_mount_stiffness,
    foundation_coupling_stiffness,
    mount_operators,
)
from simmount.kinematics import mount_point_displacement, transformation_matrix
from tests.conftest import paper_like_system

vec = st.lists(st.floats(-2, 2, allow_nan=False), min_size=3, max_size=3).map(np.array)


@given(vec, vec)
def test_transformation_is_small_rotation_cross_product(r, theta):
    # Eq. (1) corrected (reading notes): x_m = x_cg + θ × r. np.cross is the independent form.
    np.testing.assert_allclose(transformation_matrix(r) @ theta, np.cross(theta, r), atol=1e-12)


def test_eq2_printed_layout():
    # Eq. (2) as printed: [[0, z, -y], [-z, 0, x], [y, -x, 0]].
    x, y, z = 1.0, 2.0, 3.0
    np.testing.assert_array_equal(transformation_matrix([x, y, z]), [[0, z, -y], [-z, 0, x], [y, -x, 0]])


def test_mount_point_displacement_of_pure_rotation():
    # Rotation about z by 0.01 rad moves (1, 0, 0) by (0, 0.01, 0) (first order).
    d = mount_point_displacement(np.zeros(3), np.array([0, 0, 0.01]), np.array([1.0, 0, 0]))
    np.testing.assert_allclose(d, [0, 0.01, 0], atol=1e-15)


def test_eq6_eq7_blocks_equal_energy_form(system):
    # K of Eq. (11) built from Eqs. (6), (7), (9), (10) must equal Σ B_i^T K_i B_i + diag(K_g),
    # the strain energy of the mount deflections x_m − x_mc (an independent derivation).
    b = mount_operators(system)
    n = system.foundation.n_modes
    k_energy = np.zeros((n + 6, n + 6))
    k_energy[:n, :n] = np.diag(system.foundation.modal_stiffness())
    for bi, m in zip(b, system.mounts):
        k_energy += bi.T @ m.stiffness_matrix() @ bi
    k = coupled_stiffness(system)
    # round-off only: entries are sums of a few products of O(1e5..1e7) numbers
    np.testing.assert_allclose(k, k_energy, rtol=1e-12, atol=1e-12 * np.abs(k).max())
    m0 = system.mounts[0]
    ke = engine_mount_stiffness(m0.stiffness_matrix(), m0.offset)
    kmc = foundation_coupling_stiffness(m0.stiffness_matrix(), m0.offset)
    np.testing.assert_allclose(ke[:, :3], kmc, rtol=1e-14)  # Eq. (7) is the first block column of Eq. (6)


def test_mass_matrix_block_diagonal(system):
    # Reading notes: Eq. (11)'s printed mass matrix is garbled; it is block-diag(M_g, M_e).
    m = coupled_mass(system)
    n = system.foundation.n_modes
    assert np.all(m[:n, n:] == 0) and np.all(m[n:, :n] == 0)
    np.testing.assert_array_equal(np.diag(m)[:n], system.foundation.modal_mass)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(0, 30))
def test_matrices_symmetric_and_definite(seed, n_modes):
    # Over random valid inputs: M symmetric positive definite, K symmetric positive semi-definite
    # (positive definite here: three non-collinear mounts and positive foundation frequencies).
    rng = np.random.default_rng(seed)
    s = paper_like_system(n_modes=n_modes, seed=seed)
    mounts = tuple(
        m.with_stiffness(rng.uniform(1e4, 1e6, 3)).with_offset(m.offset + rng.uniform(-0.05, 0.05, 3))
        for m in s.mounts
    )
    s = s.with_mounts(mounts)
    m, k = coupled_mass(s), coupled_stiffness(s)
    np.testing.assert_allclose(m, m.T, rtol=0, atol=0)
    np.testing.assert_allclose(k, k.T, rtol=0, atol=1e-9 * np.abs(k).max())
    assert np.linalg.eigvalsh(m).min() > 0
    # K's smallest eigenvalue may be small but not negative beyond round-off of its largest
    lam = np.linalg.eigvalsh(k)
    assert lam.min() > -1e-10 * lam.max()
