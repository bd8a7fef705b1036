"""The exact solver (``[runup] solver = "exact"``) against closed forms, Exudyn and Eq. (14)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from test_timedomain_model import UNBALANCE, make_system

from simmount.errors import InputError
from simmount.timedomain import RunSettings, run
from simmount.timedomain import crosscheck as xc

pytest.importorskip("exudyn")


@pytest.mark.parametrize("damping", ["modal", "physical"])
def test_constant_speed_stays_on_eq14(damping):
    """From the harmonic state at a constant 5700 rpm (190 Hz, next to the 194.4 Hz mode) the
    exact solver's mount forces stay on Eq. (14)'s complex amplitudes (modal) or the direct
    solve's (physical): max rel. error ≤ 2e-5 — the quintic input's (Ωh)⁶/46080 = 1e-6 at
    h = 0.5 ms amplified by the ~1/(2ζ) = 170 of a resonant response, well inside."""
    st = RunSettings(profile="constant", speed_rpm=5700.0, duration_s=0.3, damping=damping, solver="exact")
    r = run(make_system(), UNBALANCE, st, record=False)
    # one step per sample at the order analysis's 8 · 5700 / 24 = 1900 Hz
    assert r.settings.solver == "exact" and r.steps == 570
    assert r.crosscheck["steady_max_rel_err"] <= 2e-5
    assert r.crosscheck["steady_response_max_rel_err"] <= 2e-5


def test_runup_matches_a_fine_exudyn_run():
    """A 2 s sweep 5000 → 6000 rpm through the 194.4 Hz mode: the exact solver against Exudyn
    (RK67 at h = 1e-4, 5 steps per sample; its estimated worst error 2e-6, `step_rule`), an
    independent integration of the rigid body on its mounts. At 1/100 of the unbalance, where
    the rigid body's geometric nonlinearity (∝ the amplitude: 1 % of the passenger response at
    the full one, measured) is out of the way: mount forces, passenger response and mount
    deflections within 5e-4 RMS (measured 1e-6, 1.1e-4 and 2e-6: the passenger's response is
    dominated by the 194.4 Hz mode, which amplifies the quintic input's 1.3e-6 by ~1/(2ζ))."""
    system = make_system()
    u = replace(UNBALANCE, reciprocating_mass=UNBALANCE.reciprocating_mass * 1e-2)
    base = RunSettings(start_rpm=5000.0, stop_rpm=6000.0, duration_s=2.0, crosscheck=False)
    ex = run(system, u, replace(base, solver="exact"), record=False, orders=False)
    fine = run(system, u, replace(base, solver="rk67", step_s=1e-4, output_rate_hz=2000.0), record=False,
               orders=False)
    h_ex, h_fine = ex.history, fine.history
    np.testing.assert_allclose(h_ex.time_s, h_fine.time_s, atol=1e-12)
    nm = len(system.mounts)
    assert xc.rms_rel_error(h_ex.mount_force.reshape(nm, -1), h_fine.mount_force.reshape(nm, -1)).max() <= 5e-4
    assert xc.rms_rel_error(h_ex.response_disp[:, 2], h_fine.response_disp[:, 2]).max() <= 5e-4
    assert xc.rms_rel_error(h_ex.mount_deflection_local.reshape(nm, -1),
                            h_fine.mount_deflection_local.reshape(nm, -1)).max() <= 5e-4


def test_chunks_do_not_change_the_history():
    """The exact update continues from its modal state across chunks: chunks of 0.05 s and one
    chunk of the whole run give the same samples (round-off of the blocked recursion: 1e-10
    of the peak)."""
    system = make_system()
    st = RunSettings(start_rpm=1000.0, stop_rpm=3000.0, duration_s=1.0, solver="exact", crosscheck=False)
    a = run(system, UNBALANCE, replace(st, chunk_s=0.05), record=False, orders=False).history
    b = run(system, UNBALANCE, replace(st, chunk_s=1.0), record=False, orders=False).history
    np.testing.assert_allclose(a.mount_force, b.mount_force, rtol=0, atol=1e-10 * np.abs(b.mount_force).max())


def test_runup_checks_against_exudyn_on_a_segment():
    """The default sweep with the exact solver: the history check is circular and said so; the
    segment where order 2 crosses the highest mode it reaches (194.4 Hz at 5832 rpm, t = 19.4 s)
    is run in Exudyn from the exact state and agrees within the history check's 5e-3."""
    system = make_system()
    r = run(system, UNBALANCE, RunSettings(solver="exact"), record=False)
    cc = r.crosscheck
    assert "circular" in cc["history_check"] and "history_rms_rel_err" not in cc
    a, b = cc["exudyn_segment_s"]
    t_cross = (194.40 * 30 - 600.0) / 270.0  # 2nd order at 194.40 Hz: rpm = 30 f
    assert a < t_cross < b and b - a == pytest.approx(0.5, abs=1e-9)
    assert cc["exudyn_segment_rms_rel_err"] <= 5e-3
    assert cc["eig_max_rel_err"] <= 1e-6


def test_exact_refuses_nonlinear_mounts():
    """The exact update is for linear equations: a scenario with stops is refused naming the
    field (``runup.solver``, or ``--solver`` when it came from the command line)."""
    from simmount.io.scenario import load_scenario
    from simmount.timedomain import run_scenario
    from tests.cli_inprocess import ROOT

    sc = load_scenario(ROOT / "scenarios" / "nonlinear_bumpstop.toml")
    with pytest.raises(InputError) as e:
        run_scenario(sc, solver="exact", record=False)
    assert e.value.field == "--solver" and "nonlinear" in str(e.value)
    sc2 = replace(sc, runup=replace(sc.runup, solver="exact"))
    with pytest.raises(InputError) as e:
        run_scenario(sc2, record=False)
    assert e.value.field == "runup.solver"


def test_eq14_amplitudes_of_a_slow_sweep_through_a_resonance():
    """A sweep slow against a resonance's half-power bandwidth is quasi-stationary there, and then
    the cut follows Eq. (14) through the peak: the 12-mode system's 2nd order sweeps past its
    lowest mode in the band with η = ḟ/Δf² ≤ π/30, that mode is left unmasked, and the cut / Eq.
    14 median stays within 2 % of 1 (the Eq. 14 check's tolerance)."""
    from simmount.modes import coupled_modes

    system = make_system(np.array([1.72, 2.39, 3.39, 5.01, 8.49, 10.18, 10.28, 13.97, 14.42, 37.89, 90.0, 160.0]),
                         zeta=0.05)
    fn = coupled_modes(system).freq_hz
    f0 = float(fn[(fn > 30) & (fn < 45)][0])  # the 37.89 Hz frame mode, coupled
    lo, hi = 30 * (f0 - 4.0), 30 * (f0 + 4.0)  # order 2: rpm = 30 f
    st = RunSettings(start_rpm=lo, stop_rpm=hi, duration_s=20.0, solver="exact")
    r = run(system, UNBALANCE, st, record=False)
    sw = [d for d in r.crosscheck["sweep_rate"] if abs(d["freq_hz"] - f0) < 1e-9]
    assert sw and sw[0]["quasi_stationary"] and sw[0]["eta"] <= np.pi / 30
    assert abs(r.crosscheck["eq14_median_ratio"] - 1.0) < 0.02
    # the blocks compared include the resonance peak (Eq. 14's largest block is used) and most of the sweep
    peak = int(np.argmax(r.orders.mount_eq14.max(axis=0)))
    assert r.orders.away[peak] and r.orders.away.mean() > 0.9
