"""Batched Eq. (15) against the scalar path, member by member.

Reference: `objective.evaluate` (designs) and the dataclass model built sample by sample
(`study.model.system_for_sample` → `constraint_values`, `response_amplitude`,
`unbalance_response`, `coupled_modes`). Tolerance 1e-10 relative: both paths solve the same
eigenproblem, the scalar one with LAPACK's generalized driver (sygvd), the batched one
with Cholesky + syevd; on these well-conditioned 30-DOF systems the results agree to a
few 1e-14, and nothing else differs but the order of floating-point sums.

The study's |RZ|max and peak forces are refined peaks (`simmount.study.batched_peaks`); their
reference is the scalar peak finder (`simmount.response_peaks`) on the dataclass model.
"""

from pathlib import Path

import numpy as np
import pytest

from simmount.io.scenario import load_scenario
from simmount.modes import coupled_modes
from simmount.optimize.constraints import constraint_values, exterior_penalty
from simmount.optimize.objective import evaluate, response_amplitude
from simmount.optimize.population import evaluate_designs
from simmount.optimize.problem import build_problem
from simmount.response_peaks import response_peaks
from simmount.study.model import study_model, system_for_sample
from simmount.study.outputs import evaluate_outputs
from simmount.study.sampling import monte_carlo

ROOT = Path(__file__).resolve().parents[1]
RTOL = 1e-10


@pytest.fixture(scope="module")
def sc():
    return load_scenario(ROOT / "scenarios" / "default.toml")


@pytest.mark.parametrize("case", [1, 2, 3])
def test_population_matches_scalar_evaluate(sc, case):
    p = build_problem(sc, case)
    rng = np.random.default_rng(case)
    x = p.space.from_unit(rng.uniform(size=(40, p.space.n)))
    x[0] = p.space.initial
    ref = np.array([evaluate(p, xi).total for xi in x])
    np.testing.assert_allclose(evaluate_designs(p, x), ref, rtol=RTOL, atol=0)


def test_tolerance_samples_match_the_dataclass_model(sc):
    problem = build_problem(sc, 2)
    inputs = sc.study.random_inputs()
    model = study_model(sc, inputs, problem, None, 12)
    outputs = ("rz_max_m", "peak_force_N", "coupled_freq_hz", "constraint_g", "penalty_m", "objective_m")
    values = monte_carlo(inputs, seed=11, start=0, stop=12)
    got = evaluate_outputs(model, values, outputs)
    assert got["valid"].all()
    for b, v in enumerate(values):
        s, unb, geom, _ = system_for_sample(sc, inputs, v)
        design = {n: geom[n] for n in problem.space.mount_names}
        g = constraint_values(s, design, problem.load_cases, problem.limits)
        pk = response_peaks(s, unb.order_loads(), problem.speed_rpm)
        rz = pk.response_disp_m[problem.response_point].value
        f = [pk.mount_force_N[m].value for m in s.mount_names]
        pen = exterior_penalty(g, problem.weights)
        # refined peaks: the batched zoom stops when the parabola through its best samples promises
        # < 1e-6 more, the scalar one at a 1e-3 rpm bracket; both converge to a few 1e-6 of the top
        np.testing.assert_allclose(got["rz_max_m"][b], rz, rtol=1e-5)
        np.testing.assert_allclose(got["peak_force_N"][b], f, rtol=1e-5)
        # and the refined peak is never below what the grid and resonance speeds alone give
        assert got["rz_max_m"][b] >= response_amplitude(s, unb, problem.speed_rpm, problem.response_point)[1].max()
        np.testing.assert_allclose(got["coupled_freq_hz"][b], coupled_modes(s).freq_hz[:12], rtol=RTOL)
        np.testing.assert_allclose(got["constraint_g"][b], [gi for gi, _ in g.values()], rtol=RTOL, atol=1e-13)
        np.testing.assert_allclose(got["objective_m"][b], rz + pen, rtol=1e-5)  # as |RZ|max above


def test_nominal_sample_is_the_scenario(sc):
    """Every input at its nominal value reproduces `objective.evaluate`'s penalty at the initial design,
    with the scenario's refined |RZ|max (the optimiser's own |RZ| is the max over grid and resonance
    speeds, unrefined)."""
    problem = build_problem(sc, 2)
    inputs = sc.study.random_inputs()
    model = study_model(sc, inputs, problem, None, 12)
    got = evaluate_outputs(model, np.array([[i.nominal for i in inputs]]), ("objective_m", "penalty_m", "rz_max_m"))
    e = evaluate(problem, problem.space.initial)
    np.testing.assert_allclose(got["penalty_m"][0], e.penalty, rtol=RTOL, atol=1e-20)
    rz = response_peaks(sc.system, sc.excitation.order_loads(), problem.speed_rpm).response_disp_m[
        problem.response_point].value
    np.testing.assert_allclose(got["rz_max_m"][0], rz, rtol=1e-5)  # refined peaks, as above
    np.testing.assert_allclose(got["objective_m"][0], got["rz_max_m"][0] + got["penalty_m"][0], rtol=1e-12)


def test_unphysical_samples_are_flagged_not_evaluated(sc):
    inputs = tuple(i for i in sc.study.random_inputs() if i.field == "engine.mass_kg")
    model = study_model(sc, inputs, build_problem(sc, 2), None, 12)
    got = evaluate_outputs(model, np.array([[225.0], [-5.0]]), ("rz_max_m",))
    assert got["valid"].tolist() == [True, False]
    assert np.isfinite(got["rz_max_m"][0]) and np.isnan(got["rz_max_m"][1])
