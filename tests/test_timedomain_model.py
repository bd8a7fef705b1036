"""Exudyn model of a MountSystem: linearisation against the core, builders shared
by the other time-domain tests (imported as ``test_timedomain_model``)."""

from __future__ import annotations

import numpy as np
import pytest

from simmount.excitation import Unbalance
from simmount.model import Engine, Foundation, Mount, MountSystem, axis_angle_rotation, inertia_tensor
from simmount.modes import coupled_modes

# Table 1's 16 listed uncoupled frequencies [Hz]; modes 17–23 are not printed, so
# they are spread evenly between mode 16 (47.67 Hz) and mode 24 (194.40 Hz).
TABLE1_HZ = np.array(
    [
        1.72,
        2.39,
        3.39,
        5.01,
        8.49,
        10.18,
        10.28,
        13.97,
        14.42,
        14.79,
        25.34,
        34.88,
        34.88,
        37.89,
        42.38,
        47.67,
    ]
)
PAPER_LIKE_HZ = np.concatenate([TABLE1_HZ, np.linspace(47.67, 194.40, 9)[1:]])

UNBALANCE = Unbalance(reciprocating_mass=0.55, crank_radius=0.044, rod_length=0.150, moment_arm=0.05)


def mounts(damping=(40.0, 40.0, 190.0)):
    """Three inclined mounts at Table 3's initial positions (layout as in the default scenario)."""
    spec = [
        ("mount1", (-0.607, 0.0, -0.259), (0, 1, 0), 10.0),
        ("mount2", (0.080, 0.2096, -0.155), (1, 0, 0), 35.0),
        ("mount3", (0.080, -0.2325, -0.155), (-1, 0, 0), 35.0),
    ]
    k = np.array([5.0e4, 5.0e4, 2.4e5])
    return tuple(
        Mount(n, np.array(r, float), axis_angle_rotation(a, np.radians(d)), k, np.array(damping, float), n)
        for n, r, a, d in spec
    )


def make_system(freq_hz=PAPER_LIKE_HZ, seed=1, zeta=0.003, shape_scale=1.0) -> MountSystem:
    """Paper-like engine and mounts over a synthetic modal foundation (random full-rank shapes)."""
    ms = mounts()
    cg = np.array([-0.3, 0.0, 0.7])
    names = [m.name for m in ms] + ["passenger_centre"]
    pts = np.array([cg + m.offset for m in ms] + [np.array([-1.5, 0.0, 1.05])])
    n = len(freq_hz)
    rng = np.random.default_rng(seed)
    mm = rng.uniform(20.0, 400.0, n)
    phi = shape_scale * rng.normal(0.0, 0.1, (len(names), 3, n))
    f = Foundation(
        np.asarray(freq_hz, float),
        mm,
        np.full(n, zeta),
        tuple(names),
        pts,
        phi,
        tuple(f"synthetic {k + 1}" for k in range(n)),
    )
    eng = Engine(225.0, inertia_tensor(8.51, 24.18, 19.09, 0.54, 5.39, 0.27), cg)
    return MountSystem(eng, ms, f, ("passenger_centre",), zeta)


ex = pytest.importorskip("simmount.timedomain.exudyn_model")
exl = pytest.importorskip("simmount.timedomain.exudyn_linearised")
exs = pytest.importorskip("simmount.timedomain.exudyn_solver")


@pytest.mark.parametrize("damping", ["modal", "physical"])
@pytest.mark.parametrize("n_modes", [0, 9, 24])
def test_linearised_eigenfrequencies_match_core(damping, n_modes):
    """Cross-validation 1: the linearised Exudyn model has the coupled modes of Eq. (11).

    Reference: `coupled_modes` (scipy eigh of Eq. 11). Tolerance 1e-6 relative (the
    issue's); the two share only the `MountSystem`: mounts are Exudyn springs, the
    engine an Exudyn rigid body, the foundation a GenericODE2 in transformed
    coordinates. n_modes = 0 is rigid ground, 9 the smallest foundation the
    interface transformation accepts with three mount points.
    """
    from simmount.timedomain.speed_profile import SpeedProfile

    system = make_system(PAPER_LIKE_HZ[:n_modes]) if n_modes else make_system().with_rigid_foundation()
    model = ex.build_model(system, UNBALANCE, SpeedProfile.constant(3000, 1.0), damping)
    f_exu = exl.linearised_frequencies(model)
    f_core = coupled_modes(system).freq_hz
    assert f_exu.shape == f_core.shape
    np.testing.assert_allclose(f_exu, f_core, rtol=1e-6)


def test_too_few_modes_for_interface_is_a_clear_error():
    """Fewer modes than 3 × mount points cannot carry the exact interface transformation."""
    from simmount.errors import SimulationError
    from simmount.timedomain.speed_profile import SpeedProfile

    with pytest.raises(SimulationError, match="independent mode-shape rows"):
        ex.build_model(make_system(PAPER_LIKE_HZ[:5]), UNBALANCE, SpeedProfile.constant(3000, 1.0))


