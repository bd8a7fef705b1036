"""Order analysis (simmount.orders) on synthetic swept signals with known order content.

The signals are built in closed form from the integrated crank angle of a linear
run-up, φ(t) = 2π/60 (r₀ t + ½ (r₁ − r₀) t² / T), so every expected amplitude and
phase is exact; the 1 % tolerance is the issue's. The resampler is a Kaiser design
for 60 dB (passband ripple ~1e-3), which is what the measured errors show.
"""

from __future__ import annotations

import numpy as np
import pytest

from simmount import orders as od

FS = 2000.0  # the default run's output rate [Hz]
T = 20.0
R0, R1 = 600.0, 6000.0
t = np.arange(int(T * FS) + 1) / FS
PHI = 2 * np.pi / 60 * (R0 * t + 0.5 * (R1 - R0) / T * t**2)


def rpm_of(tt):
    return R0 + (R1 - R0) * np.asarray(tt) / T


# order: (amplitude, phase [rad]); order 8 at 6000 rpm is 800 Hz, below the 1 kHz Nyquist
ORDERS = {2: (3.0, 0.3), 4: (0.5, -1.0), 6: (0.1, 2.0), 8: (0.05, 0.0)}


def signal(orders=ORDERS):
    return sum(a * np.cos(k * PHI + th) for k, (a, th) in orders.items())


def spectra(y, revs=8):
    return od.order_spectra(od.resample_to_angle(t, PHI, y, 32), rpm_of, revs, max_order=12)


def test_swept_orders_known_amplitudes_and_phases():
    """Each order's complex amplitude a e^{iθ}, read against the crank angle, within 1 %
    over the whole sweep (20 → 800 Hz of content, 600 → 6000 rpm)."""
    sp = spectra(signal())
    for k, (a, th) in ORDERS.items():
        c = sp.cut(k)
        assert np.all(np.isfinite(c))  # all four orders are inside every block's passband
        err = np.abs(c - a * np.exp(1j * th)) / a
        assert err.max() < 0.01, (k, err.max())
        # not tight by accident: the worst error is the resampler's ripple, ~1e-3
        assert err.max() > 1e-5


def test_amplitude_varying_with_speed_is_read_at_the_block_centre():
    """A(rpm) = 1 + rpm/1000 on order 2 (a factor 4 over the sweep): the cut equals A at
    the block's centre speed within 1 % (the Hann window is symmetric in angle)."""
    amp = 1.0 + rpm_of(t) / 1000.0
    sp = spectra(amp * np.cos(2 * PHI))
    c = sp.cut(2)
    np.testing.assert_allclose(np.abs(c), 1.0 + sp.rpm / 1000.0, rtol=0.01)


def test_content_above_the_angle_nyquist_does_not_fold_onto_the_orders():
    """A 450 Hz tone during the first 2 s (order 45 → 31 there, beyond the angle Nyquist
    order 16 of 32 samples per revolution) leaves the orders' cuts within 1 %: the
    resampling kernel is its own anti-alias filter. The same angle grid filled by plain
    linear interpolation (no anti-alias filter) misses by 30 % to 300 %: the test has teeth."""
    taper = np.where(t < 2.0, np.sin(np.pi * np.clip(t / 2.0, 0, 1)) ** 2, 0.0)
    y = signal() + 5.0 * taper * np.cos(2 * np.pi * 450.0 * t)
    ang = od.resample_to_angle(t, PHI, y, 32)
    naive = od.AngleSamples(ang.phase, ang.time_s, np.interp(ang.time_s, t, y), 32, FS)
    for samples, ok in ((ang, True), (naive, False)):
        sp = od.order_spectra(samples, rpm_of, 8, max_order=12)
        early = sp.time_s < 2.0
        assert early.sum() >= 5
        err = [np.max(np.abs(sp.cut(k)[early] - a * np.exp(1j * th)) / a) for k, (a, th) in ORDERS.items()]
        assert (max(err) < 0.01) if ok else (min(err) > 0.1), err


def test_constant_speed_and_the_frequency_map():
    """At 3000 rpm the 2nd order is 100 Hz, a bin of the 0.25 s windows (4 Hz bins): both
    the order cut and the rpm × frequency map read its amplitude 2.5 within 1 %."""
    phi = 2 * np.pi * 50.0 * t
    y = 2.5 * np.cos(2 * phi + 0.7)
    sp = od.order_spectra(od.resample_to_angle(t, phi, y, 32), lambda tt: np.full(np.shape(tt), 3000.0), 8)
    np.testing.assert_allclose(sp.cut(2), 2.5 * np.exp(0.7j), rtol=0.01)
    fm = od.frequency_map(t, y, lambda tt: np.full(np.shape(tt), 3000.0), window_s=0.25)
    j = int(np.argmin(np.abs(fm.freq_hz - 100.0)))
    assert fm.freq_hz[j] == pytest.approx(100.0)
    np.testing.assert_allclose(fm.amplitude[j], 2.5, rtol=0.01)
    assert np.all(fm.amplitude[j + 2] < 0.01 * 2.5)  # Hann: no leakage two bins away from an on-bin tone


def test_orders_beyond_the_passband_are_not_reported():
    """Order 12 at 6000 rpm is 1200 Hz, above the 1 kHz time Nyquist: the cut is NaN there,
    finite at low speed, and the limit is `passband_order` (0.8 × min(16, 30 f_s / rpm))."""
    sp = spectra(signal())
    c = sp.cut(12)
    assert np.isnan(c[-1]) and np.isfinite(c[0])
    limit = od.passband_order(sp.rpm, FS, 32)
    assert np.all(np.isfinite(c[sp.max_order >= 12]))
    assert limit[-1] == pytest.approx(0.8 * 30 * FS / sp.rpm[-1])


def test_bad_inputs():
    with pytest.raises(ValueError, match="uniformly"):
        od.resample_to_angle(
            np.r_[t[:10], t[11:]], np.r_[PHI[:10], PHI[11:]], signal()[np.r_[0:10, 11 : t.size]], 32
        )
    with pytest.raises(ValueError, match="increase"):
        od.resample_to_angle(t, -PHI, signal(), 32)
    with pytest.raises(ValueError, match="not a bin"):
        spectra(signal()).cut(2.1)


def test_window_and_kaiser_design_equal_scipy_signal():
    """The numpy Hann window and Kaiser β (written out so that the run does not import
    scipy.signal) equal scipy.signal's (an independent implementation) to round-off."""
    sig = pytest.importorskip("scipy.signal")
    for n in (8, 256, 1001):
        np.testing.assert_allclose(od.hann(n), sig.windows.hann(n, sym=False), rtol=0, atol=1e-15)
    for a in (10.0, 21.0, 35.0, 50.0, 60.0, 90.0):
        assert od.kaiser_beta(a) == pytest.approx(sig.kaiser_beta(a), rel=1e-14, abs=1e-15)
