"""Cross-validation of the Exudyn run against the frequency-domain core (Eq. 14)
and against the independent state-space integration (issue 4, tests 2 and 3)."""

from __future__ import annotations

import numpy as np
import pytest
from test_timedomain_model import PAPER_LIKE_HZ, UNBALANCE, make_system

from simmount.response import unbalance_response
from simmount.timedomain import RunSettings, run
from simmount.timedomain import crosscheck as xc

pytest.importorskip("exudyn")

SPEEDS_RPM = [700.0, 1500.0, 2600.0, 4100.0, 5800.0]


@pytest.mark.parametrize("damping", ["modal", "physical"])
@pytest.mark.parametrize("rpm", SPEEDS_RPM)
def test_constant_speed_amplitudes_match_eq14(rpm, damping):
    """Cross-validation 2: steady-state amplitude of each mount force component and of
    the passenger-centre displacement vs Eq. (14) (modal) / the direct solve
    (physical), within 0.5 % of each vector's norm (the issue's tolerance).

    Started from the harmonic solution, a constant-speed run has no transient, so
    0.25 s (≥ 5 excitation periods) suffices; the amplitude is the least-squares
    2nd-order component over all whole periods. Expected error: RK44/67 at 10 steps
    per period, ≤ 1e-3 (measured 1e-5…1e-3).
    """
    system = make_system()
    st = RunSettings(profile="constant", speed_rpm=rpm, duration_s=0.25, damping=damping)
    r = run(system, UNBALANCE, st, record=False)
    cc = r.crosscheck
    assert cc["steady_max_rel_err"] < 5e-3
    assert cc["steady_response_max_rel_err"] < 5e-3
    # the same check done here from the raw history, per component
    h = r.history
    periods = int(0.25 * 2 * rpm / 60) - 1
    tr = xc.order_track(h.time_s, h.phase, h.rpm, h.mount_force, periods_per_window=periods)
    ref = unbalance_response(system, UNBALANCE, [rpm], damping)
    for i in range(len(system.mounts)):
        amp = tr.amplitude[i, :, 0]
        fr = ref.mount_force[i, :, 0]
        assert np.max(np.abs(amp - fr)) < 5e-3 * np.linalg.norm(fr)


# Sparse spectrum for the envelope check: Table 1's modes 1–9 (all below the 20 Hz
# start of the sweep), the front bending mode 14 (37.89 Hz) and two frame modes at
# 90 and 160 Hz. With the 24-mode spectrum every excitation frequency lies within
# a resonance band or ringing tail of some ζ = 0.3 % mode, so "away from
# resonances" would be empty.
SPARSE_HZ = np.array([1.72, 2.39, 3.39, 5.01, 8.49, 10.18, 10.28, 13.97, 14.42, 37.89, 90.0, 160.0])


@pytest.fixture(scope="module", params=["modal", "physical"])
def runup(request):
    system = make_system()
    st = RunSettings(damping=request.param)  # default 600 → 6000 rpm in 20 s
    return system, run(system, UNBALANCE, st, record=False)


@pytest.fixture(scope="module", params=["modal", "physical"])
def runup_sparse(request):
    system = make_system(SPARSE_HZ)
    return system, run(system, UNBALANCE, RunSettings(damping=request.param), record=False)


def test_runup_envelope_median_matches_frf(runup_sparse):
    """Cross-validation 3a: the 2nd-order envelope over each period divided by the
    core's |F| at the period's mean speed has a median within 2 % of 1 away from
    resonances (the issue's tolerance; sweep distortion and ringing of ζ = 0.3 %
    modes are excluded by `resonance_mask`)."""
    system, r = runup_sparse
    cc = r.crosscheck
    assert cc["envelope_mask"] == "away from resonances"
    assert cc["envelope_windows"] > 200  # the median is over a meaningful share of the sweep
    for m, v in cc["envelope_median_ratio_per_mount"].items():
        assert abs(v - 1) < 0.02, m


def test_runup_history_matches_state_space(runup):
    """Cross-validation 3b: Exudyn's mount-force history vs the exact-discretisation
    state-space integration of the same linear equations, within 0.5 % RMS (the
    issue's tolerance), and below the step rule's own estimate (`step_rule`: a worst case
    it is meant to bound; measured 4–8× below it)."""
    system, r = runup
    assert r.settings.solver == "rk67"  # auto: modes up to 194 Hz sit in the upper excitation range
    assert r.crosscheck["history_rms_rel_err"] <= r.settings.step_error_estimate <= 5e-3


def test_runup_history_matches_state_space_sparse(runup_sparse):
    """As above on the sparse spectrum (there the envelope check has periods to work on)."""
    system, r = runup_sparse
    assert r.crosscheck["history_rms_rel_err"] < 5e-3


