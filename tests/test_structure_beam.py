"""3D Euler–Bernoulli beam element against closed-form results.

References: Blevins, *Formulas for Natural Frequency and Mode Shape* (1979),
Table 8-1 (bending of uniform beams), Table 8-16 / 8-19 (axial and torsional
modes); Gere & Timoshenko, *Mechanics of Materials*, cantilever tip
deflection P L^3 / (3 E I).
"""

import numpy as np
import pytest
import scipy.linalg

from simmount.structure.beam import BeamSection, assemble_beams, element_rotation, local_matrices

# A steel tube-like section with distinct inertias so that planes cannot be confused.
SEC = BeamSection(area=1.2e-3, i_y=3.0e-6, i_z=1.0e-6, j=2.0e-6, e=2.1e11, g=8.1e10, rho=7850.0)
L = 2.0


def line_model(n_el, direction=(1.0, 0.0, 0.0), sec=SEC, length=L):
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    nodes = np.outer(np.linspace(0, length, n_el + 1), d)
    el = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])
    k, m = assemble_beams(nodes, el, [sec] * n_el, 6 * (n_el + 1))
    return nodes, k.toarray(), m.toarray()


def modes(k, m, fixed):
    free = np.setdiff1d(np.arange(k.shape[0]), fixed)
    lam, v = scipy.linalg.eigh(k[np.ix_(free, free)], m[np.ix_(free, free)])
    return np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi), v, free


def planar(k, m, dofs_per_node, n_nodes):
    """Restrict to one bending plane: keep only the listed DOFs of every node."""
    keep = np.concatenate([6 * i + np.asarray(dofs_per_node) for i in range(n_nodes)])
    return k[np.ix_(keep, keep)], m[np.ix_(keep, keep)]


#: (translation, rotation) DOFs of the two bending planes and their EI
PLANES = (((2, 4), SEC.e * SEC.i_y), ((1, 5), SEC.e * SEC.i_z))


def test_simply_supported_bending_closed_form():
    # Blevins Table 8-1, pinned–pinned: f_n = n² π / (2 L²) √(EI/(ρA)).
    n_el = 20
    _nodes, k, m = line_model(n_el)
    for dofs, ei in PLANES:
        kp, mp = planar(k, m, dofs, n_el + 1)
        # planar DOFs per node: (w, θ); pin the end translations
        f, _, _ = modes(kp, mp, [0, 2 * n_el])
        exact = np.array([n**2 * np.pi / (2 * L**2) * np.sqrt(ei / (SEC.rho * SEC.area)) for n in (1, 2, 3)])
        # 20 cubic Hermite elements: frequency error O((n h / L)^4) < 1e-4 for n ≤ 3
        np.testing.assert_allclose(f[:3], exact, rtol=1e-4)


def test_free_free_bending_closed_form():
    # Blevins Table 8-1, free–free: (βL) = 4.73004, 7.85320, 10.99561; f = (βL)² / (2π L²) √(EI/(ρA)).
    n_el = 24
    _nodes, k, m = line_model(n_el)
    f_all, _, _ = modes(k, m, [])
    assert np.all(f_all[:6] < 1e-3 * f_all[6])  # six rigid-body modes of the free 3D beam
    beta = np.array([4.73004, 7.85320, 10.99561])
    for dofs, ei in PLANES:
        kp, mp = planar(k, m, dofs, n_el + 1)
        f, _, _ = modes(kp, mp, [])
        exact = beta**2 / (2 * np.pi * L**2) * np.sqrt(ei / (SEC.rho * SEC.area))
        # two planar rigid modes first; same O(h^4) argument as above, 24 elements
        np.testing.assert_allclose(f[2:5], exact, rtol=2e-4)


@pytest.mark.parametrize("direction", [(1, 0, 0), (0, 1, 0), (0.3, -0.5, 0.8)])
def test_cantilever_tip_deflection_any_orientation(direction):
    # Gere & Timoshenko: δ = P L³ / (3 E I). Hermite cubics are exact for a
    # point load (the exact deflection is cubic), so the tolerance is round-off.
    nodes, k, _m = line_model(3, direction)
    lam = element_rotation(nodes[0], nodes[-1])
    fixed = np.arange(6)
    free = np.setdiff1d(np.arange(k.shape[0]), fixed)
    for axis, inertia in ((1, SEC.i_z), (2, SEC.i_y)):
        p = lam[axis]  # unit load along local y or z, in global axes
        rhs = np.zeros(k.shape[0])
        rhs[-6:-3] = p
        x = np.zeros(k.shape[0])
        x[free] = np.linalg.solve(k[np.ix_(free, free)], rhs[free])
        tip = x[-6:-3] @ p
        assert tip == pytest.approx(L**3 / (3 * SEC.e * inertia), rel=1e-9)


