"""Order analysis of a run-up: computed order tracking and short-time spectra.

Signal processing only (numpy; scipy.sparse for the resampling matrix): no model, no
recording, and not scipy.signal (its import costs ~0.7 s of every run's start, for a
window and a filter-design formula, both written out here). A run-up's channels,
sampled uniformly in time, are

1. **resampled to uniform crank-angle increments** (computed order tracking,
   Potter & Gribler 1989; Fyfe & Munck 1997): each angle sample is a
   Kaiser-windowed sinc interpolation of the time samples around the time t(φ) at
   which the integrated crank angle φ(t) = ∫ω dt reaches it, its cutoff tracking the
   speed, so that the kernel is also the anti-alias filter of the angle sampling
   (`resample_to_angle`);
2. **split into blocks of whole revolutions** (Hann window, 50 % overlap) whose
   FFT is an order spectrum: an order-k component a cos(kφ + θ) of the channel
   lies exactly on bin k · revs_per_block and its peak amplitude reads a (the
   window's coherent gain is divided out);
3. beside it, a **short-time spectrum in time** (Hann, fixed length), the
   frequency content against speed that shows the structure's resonances as
   vertical lines and the orders as rays f = k · rpm / 60.

Order cuts are the bins of integer orders along the blocks; `to_db` states its
reference. Amplitudes are peak values (not RMS).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TWO_PI = 2.0 * np.pi


def hann(n: int) -> np.ndarray:
    """Periodic Hann window w_k = ½ − ½ cos(2πk/n), k = 0 … n−1 (the DFT-even window of
    spectral analysis; scipy's ``hann(n, sym=False)``), shape (n,)."""
    return 0.5 - 0.5 * np.cos(TWO_PI * np.arange(n) / n)


def kaiser_beta(attenuation_db: float) -> float:
    """Kaiser window parameter β for a stopband attenuation A [dB] (Kaiser 1974; Oppenheim &
    Schafer, Discrete-Time Signal Processing, Eq. 7.62): 0.1102 (A − 8.7) for A > 50,
    0.5842 (A − 21)^0.4 + 0.07886 (A − 21) for 21 ≤ A ≤ 50, else 0."""
    a = float(attenuation_db)
    if a > 50:
        return 0.1102 * (a - 8.7)
    if a >= 21:
        return 0.5842 * (a - 21) ** 0.4 + 0.07886 * (a - 21)
    return 0.0
TRANSITION = 0.4  # transition band of the resampling filter, relative to its cutoff
ATTENUATION_DB = 60.0  # its stopband attenuation (Kaiser design; passband ripple ~1e-3)


@dataclass(frozen=True)
class AngleSamples:
    """Channels resampled at uniform crank-angle increments.

    Attributes
    ----------
    phase : ndarray, shape (A,)
        Crank angle of each sample [rad], step 2π / samples_per_rev.
    time_s : ndarray, shape (A,)
        Time at which the crank reaches each angle [s].
    values : ndarray, shape (..., A)
        The channels at those angles (units of the input).
    samples_per_rev : int
    sample_rate_hz : float
        Sampling rate of the time signal they came from [Hz].
    """

    phase: np.ndarray
    time_s: np.ndarray
    values: np.ndarray
    samples_per_rev: int
    sample_rate_hz: float


@dataclass(frozen=True)
class OrderSpectra:
    """Order spectra of blocks of whole revolutions.

    Attributes
    ----------
    time_s, rpm : ndarray, shape (B,)
        Time [s] and engine speed [rpm] at each block's centre angle.
    span_s : ndarray, shape (B, 2)
        Time of each block's first and last sample [s].
    order : ndarray, shape (O,)
        Orders of the bins [-], step 1 / revs_per_block.
    amplitude : ndarray, shape (..., O, B), complex
        Complex peak amplitude: a component a cos(kφ + θ) reads a e^{iθ} at order k.
    revs_per_block : int
    max_order : ndarray, shape (B,)
        Highest order passed unaltered in each block (`passband_order` at the block's
        speed); bins above it are not order content of the signal.
    """

    time_s: np.ndarray
    rpm: np.ndarray
    span_s: np.ndarray
    order: np.ndarray
    amplitude: np.ndarray
    revs_per_block: int
    max_order: np.ndarray

    @property
    def valid(self) -> np.ndarray:
        """Bins within each block's passband, shape (O, B)."""
        return self.order[:, None] <= self.max_order[None, :] + 1e-12

    def bin_of(self, order: float) -> int:
        """Index of ``order`` in `order` (it must lie on a bin)."""
        k = order * self.revs_per_block
        if abs(k - round(k)) > 1e-9 or not 0 <= round(k) < self.order.size:
            raise ValueError(
                f"order {order} is not a bin of spectra with {self.revs_per_block} revs per block"
            )
        return round(k)

    def cut(self, order: float) -> np.ndarray:
        """Order cut: complex peak amplitude of one order per block, shape (..., B);
        NaN in blocks whose passband ends below ``order``."""
        a = self.amplitude[..., self.bin_of(order), :]
        return np.where(order <= self.max_order + 1e-12, a, np.nan)


@dataclass(frozen=True)
class FrequencyMap:
    """Short-time amplitude spectra against time and speed.

    Attributes
    ----------
    time_s, rpm : ndarray, shape (T,)
        Window centre time [s] and the speed there [rpm].
    freq_hz : ndarray, shape (F,)
        Bin frequencies [Hz].
    amplitude : ndarray, shape (..., F, T)
        Peak amplitude per bin (units of the input; a sinusoid on a bin reads its amplitude).
    window_s : float
        Window length [s] (resolution 1 / window_s Hz).
    """

    time_s: np.ndarray
    rpm: np.ndarray
    freq_hz: np.ndarray
    amplitude: np.ndarray
    window_s: float


def _uniform_step(time_s: np.ndarray) -> float:
    dt = np.diff(time_s)
    if dt.size == 0 or np.any(dt <= 0):
        raise ValueError("time_s must increase strictly")
    h = (time_s[-1] - time_s[0]) / (time_s.size - 1)
    if np.max(np.abs(dt - h)) > 1e-6 * h:
        raise ValueError("time_s must be uniformly sampled")
    return float(h)


def passband_order(rpm, sample_rate_hz: float, samples_per_rev: int, transition: float = TRANSITION):
    """Highest order the resampler passes unaltered at each speed [-].

    The cutoff is the lower of the angle Nyquist order (samples_per_rev / 2) and the time
    Nyquist frequency expressed as an order (30 f_s / rpm); the flat passband ends
    ``transition / 2`` below it.
    """
    cut = np.minimum(samples_per_rev / 2.0, 30.0 * sample_rate_hz / np.asarray(rpm, float))
    return (1.0 - transition / 2.0) * cut


def resample_to_angle(
    time_s,
    phase,
    y,
    samples_per_rev: int = 32,
    attenuation_db: float = ATTENUATION_DB,
    transition: float = TRANSITION,
) -> AngleSamples:
    """Resample uniformly time-sampled channels at uniform crank-angle steps.

    Each angle sample is a Kaiser-windowed sinc interpolation of the time samples
    around the time t(φ) the crank reaches it. The sinc's cutoff tracks the speed:
    the angle Nyquist order (samples_per_rev / 2) at the local speed, capped at the
    time Nyquist frequency, so the same kernel is the anti-alias filter of the angle
    sampling (content above the cutoff does not fold onto the orders shown) and a
    band-limited interpolator. Kaiser design: the window spans
    (A − 7.95) / (14.36 · transition · f_c) seconds for stopband attenuation A [dB]
    beyond (1 + transition / 2) f_c; the weights of each sample are normalised to sum 1.

    Parameters
    ----------
    time_s : ndarray, shape (S,)
        Uniform sample times [s].
    phase : ndarray, shape (S,)
        Integrated crank angle φ(t) [rad], strictly increasing.
    y : ndarray, shape (..., S)
        Channels (any unit).
    samples_per_rev : int
        Angle samples per crank revolution (Nyquist order samples_per_rev / 2).
    attenuation_db, transition : float
        Filter design (see above); `passband_order` gives the orders passed flat.

    Returns
    -------
    AngleSamples
        Angles from φ(t₀) to the last whole step before φ(t_end).
    """
    from scipy.sparse import csr_matrix

    t = np.asarray(time_s, float)
    th = np.asarray(phase, float)
    y = np.asarray(y, float)
    h = _uniform_step(t)
    fs = 1.0 / h
    if np.any(np.diff(th) <= 0):
        raise ValueError("phase must increase strictly (speed > 0)")
    d_phi = TWO_PI / samples_per_rev
    n = math.floor((th[-1] - th[0]) / d_phi + 1e-9) + 1
    grid = th[0] + d_phi * np.arange(n)
    t_at = np.interp(grid, th, t)
    omega = np.interp(t_at, t, np.gradient(th, t))  # crank speed at each angle sample [rad/s]
    f_c = np.minimum(samples_per_rev / 2.0 * omega / TWO_PI, 0.5 * fs)  # cutoff [Hz]
    half_s = 0.5 * (attenuation_db - 7.95) / (14.36 * transition * f_c)  # window half-width [s]
    n_half = np.ceil(half_s * fs).astype(np.int64)
    pad = int(n_half.max()) + 1
    # odd reflection keeps value and slope continuous at the ends
    pad = min(pad, t.size - 1)
    yp = np.concatenate(
        [2 * y[..., :1] - y[..., pad:0:-1], y, 2 * y[..., -1:] - y[..., -2 : -pad - 2 : -1]], axis=-1
    )
    x = (t_at - t[0]) * fs + pad  # position of each angle sample in padded sample units
    base = np.floor(x)
    frac = x - base  # kept in float64: x reaches 4e4 samples, float32 would lose the phase
    beta = kaiser_beta(attenuation_db)
    # Kaiser window I0(β √(1 − r²)) from a uniform table in r² (I0 itself is costly;
    # linear interpolation on 2048 steps is within 1e-6 of it); 0 beyond the window
    n_tab = 2048
    w_tab = np.append(np.i0(beta * np.sqrt(1.0 - np.linspace(0.0, 1.0, n_tab + 1))), [0.0, 0.0]).astype(
        np.float32
    )
    rows_l, cols_l, w_l = [], [], []
    # rows sharing a kernel length at once (2-D broadcasting, no per-tap repeats); the
    # kernel itself in float32 (its values are needed to ~1e-6, not 1e-16)
    for nh in np.unique(n_half):
        r = np.flatnonzero(n_half == nh)
        k = np.arange(-nh + 1, nh + 1)
        d = (frac[r, None] - k[None, :]).astype(np.float32)  # tap → sample distance [samples]
        z = (2.0 * h * f_c[r, None]).astype(np.float32) * d
        with np.errstate(invalid="ignore", divide="ignore"):
            sinc = np.where(z == 0.0, np.float32(1.0), np.sin(np.pi * z) / (np.pi * z))
        pos = np.minimum((d * (h / half_s[r, None]).astype(np.float32)) ** 2, 1.0 + 1.0 / n_tab) * n_tab
        j = pos.astype(np.int64)
        win = w_tab[j] + (pos - j) * (w_tab[j + 1] - w_tab[j])
        rows_l.append(np.repeat(r, k.size))
        cols_l.append((base[r, None].astype(np.int64) + k[None, :]).ravel())
        w_l.append((sinc * win).ravel())
    cols = np.clip(np.concatenate(cols_l), 0, yp.shape[-1] - 1)
    w = np.concatenate(w_l)
    m = csr_matrix((w, (np.concatenate(rows_l), cols)), shape=(n, yp.shape[-1]))
    norm = np.asarray(m.sum(axis=1), dtype=float).ravel()  # unit DC gain per angle sample
    flat = yp.reshape(-1, yp.shape[-1])
    vals = (m @ np.ascontiguousarray(flat.T)).T / norm
    return AngleSamples(grid, t_at, vals.reshape(y.shape[:-1] + (n,)), int(samples_per_rev), fs)


def _blocks(values: np.ndarray, n: int, hop: int) -> tuple[np.ndarray, np.ndarray]:
    """Overlapping blocks (..., B, n) of the last axis and their start indices."""
    if values.shape[-1] < n:
        raise ValueError(f"{values.shape[-1]} samples are fewer than one block of {n}")
    starts = np.arange(0, values.shape[-1] - n + 1, hop)
    view = np.lib.stride_tricks.sliding_window_view(values, n, axis=-1)
    return view[..., starts, :], starts


def order_spectra(
    samples: AngleSamples,
    rpm_of_time,
    revs_per_block: int = 8,
    max_order: float | None = None,
    overlap: float = 0.5,
) -> OrderSpectra:
    """Order spectra of Hann-windowed blocks of ``revs_per_block`` revolutions.

    Parameters
    ----------
    samples : AngleSamples
    rpm_of_time : callable(ndarray of time [s]) -> ndarray [rpm]
        Engine speed, evaluated at each block's centre.
    revs_per_block : int
        Order resolution 1 / revs_per_block. A Hann window puts an on-bin order into
        its bin and half into each neighbour, so orders 2 / revs_per_block apart stay
        separate.
    max_order : float, optional
        Keep bins up to this order (default: all up to the angle Nyquist order).
    overlap : float
        Fraction of a block shared with the next.

    Returns
    -------
    OrderSpectra
    """
    n = samples.samples_per_rev * revs_per_block
    hop = max(1, round(n * (1 - overlap)))
    blocks, starts = _blocks(samples.values, n, hop)
    w = hann(n)
    spec = np.fft.rfft(blocks * w, axis=-1) * (2.0 / w.sum())  # (..., B, n/2+1)
    spec[..., 0] *= 0.5  # the mean is not doubled
    order = np.arange(spec.shape[-1]) / revs_per_block
    if max_order is not None:
        keep = order <= max_order + 1e-12
        spec, order = spec[..., keep], order[keep]
    # a cos(kφ + θ) in a block starting at φ_s reads a e^{i(kφ_s + θ)} in bin k·N: refer
    # every block to φ = 0, so that the phase is θ (Re(A e^{ikφ}), Eq. 14's convention)
    spec = spec * np.exp(-1j * np.outer(samples.phase[starts], order))  # (B, O) broadcast
    t_c = samples.time_s[starts + n // 2]
    rpm = np.asarray(rpm_of_time(t_c), float)
    # the passband at the block's fastest point bounds the orders it holds
    span = np.column_stack([samples.time_s[starts], samples.time_s[starts + n - 1]])
    fastest = np.max([rpm, rpm_of_time(span[:, 0]), rpm_of_time(span[:, 1])], axis=0)
    top = passband_order(fastest, samples.sample_rate_hz, samples.samples_per_rev)
    return OrderSpectra(t_c, rpm, span, order, np.swapaxes(spec, -1, -2), revs_per_block, top)


def frequency_map(
    time_s,
    y,
    rpm_of_time,
    window_s: float = 0.25,
    hop_s: float | None = None,
    max_freq_hz: float | None = None,
) -> FrequencyMap:
    """Short-time amplitude spectra (Hann) against time and speed.

    Parameters
    ----------
    time_s : ndarray, shape (S,)
        Uniform sample times [s].
    y : ndarray, shape (..., S)
    rpm_of_time : callable(ndarray [s]) -> ndarray [rpm]
    window_s : float
        Window length [s]; frequency resolution 1 / window_s [Hz].
    hop_s : float, optional
        Step between windows [s] (default window_s / 5).
    max_freq_hz : float, optional
        Keep bins up to this frequency.
    """
    t = np.asarray(time_s, float)
    h = _uniform_step(t)
    n = max(4, round(window_s / h))
    hop = max(1, round((hop_s if hop_s is not None else window_s / 5) / h))
    blocks, starts = _blocks(np.asarray(y, float), n, hop)
    w = hann(n)
    amp = np.abs(np.fft.rfft(blocks * w, axis=-1)) * (2.0 / w.sum())
    amp[..., 0] *= 0.5
    freq = np.fft.rfftfreq(n, h)
    if max_freq_hz is not None:
        keep = freq <= max_freq_hz + 1e-9
        amp, freq = amp[..., keep], freq[keep]
    t_c = t[starts] + 0.5 * (n - 1) * h
    return FrequencyMap(t_c, np.asarray(rpm_of_time(t_c), float), freq, np.swapaxes(amp, -1, -2), n * h)


def magnitude(amplitude, axis: int) -> np.ndarray:
    """√Σ|a_k|² over ``axis`` (e.g. the three force components: |F| as in Eq. 14)."""
    return np.sqrt(np.sum(np.abs(amplitude) ** 2, axis=axis))


def to_db(amplitude, ref: float, floor_db: float = -200.0) -> np.ndarray:
    """20 log10(|a| / ref) [dB re ``ref``], clipped below at ``floor_db``."""
    a = np.abs(np.asarray(amplitude)) / ref
    with np.errstate(divide="ignore"):
        return np.maximum(20.0 * np.log10(a), floor_db)