def test_order_track_recovers_known_chirp_amplitude():
    """order_track on y = A(t) cos(2φ(t) + ψ) + c returns A e^{iψ} at each period
    (closed form; error O(Ȧ T) from the amplitude's change over one period)."""
    from simmount.timedomain.speed_profile import SpeedProfile

    p = SpeedProfile.linear(1200, 3000, 2.0)
    t = np.arange(0, 2.0, 1e-4)
    a = 2.0 + 0.5 * t
    y = a * np.cos(2 * p.phase(t) + 0.3) + 0.7
    tr = xc.order_track(t, p.phase(t), p.rpm(t), y[None])
    want = (2.0 + 0.5 * tr.time_s) * np.exp(0.3j)
    np.testing.assert_allclose(tr.amplitude[0], want, rtol=2e-3)


def test_resonance_mask_excludes_bands_and_ringing():
    """Closed-form bands of `resonance_mask`: 3√ḟ + 2 % f_n around a mode, and the
    ringing tail 2ḟ/(ζω_n) after the sweep crossed it."""
    # band 3·√9 + 0.02·50 = 10 Hz; ringing tail 2·9/(0.003·2π·50) = 19.1 Hz above 50 Hz
    f = np.array([39.0, 41.0, 50.0, 59.0, 68.0, 70.0, 100.0])
    mask = xc.resonance_mask(f, [50.0], 9.0, 0.003, start_hz=20.0)
    assert mask.tolist() == [True, False, False, False, False, True, True]
    # a mode below the sweep's start was never crossed: no ringing tail
    assert xc.resonance_mask(np.array([68.0]), [50.0], 9.0, 0.003, start_hz=55.0).tolist() == [True]


def test_physical_and_modal_models_differ_as_the_core_does():
    """The two damping models are both reproduced: at a speed near a coupled mode the
    core's two answers differ by more than the time-domain error, and each run
    matches its own model (guards against both runs using the same damping)."""
    system = make_system()
    from simmount.modes import coupled_modes

    f_n = coupled_modes(system).freq_hz
    rpm = float(f_n[(f_n > 25) & (f_n < 190)][0] * 60 / 2 * 1.002)
    out = {}
    for d in ("modal", "physical"):
        r = run(
            system,
            UNBALANCE,
            RunSettings(profile="constant", speed_rpm=rpm, duration_s=0.4, damping=d),
            record=False,
        )
        out[d] = r.crosscheck["steady_max_rel_err"]
        assert out[d] < 5e-3
    a = unbalance_response(system, UNBALANCE, [rpm], "modal").mount_force_magnitude()
    b = unbalance_response(system, UNBALANCE, [rpm], "physical").mount_force_magnitude()
    assert np.max(np.abs(a / b - 1)) > 0.02


@pytest.mark.parametrize(
    "kw",
    [
        {
            "profile": "table",
            "table_time_s": np.array([0.0, 0.4, 0.8, 1.2]),
            "table_rpm": np.array([1500.0, 4000.0, 4000.0, 2500.0]),
            "start": "ramp",
            "ramp_s": 0.2,
        },
        {
            "profile": "linear",
            "start_rpm": 2000.0,
            "stop_rpm": 3000.0,
            "duration_s": 0.6,
            "start": "rest",
            "solver": "generalized_alpha",
            "step_s": 2.5e-5,
        },
    ],
    ids=["table-ramp-rk", "rest-generalized-alpha"],
)
def test_other_profiles_starts_and_solvers_match_state_space(kw):
    """rpm(t) table with a ramp-in start (RK, auto) and a run from rest with the implicit
    generalized-α scheme: the history agrees with the state-space reference within
    0.5 % RMS (the issue's tolerance). For generalized-α at h = 2.5e-5 the period
    error 0.25 %·(f/100 Hz)²·(h/1e-4)² (notes) is ≤ 0.06 % up to 200 Hz."""
    system = make_system()
    r = run(system, UNBALANCE, RunSettings(**kw), record=False)
    assert r.crosscheck["history_rms_rel_err"] < 5e-3


def test_decimated_output_is_uniform_whatever_the_chunk_length():
    """output_rate_hz = 1 kHz at h = 0.25 ms (every 4th step) with a chunk length that
    is no whole number of output intervals and a duration off the grid: samples stay
    exactly 1 ms apart (Exudyn's sensor clock restarts per chunk, so chunks are cut
    to whole output intervals) and the history still matches the reference (0.5 %)."""
    system = make_system(PAPER_LIKE_HZ[:12])
    st = RunSettings(
        profile="linear",
        start_rpm=1000,
        stop_rpm=2000,
        duration_s=1.3005,
        step_s=2.5e-4,
        output_rate_hz=1000.0,
        chunk_s=0.3333,
    )
    r = run(system, UNBALANCE, st, record=False)
    np.testing.assert_allclose(np.diff(r.history.time_s), 1e-3, rtol=1e-9)
    assert r.history.time_s[-1] == pytest.approx(1.3)
    assert r.crosscheck["history_rms_rel_err"] < 5e-3