def test_interface_transform_is_exact():
    """Φ_b T = [I, 0] (the interface nodes carry the physical mount-point displacements)."""
    rng = np.random.default_rng(3)
    phi_b = rng.normal(size=(9, 24))
    t = ex._interface_transform(phi_b)
    np.testing.assert_allclose(phi_b @ t, np.hstack([np.eye(9), np.zeros((9, 15))]), atol=1e-12)
    assert np.linalg.cond(t) < 1e6


@pytest.mark.parametrize("damping", ["modal", "physical"])
def test_equation_accelerations_equal_exudyn_accelerations(damping):
    """The response accelerations evaluated from the foundation's equation of motion
    ("equation", the default) equal Exudyn's own end-of-step accelerations
    ("exudyn") sample by sample — same states, same rows; 1e-9 of the peak covers
    the different floating-point order of operations. Likewise the mount deflections
    derived from the coordinates and Exudyn's connector displacements."""
    from simmount.timedomain.speed_profile import SpeedProfile

    system = make_system()
    prof = SpeedProfile.linear(2000, 5000, 0.3)
    out = {}
    for acc in ("equation", "exudyn"):
        model = ex.build_model(system, UNBALANCE, prof, damping, accelerations=acc)
        cs = exs.ChunkSolver(model, "rk44", 2.5e-4, 1)
        cs.solve(0.3)
        out[acc] = cs.read(first=True)
    np.testing.assert_array_equal(out["equation"]["z_f"], out["exudyn"]["z_f"])  # same trajectory
    a, b = out["equation"]["z_f_tt"], out["exudyn"]["z_f_tt"]
    assert np.abs(b).max() > 0
    np.testing.assert_allclose(a, b, atol=1e-9 * np.abs(b).max())
    # the mount deflections derived from the coordinates (rotation vector, Rodrigues) equal the
    # connectors' own Displacement outputs: 1e-12 of the peak is round-off of the two kinematics
    d, de = out["exudyn"]["deflection"], out["exudyn"]["deflection_exudyn"]
    assert np.abs(de).max() > 0
    np.testing.assert_allclose(d, de, atol=1e-12 * np.abs(de).max())


def test_rotation_parametrisation_does_not_matter(monkeypatch):
    """The rotation-vector engine node (used, its θ stepped as θ̇ = ω) and Tait–Bryan angles
    (exact kinematics, ~2× the cost) give the same mount-force history: within 2e-5 of the peak
    (measured 4e-6 in this start from rest: the first-order kinematics err by ~θ ≈ 1e-5 rad
    relative). On the Tait–Bryan model Exudyn's own
    ComputeODE2Eigenvalues agrees with `linearised_frequencies` (1e-6), the linearisation the
    run's eigen check uses."""
    from simmount.timedomain.speed_profile import SpeedProfile

    system = make_system()
    prof = SpeedProfile.linear(2000, 5000, 0.3)
    forces = {}
    for node in ("NodeRigidBodyRotVecLG", "NodeRigidBodyRxyz"):
        monkeypatch.setattr(ex, "ENGINE_NODE", node)
        model = ex.build_model(system, UNBALANCE, prof, "physical")
        if node == "NodeRigidBodyRxyz":
            own = np.sort(np.sqrt(np.abs(model.mbs.ComputeODE2Eigenvalues()[0])) / (2 * np.pi))
            np.testing.assert_allclose(exl.linearised_frequencies(model), own, rtol=1e-6)
        cs = exs.ChunkSolver(model, "rk67", 2.5e-4, 1)
        cs.solve(0.3)
        forces[node] = cs.read()["force"]
    a, b = forces.values()
    np.testing.assert_allclose(a, b, atol=2e-5 * np.abs(b).max())


@pytest.mark.parametrize("scale", [1e-2, 1e-4])
def test_small_rotations_are_kept(scale):
    """A run at 1/100 and 1/10,000 of the unbalance (engine rotations ~1e-7 and 1e-9 rad) is the
    same linear problem scaled: the history check against the state-space reference stays at
    the full amplitude's level, ≤ 5e-3 (the history check's tolerance; measured ~1e-4 at every
    scale). Exudyn's Lie-group update of this node lost such rotations (18 % and 21 %)."""
    from dataclasses import replace

    from simmount.timedomain import RunSettings, run

    u = replace(UNBALANCE, reciprocating_mass=UNBALANCE.reciprocating_mass * scale)
    st = RunSettings(start_rpm=5000.0, stop_rpm=6000.0, duration_s=2.0)
    r = run(make_system(), u, st, record=False, orders=False)
    assert r.crosscheck["history_rms_rel_err"] <= 5e-3
