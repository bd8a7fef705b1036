"""Exudyn run-ups of a multi-order engine excitation against the frequency domain, order by order,
through the order cuts of the run's order analysis (computed order tracking on the integrated
crank angle)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("exudyn")

from simmount.engine import EngineExcitation, from_coefficients, preset_layout
from simmount.timedomain import RunSettings, run
from tests.conftest import paper_like_system


def inline3(**kw):
    lay = preset_layout("inline3", 0.08)
    gas = from_coefficients(40.0, [1.8, 1.3, 0.6], n_cylinders=3)  # orders 1.5, 3, 4.5
    return EngineExcitation(lay, 0.4, 0.041, 0.137, np.array([-1.0, 0, 0]), np.array([0, 0, 1.0]), 1,
                            np.array([0.2, 0.0, -0.05]), 5, gas=gas, **kw)


@pytest.fixture(scope="module")
def engine_run():
    """A 3 s run-up 1200 → 2700 rpm of an in-line 3 (inertia orders 1-5, firing orders 1.5-4.5)
    on the tests' 24-mode system, harmonic start, RK auto step for order 4.5 at the top speed."""
    st = replace(RunSettings(), profile="linear", start_rpm=1200.0, stop_rpm=2700.0, duration_s=3.0)
    return run(paper_like_system(), inline3(), st, record=False)


def test_every_order_cut_matches_its_frequency_response(engine_run):
    """Median over mounts and blocks away from that order's resonances of cut / |F_k| of Eq. (14):
    within 2 % of 1 for every order (the run-up's target; sweeps and Hann leakage between orders
    0.5 apart, 4 bins, cost < 1 %; measured 0.3 % worst)."""
    ro = engine_run.orders
    assert set(ro.excited_orders) == {1.0, 1.5, 2.0, 3.0, 4.0, 4.5}
    cc = engine_run.crosscheck
    assert set(cc["order_median_ratio"]) == {"1", "1.5", "2", "3", "4", "4.5"}
    for k, v in cc["order_median_ratio"].items():
        assert abs(v - 1.0) < 0.02, (k, v)
        assert cc["order_blocks"][k] >= 5
    assert abs(cc["order_median_ratio_worst"] - 1.0) < 0.02


def test_engine_run_follows_the_exact_state_space_integration(engine_run):
    """Every input (three forces, three moments, all orders) through the multi-input reference:
    RMS error of the mount forces < 0.5 % (the run-up target)."""
    cc = engine_run.crosscheck
    assert cc["history_rms_rel_err"] < 5e-3
    assert cc["eig_max_rel_err"] < 1e-6
    assert "envelope_median_ratio" not in cc  # a run-up: the cycle level is not a check (crosscheck.engine_level_check)


def test_constant_speed_engine_level_equals_the_overall_frf():
    """At constant speed from the harmonic state the level over each engine cycle, √(2 mean |F|²),
    is the overall √Σ_k |F_k|² of every order's Eq. (14) (0.5 % target)."""
    st = replace(RunSettings(), profile="constant", speed_rpm=2100.0, duration_s=1.0)
    rep = run(paper_like_system(), inline3(primary_counterweights=True), st, record=False, orders=False)
    assert abs(rep.crosscheck["envelope_median_ratio"] - 1.0) < 5e-3
    assert rep.crosscheck["history_rms_rel_err"] < 5e-3


def test_exact_solver_runs_every_order_and_agrees_with_exudyn(engine_run):
    """The same in-line-3 run-up with ``solver = "exact"``: every order's cut against its Eq. (14)
    within 2 % (as Exudyn's), the Exudyn segment from the exact state within the history check's
    5e-3, and — stepped on Exudyn's own sample grid — the two runs' mount forces within it too
    (two independent integrations of the same linear equations)."""
    st = replace(engine_run.settings, solver="exact", auto_step_s=None, steps_per_period=None)
    ex = run(paper_like_system(), inline3(), st, record=False)
    cc = ex.crosscheck
    for k, v in cc["order_median_ratio"].items():
        assert abs(v - 1.0) < 0.02, (k, v)
    assert cc["exudyn_segment_rms_rel_err"] <= 5e-3 and "circular" in cc["history_check"]
    same = run(paper_like_system(), inline3(), replace(st, step_s=engine_run.settings.step()), record=False,
               orders=False).history
    np.testing.assert_allclose(same.time_s, engine_run.history.time_s, atol=1e-12)
    fa, fb = same.mount_force.reshape(3, -1), engine_run.history.mount_force.reshape(3, -1)
    assert np.sqrt(np.mean((fa - fb) ** 2) / np.mean(fb**2)) <= 5e-3
