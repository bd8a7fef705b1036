"""The step rule's error model against Exudyn itself, and the estimate against measured errors.

`step_rule.Scheme` states |δλ|/ω ≈ c (ωh)^p √(1 + (ωh)²) for Exudyn's RK44 and RK67. Here the
pole of each scheme is measured independently: one Exudyn step of ẍ + ω²x = 0 from (1, 0)
and from (0, 1) gives the 2×2 one-step propagator, whose eigenvalue e^{λ_num h} is the
scheme's pole.
"""

from __future__ import annotations

import numpy as np
import pytest

exu = pytest.importorskip("exudyn")

from simmount.modes import coupled_modes  # noqa: E402
from simmount.timedomain import step_rule as sr  # noqa: E402


def _pole(solver: str, wh: float) -> complex:
    """λ_num h of Exudyn's ``solver`` on ẍ + x = 0 with step h = ωh (ω = 1)."""
    import exudyn.itemInterface as eii

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    n = mbs.AddNode(eii.NodeGenericODE2(numberOfODE2Coordinates=1, referenceCoordinates=[0.0],
                                        initialCoordinates=[0.0], initialCoordinates_t=[0.0]))
    mbs.AddObject(eii.ObjectGenericODE2(nodeNumbers=[n], massMatrix=exu.MatrixContainer(np.eye(1)),
                                        stiffnessMatrix=exu.MatrixContainer(np.eye(1))))
    mbs.Assemble()
    prop = np.zeros((2, 2))
    ini = exu.ConfigurationType.Initial
    for j, (x, v) in enumerate(((1.0, 0.0), (0.0, 1.0))):
        mbs.systemData.SetODE2Coordinates([x], configuration=ini)
        mbs.systemData.SetODE2Coordinates_t([v], configuration=ini)
        ss = exu.SimulationSettings()
        ss.solution.file.write = False
        ss.timeIntegration.verboseMode = 0
        ss.timeIntegration.numberOfSteps = 1
        ss.timeIntegration.endTime = wh
        mbs.SolveDynamic(ss, solverType=getattr(exu.DynamicSolverType, solver.upper()))
        prop[:, j] = [mbs.systemData.GetODE2Coordinates()[0], mbs.systemData.GetODE2Coordinates_t()[0]]
    lam = np.linalg.eigvals(prop)
    return np.log(lam[np.argmax(lam.imag)])


@pytest.mark.parametrize("solver", ["rk44", "rk67"])
@pytest.mark.parametrize("wh", [0.2, 0.4, 0.6])
def test_pole_error_model_bounds_exudyn(solver, wh):
    """|λ_num h − i ωh| / ωh, measured, lies within [0.7, 1] of the model's c (ωh)^p √(1 + (ωh)²):
    the model bounds the error (so the step it gives is safe) without overstating it by more
    than 1/0.7 (the coefficients are the largest measured over ωh = 0.2–0.6; the error's own
    higher-order terms lower it as ωh grows)."""
    z = _pole(solver, wh)
    measured = abs(z - 1j * wh) / wh
    model = float(sr.SCHEMES[solver].pole_error(wh))
    assert 0.7 * model <= measured <= model


def test_estimate_bounds_the_measured_error_at_coarser_steps():
    """The rule's estimate e(h) bounds the error Exudyn actually makes, also when the step is
    forced coarser than the rule's: a 2 s sweep 5000 → 6000 rpm of the tests' 24-mode system
    (its 194.4 Hz mode crossed near the end, then ringing), RK67 at 1.0×, 1.3× and 1.6× the
    rule's step, against the exact solver on the same samples (an independent integration of
    the same linear equations; 1/100 of the unbalance keeps the rigid body's geometric
    nonlinearity, 1 % of the passenger response at the full one, out of the comparison). The
    passenger response, dominated by the 194.4 Hz mode, comes within 0.7–0.85 of e(h)
    (measured): the model is not merely conservative; the mount forces stay far below it."""
    from dataclasses import replace

    from test_timedomain_model import UNBALANCE, make_system

    from simmount.timedomain import RunSettings, run
    from simmount.timedomain import crosscheck as xc

    system = make_system()
    u = replace(UNBALANCE, reciprocating_mass=UNBALANCE.reciprocating_mass * 1e-2)
    base = RunSettings(start_rpm=5000.0, stop_rpm=6000.0, duration_s=2.0, solver="rk67", crosscheck=False)
    h0 = base.resolved(coupled_modes(system).freq_hz, 0.003).auto_step_s
    omega = 2 * np.pi * coupled_modes(system).freq_hz
    width = sr.response_width(base.speed_profile(), (2.0,), omega, np.full(omega.shape, 0.003))
    for f in (1.0, 1.3, 1.6):
        h = 2.0 / np.ceil(2.0 / (f * h0))
        a = run(system, u, replace(base, step_s=h), record=False, orders=False).history
        b = run(system, u, replace(base, step_s=h, solver="exact"), record=False, orders=False).history
        est = sr.error_estimate(sr.SCHEMES["rk67"], h, omega, width, 2 * np.pi * 200.0)
        assert xc.rms_rel_error(a.mount_force.reshape(3, -1), b.mount_force.reshape(3, -1)).max() <= est, f
        resp = xc.rms_rel_error(a.response_disp[:, 2], b.response_disp[:, 2]).max()
        assert 0.5 * est <= resp <= est, f
