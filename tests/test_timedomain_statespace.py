"""The state-space reference integration: closed forms and Eq. (14)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from test_timedomain_model import UNBALANCE, make_system

from simmount.assembly import assemble
from simmount.response import unbalance_response
from simmount.timedomain.speed_profile import SpeedProfile
from simmount.timedomain.statespace import (
    _gamma,
    damping_matrix,
    first_order_recursion,
    hermite5,
    initial_state,
    reference_response,
)


def test_gamma_equals_augmented_matrix_exponential():
    """Γ_j = ∫₀ʰ e^{λ(h−s)} s^j/j! ds, j = 0…5: series/recursion vs scipy expm of the 7×7
    augmented matrix (independent); both branches (|λh| < 16 and ≥ 16). The reference is
    taken at unit step, Γ_j(λ, h) = h^{j+1} Γ_j(λh, 1) (substituting s = hσ), so that expm
    works on entries of order one (at h = 1e-4 the raw Γ_5 ~ 1e-27 is below its precision)."""
    # λh from 1e-7 to 4e3 in magnitude: both branches and the switch between them at |λh| = 16
    lam = np.array([-0.01 + 2j, -1 + 1200j, -3 + 400j, -50 + 3000j, -1e-3 + 5j, -2.0 + 0.0j, -9e3 + 3e4j, -2e6 + 0j])
    for h in (1e-4, 5e-4, 2e-3):
        hm = np.zeros((lam.size, 7, 7), complex)
        hm[:, 0, 0] = lam * h
        for j in range(6):
            hm[:, j, j + 1] = 1.0
        ref = np.array([scipy.linalg.expm(x)[0, 1:] for x in hm]) * h ** np.arange(1, 7)
        np.testing.assert_allclose(_gamma(lam, h), ref, rtol=1e-9)


def test_hermite5_reproduces_quintics():
    """The quintic Hermite through (u, u', u'') at both step ends is exact for any polynomial of
    degree ≤ 5 (closed form): its Taylor coefficients on each step equal the polynomial's own,
    re-expanded about the step start; round-off only."""
    rng = np.random.default_rng(5)
    p = rng.normal(size=6)  # u(t) = Σ p_j t^j
    h = 0.3
    t = np.arange(5) * h
    val = lambda t, d: sum(p[j] * np.prod(np.arange(j, j - d, -1)) * t ** (j - d) for j in range(d, 6))
    coef = hermite5(val(t, 0), val(t, 1), val(t, 2), h)
    for k, t0 in enumerate(t[:-1]):
        # Taylor coefficients about t0: u^(j)(t0) / j!
        want = [val(t0, j) / math.factorial(j) for j in range(6)]
        np.testing.assert_allclose([c[k] for c in coef], want, rtol=1e-9, atol=1e-9 * np.abs(p).max())


def test_first_order_recursion_equals_plain_steps():
    """The blocked closed form of w_{k+1} = a w_k + d_k equals the plain loop (an independent
    computation) for lightly and strongly damped rows, over more than one block; 1e-11 of the
    largest value covers the ≤ e^{9.2}-fold growth inside a block times round-off."""
    rng = np.random.default_rng(2)
    h = 5e-4
    lam = np.array([-0.005 + 1200j, -3.7 + 300j, -80 + 9j, -2e4 + 0j, -0.0 + 10j])
    a = np.exp(lam * h)
    k = 9000
    d = rng.normal(size=(lam.size, k)) + 1j * rng.normal(size=(lam.size, k))
    w0 = rng.normal(size=lam.size) + 0j
    want = np.empty_like(d)
    w = w0.copy()
    for j in range(k):
        w = a * w + d[:, j]
        want[:, j] = w
    got = first_order_recursion(a, d, w0)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * np.abs(want).max())


@pytest.mark.parametrize("damping", ["modal", "physical"])
def test_harmonic_start_stays_on_eq14(damping):
    """Started from the harmonic solution at constant speed the reference stays on it:
    mount forces = Re(F e^{2iφ(t)}) of Eq. (14) at every sample. Tolerance 1e-4 of the
    amplitude: the quintic-Hermite input error (Ωh)⁶/46080 is 2e-8 at 190 Hz, h = 5e-4
    (one step per sample), the rest round-off."""
    system = make_system()
    rpm = 5700.0
    p = SpeedProfile.constant(rpm, 0.5)
    mats = assemble(system)
    x0, v0 = initial_state(system, UNBALANCE, p, "harmonic", damping, mats)
    t = np.arange(1001) * 5e-4
    r = reference_response(system, UNBALANCE, p, damping, t, x0, v0, mats=mats)
    defl = np.einsum("mjn,ns->mjs", mats.mount_b, r.x)
    force = np.einsum("mij,mjs->mis", mats.mount_k, defl)
    if damping == "physical":
        force += np.einsum("mij,mjn,ns->mis", mats.mount_c, mats.mount_b, r.v)
    ref = unbalance_response(system, UNBALANCE, [rpm], damping)
    want = (ref.mount_force[..., :1] * np.exp(2j * p.phase(t))[None, None]).real
    assert np.abs(force - want).max() < 1e-4 * np.abs(ref.mount_force).max()


def test_rest_start_undamped_matches_closed_form():
    """From rest, undamped (ζ = 0), constant speed, rigid ground: each mode of the
    6-DOF system follows the closed form ÿ + ω² y = a p cos Ωt, y(0) = ẏ(0) = 0 →
    y = a p (cos Ωt − cos ωt)/(ω² − Ω²). Tolerance 1e-4 of the peak: quintic Hermite
    input error (Ωh)⁶/46080 ≈ 1e-11 at 60 Hz, h = 5e-4, plus round-off."""
    system = make_system().with_rigid_foundation()
    mats = assemble(system)
    # undamped: compare against modal superposition of the exact Duhamel integral
    import dataclasses

    system0 = dataclasses.replace(system, modal_damping_ratio=0.0)
    p = SpeedProfile.constant(1800.0, 0.3)
    t = np.arange(601) * 5e-4
    r = reference_response(system0, UNBALANCE, p, "modal", t, mats=mats)
    from simmount.excitation import engine_load_shape, second_order_force
    from simmount.modes import undamped_modes
    from simmount.response import engine_load

    wn, u = undamped_modes(mats.m, mats.k)
    load = engine_load(system0, engine_load_shape(UNBALANCE))
    om = 2 * 1800 * np.pi / 30
    a = float(second_order_force(UNBALANCE, om / 2))
    # response of ÿ + ω² y = a p cos(Ω t), y(0)=ẏ(0)=0: a p (cos Ωt − cos ωt)/(ω² − Ω²)
    pr = u.T @ load
    y = a * pr[:, None] * (np.cos(om * t)[None] - np.cos(wn[:, None] * t[None])) / (wn[:, None] ** 2 - om**2)
    np.testing.assert_allclose(r.x, u @ y, atol=1e-4 * np.abs(u @ y).max())


def test_damping_matrix_gives_modal_zeta():
    """Uᵀ C_modal U = diag(2ζω) for mass-normalised U (Eq. 14's damping, exact)."""
    system = make_system()
    mats = assemble(system)
    from simmount.modes import undamped_modes

    wn, u = undamped_modes(mats.m, mats.k)
    c = damping_matrix(system, mats, "modal")
    np.testing.assert_allclose(u.T @ c @ u, np.diag(2 * 0.003 * wn), atol=1e-9 * wn.max())