def test_axial_and_torsional_modes_fixed_free():
    # Blevins Tables 8-16 / 8-19, fixed–free rod: f_n = (2n − 1)/(4L) c with
    # c = √(E/ρ) (axial) and √(G J /(ρ I_p)) (torsion); a circular tube has J = I_p.
    tube = BeamSection(area=1.0e-3, i_y=2.0e-6, i_z=2.0e-6, j=4.0e-6)
    n_el = 40
    _nodes, k, m = line_model(n_el, sec=tube)
    # clamp node 0; keep only axial (u) and torsion (θx) DOFs to separate the families
    keep_u = np.arange(6, 6 * (n_el + 1), 6)
    keep_t = keep_u + 3
    for keep, c in ((keep_u, np.sqrt(tube.e / tube.rho)),
                    (keep_t, np.sqrt(tube.g * tube.j / (tube.rho * (tube.i_y + tube.i_z))))):
        lam = scipy.linalg.eigh(k[np.ix_(keep, keep)], m[np.ix_(keep, keep)], eigvals_only=True)
        f = np.sqrt(lam[:3]) / (2 * np.pi)
        exact = np.array([(2 * n - 1) / (4 * L) * c for n in (1, 2, 3)])
        # linear elements with consistent mass over-estimate by ≈ (k h)² / 24, which is
        # 1.6e-3 for n = 3 (k = 5π/(2L), h = L/40); 2e-3 bounds it
        np.testing.assert_allclose(f, exact, rtol=2e-3)


def test_bending_frequency_converges_at_fourth_order():
    # Cubic Hermite + consistent mass: frequency error ∝ h^4 (Strang & Fix, §6.3).
    exact = 4 * np.pi / (2 * L**2) * np.sqrt(SEC.e * SEC.i_z / (SEC.rho * SEC.area))  # n = 2, pinned–pinned
    errs = []
    ns = (4, 8, 16)
    for n_el in ns:
        _nodes, k, m = line_model(n_el)
        kp, mp = planar(k, m, (1, 5), n_el + 1)
        f, _, _ = modes(kp, mp, [0, 2 * n_el])
        errs.append(abs(f[1] - exact) / exact)
    rate = np.polyfit(np.log(ns), np.log(errs), 1)[0]
    # theory −4; −3.5 allows for the pre-asymptotic coarse mesh
    assert rate < -3.5


def test_element_mass_is_conserved():
    # translational mass of one element = (ρA + nsm) L, in each direction
    sec = BeamSection(1e-3, 1e-6, 2e-6, 1.5e-6, nsm=5.0)
    k, m = local_matrices(0.7, sec)
    for d in range(3):
        e = np.zeros(12)
        e[[d, 6 + d]] = 1.0
        assert e @ m @ e == pytest.approx(sec.mass_per_length * 0.7, rel=1e-12)
    # rigid translation and rotation are stress free
    e = np.zeros(12)
    e[[2, 8]] = 1.0
    assert np.allclose(k @ e, 0.0)


def test_batched_assembly_equals_element_by_element():
    """assemble_beams (all elements at once) against global_matrices, one element at a time,
    for members in every orientation, including near-vertical ones (other reference axis)."""
    import scipy.sparse as sp

    from simmount.structure.beam import global_matrices

    rng = np.random.default_rng(3)
    nodes = rng.normal(size=(7, 3))
    nodes[6] = nodes[5] + np.array([0.01, 0.0, 1.0])  # near-vertical member
    elements = np.array([(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (0, 6)])
    secs = [BeamSection(1e-3 * (1 + i), 2e-6 * (1 + i), 1e-6, 3e-6, nsm=2.0 * i) for i in range(len(elements))]
    n = 6 * len(nodes)
    k, m = assemble_beams(nodes, elements, secs, n)
    k_ref, m_ref = np.zeros((n, n)), np.zeros((n, n))
    for (a, b), sec in zip(elements, secs):
        ke, me = global_matrices(nodes[a], nodes[b], sec)
        d = np.concatenate([6 * a + np.arange(6), 6 * b + np.arange(6)])
        k_ref[np.ix_(d, d)] += ke
        m_ref[np.ix_(d, d)] += me
    assert sp.issparse(k)
    # same arithmetic up to summation order: round-off relative to the largest entry
    assert np.abs(k.toarray() - k_ref).max() <= 1e-12 * np.abs(k_ref).max()
    assert np.abs(m.toarray() - m_ref).max() <= 1e-12 * np.abs(m_ref).max()
