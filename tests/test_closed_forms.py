"""Analytic references: a symmetric layout and the single-DOF isolator."""

import numpy as np
import pytest

from simmount.model import Engine, Foundation, Mount, MountSystem
from simmount.modes import coupled_modes, engine_rigid_modes
from simmount.response import engine_load, force_transmissibility, harmonic_response

M, IXX, IYY, IZZ = 200.0, 10.0, 25.0, 20.0
A, B = 0.4, 0.3            # mounts at (±A, ±B, 0): in the CG plane, so no translation-rotation coupling
KS, KR = 6.0e4, 2.5e5      # shear, compression [N/m]


def symmetric_system(c=(0.0, 0.0, 0.0)):
    mounts = tuple(
        Mount(f"m{i}", np.array([sx * A, sy * B, 0.0]), np.eye(3), np.array([KS, KS, KR]), np.array(c, float), f"m{i}")
        for i, (sx, sy) in enumerate([(1, 1), (1, -1), (-1, 1), (-1, -1)])
    )
    f = Foundation.rigid_ground([m.name for m in mounts], [m.offset for m in mounts])
    return MountSystem(Engine(M, np.diag([IXX, IYY, IZZ])), mounts, f)


def analytic_frequencies_hz():
    # Four identical mounts at (±a, ±b, 0) with vertical compression axes (e.g. Harris' Shock and
    # Vibration Handbook, ch. "Vibration isolation": decoupled modes of a symmetric mounting):
    w2 = {
        "x": 4 * KS / M, "y": 4 * KS / M, "z": 4 * KR / M,
        "roll": 4 * KR * B**2 / IXX, "pitch": 4 * KR * A**2 / IYY, "yaw": 4 * KS * (A**2 + B**2) / IZZ,
    }
    return {k: np.sqrt(v) / (2 * np.pi) for k, v in w2.items()}


def test_symmetric_layout_frequencies():
    modes = engine_rigid_modes(symmetric_system())
    expected = np.sort(list(analytic_frequencies_hz().values()))
    # x and y are a double root; eigh on a 6×6 is accurate to round-off
    np.testing.assert_allclose(modes.freq_hz, expected, rtol=1e-10)


def test_decoupled_layout_has_pure_energy_shares():
    modes = engine_rigid_modes(symmetric_system())
    f = analytic_frequencies_hz()
    for name in ("z", "roll", "pitch", "yaw"):
        r = int(np.argmin(np.abs(modes.freq_hz - f[name])))
        j = ("x", "y", "z", "roll", "pitch", "yaw").index(name)
        # a decoupled mode puts all kinetic energy in one DOF: 100 % up to round-off
        assert modes.energy[r, j] == pytest.approx(1.0, abs=1e-10)
    # the x/y pair is degenerate: any combination is a mode, but together they hold only x and y
    xy = np.argsort(np.abs(modes.freq_hz - f["x"]))[:2]
    assert modes.energy[xy][:, :2].sum() == pytest.approx(2.0, abs=1e-10)


def test_coupled_with_stiff_foundation_tends_to_rigid():
    # A foundation mode 1000× stiffer than the mounts barely moves: the engine frequencies approach
    # the rigid-ground ones (relative shift of order k_mount / k_foundation ≈ 1e-4).
    s = symmetric_system()
    names = [m.name for m in s.mounts]
    phi = np.zeros((4, 3, 1))
    phi[:, 2, 0] = 1.0
    f = Foundation(np.array([500.0]), np.array([2000.0]), np.array([0.0]), tuple(names),
                   np.array([m.offset for m in s.mounts]), phi)
    cm = coupled_modes(s.with_foundation(f))
    np.testing.assert_allclose(cm.freq_hz[:6], engine_rigid_modes(s).freq_hz, rtol=5e-3)


@pytest.mark.parametrize("zeta_c", [0.02, 0.2])
def test_single_dof_transmissibility_physical(zeta_c):
    # Vertical force at the CG of the symmetric layout excites bounce only: a 1-DOF isolator with
    # k = 4 k_r, c = 4 c_r. Force transmissibility (stiffness + damper force) is
    # T = |k + iΩc| / |k − Ω² m + iΩc| (e.g. Rao, Mechanical Vibrations, Eq. 9.95).
    k = 4 * KR
    c = 2 * zeta_c * np.sqrt(k * M)
    s = symmetric_system(c=(0.0, 0.0, c / 4))
    freq = np.linspace(0.5, 40.0, 200)
    w = 2 * np.pi * freq
    t_exact = np.abs(k + 1j * w * c) / np.abs(k - w**2 * M + 1j * w * c)
    r = harmonic_response(s, engine_load(s, [0, 0, 1.0, 0, 0, 0]), w, damping="physical")
    t_total = np.abs(r.mount_force[:, 2, :].sum(axis=0))
    # direct solve of a 6×6: round-off only
    np.testing.assert_allclose(t_total, t_exact, rtol=1e-9)


def test_single_dof_transmissibility_modal():
    # Eq. (14) + Eq. (3) (stiffness force only): T = ω_n² / |ω_n² − Ω² + 2iζω_nΩ| for bounce.
    s = symmetric_system()
    zeta = s.modal_damping_ratio
    wn = np.sqrt(4 * KR / M)
    freq = np.linspace(0.5, 40.0, 200)
    w = 2 * np.pi * freq
    t_exact = wn**2 / np.abs(wn**2 - w**2 + 2j * zeta * wn * w)
    t = force_transmissibility(s, freq).sum(axis=0) / 1.0  # each mount carries 1/4 of it, in phase
    np.testing.assert_allclose(t, t_exact, rtol=1e-9)
