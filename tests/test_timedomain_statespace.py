"""The state-space reference integration: closed forms and Eq. (14)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from test_timedomain_model import UNBALANCE, make_system

from simmount.assembly import assemble
from simmount.response import unbalance_response
from simmount.timedomain.speed_profile import SpeedProfile
from simmount.timedomain.statespace import _gamma, damping_matrix, initial_state, reference_response


def test_gamma_equals_augmented_matrix_exponential():
    """Γ_j = ∫₀ʰ e^{λ(h−s)} s^j/j! ds: series/recursion vs scipy expm of the 5×5
    augmented matrix (independent); both branches (|λh| < 1 and ≥ 1)."""
    lam = np.array([-0.01 + 2j, -1 + 1200j, -3 + 400j, -50 + 3000j, -1e-3 + 5j, -2.0 + 0.0j])
    for h in (1e-4, 5e-4, 2e-3):
        hm = np.zeros((lam.size, 5, 5), complex)
        hm[:, 0, 0] = lam
        hm[:, 0, 1] = hm[:, 1, 2] = hm[:, 2, 3] = hm[:, 3, 4] = 1.0
        ref = np.array([scipy.linalg.expm(x * h)[0, 1:] for x in hm])
        np.testing.assert_allclose(_gamma(lam, h), ref, rtol=1e-9)


@pytest.mark.parametrize("damping", ["modal", "physical"])
def test_harmonic_start_stays_on_eq14(damping):
    """Started from the harmonic solution at constant speed the reference stays on it:
    mount forces = Re(F e^{2iφ(t)}) of Eq. (14) at every sample. Tolerance 1e-4 of the
    amplitude: the cubic-Hermite input error (Ωh)⁴/384 is 2e-5 at 190 Hz, h = 2.5e-4."""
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
    y = a p (cos Ωt − cos ωt)/(ω² − Ω²). Tolerance 1e-4 of the peak: Hermite input
    error (Ωh)⁴/384 ≈ 1e-8 at 60 Hz, h = 2.5e-4, plus round-off."""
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
