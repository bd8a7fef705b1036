"""The time step of a run from its highest modes and orders against the accuracy target.

An explicit Runge–Kutta scheme integrates a mode λ = −ζω + iω with a pole error
|δλ| ≈ ω c (ωh)^p √(1 + (ωh)²) (frequency error c (ωh)^p, growth or decay c (ωh)^{p+1}:
`Scheme`, measured on Exudyn's own one-step propagator). The response of that mode to a
forcing at Ω is ∝ 1/(iΩ − λ), so its relative error is |δλ| / |iΩ − λ|: largest where the
excitation meets the mode, where |iΩ − λ| shrinks to the width the response can build up
(`response_width`): ζω in a dwell; in a sweep through the mode first max(ζω, √(dΩ/dt))
(a chirp resolves frequencies no finer than √(dΩ/dt)), then, once passed, the mode rings
at its own frequency and its phase error grows as δω·t over its decay time, which weighs
in as 2ζω (or 1/T for an undamped mode in a run of T) — the smaller of the two counts; for
a mode the orders never reach, its distance to the excitation band. The estimate

    e(h) = max_n  ω_n c (ω_n h)^p √(1 + (ω_n h)²) / w_n

is the worst relative error of any mode's response. The step is the largest with
e(h) ≤ `ACCURACY_TARGET`, within the explicit stability bound, and no larger than the
sample interval the output needs (`output_rate_needed`: the order analysis's order 8, or the
top excited order, at the top speed, since the output is taken at the steps); of RK44 and RK67, `choose_explicit` takes the one
needing fewer right-hand-side evaluations for the run.

Nothing here is tuned to a particular structure: the modes, their damping and the speed
profile decide.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# The history check's tolerance: the estimate e(h) (a worst case) is held to it.
ACCURACY_TARGET = 5e-3
# Highest order the run's order analysis cuts (runup_orders.ORDERS) and the flat share of
# its resampler's passband (1 − orders.TRANSITION / 2): the output must reach it at top speed.
CUT_MAX_ORDER = 8.0
PASSBAND_SHARE = 0.8
# ... and the excitation's own orders up to the maps' highest (runup_orders.MAP_MAX_ORDER),
# each with at least this many samples per period (the histories, the per-period envelope and
# the transient view's ≥ 5 frames per period draw the top order from the samples)
MAP_MAX_ORDER = 12.0
MIN_SAMPLES_PER_PERIOD = 8.0
# Explicit stability on the imaginary axis (RK44: |ωh| ≤ 2√2; RK67 taken as the same,
# conservatively) and the margin kept below it.
EXPLICIT_STABILITY = 2.0 * math.sqrt(2.0)
STABILITY_MARGIN = 0.5


@dataclass(frozen=True)
class Scheme:
    """Error model of an explicit scheme: |δλ|/ω ≈ error · (ωh)^order · √(1 + (ωh)²).

    ``error`` is the larger of the frequency-error and growth coefficients measured from
    Exudyn 1.13.6's one-step propagator of ẍ + ω²x = 0 at ωh = 0.2–0.6 (RK67: 6.4e-4 and
    6.2e-4, RK44: 8.2e-3 and 6.9e-3; tests/test_timedomain_steps.py re-measures them);
    ``stages`` right-hand-side evaluations per step.
    """

    order: int
    error: float
    stages: int

    def pole_error(self, x):
        """|δλ|/ω at ωh = x."""
        x = np.asarray(x, float)
        return self.error * x**self.order * np.sqrt(1.0 + x * x)


SCHEMES = {"rk44": Scheme(order=4, error=8.3e-3, stages=4), "rk67": Scheme(order=6, error=6.4e-4, stages=7)}


def sample_rate_needed(max_rpm: float, max_order: float = CUT_MAX_ORDER) -> float:
    """Sample rate [Hz] at which the order analysis passes ``max_order`` at ``max_rpm``
    (its passband ends at `PASSBAND_SHARE` of the time Nyquist order 30 f_s / rpm)."""
    return max_order * max_rpm / (30.0 * PASSBAND_SHARE)


def output_rate_needed(max_rpm: float, orders) -> float:
    """Sample rate [Hz] the run's output needs: the order analysis passes order
    max(`CUT_MAX_ORDER`, the top excited order up to `MAP_MAX_ORDER`) at ``max_rpm``, and the
    top excited order gets `MIN_SAMPLES_PER_PERIOD` samples per period."""
    top = max(orders)
    return max(sample_rate_needed(max_rpm, max(CUT_MAX_ORDER, min(top, MAP_MAX_ORDER))),
               MIN_SAMPLES_PER_PERIOD * top * max_rpm / 60.0)


def response_width(profile, orders, omega_n, zeta) -> np.ndarray:
    """w_n [rad/s]: how narrow the response to the excitation around mode n can get (module
    docstring), per mode.

    Parameters
    ----------
    profile : SpeedProfile
        Its segments up to the run's end.
    orders : sequence of float
        The excitation's engine orders.
    omega_n, zeta : ndarray, shape (n,)
        Undamped circular frequencies [rad/s] and damping ratios of the coupled modes.
    """
    omega_n = np.asarray(omega_n, float)
    floor = np.asarray(zeta, float) * omega_n
    ring = np.maximum(2.0 * floor, 1.0 / profile.duration_s)  # a passed mode's ringing
    width = np.full(omega_n.shape, np.inf)
    segs = [sg for sg in profile.segments() if sg[0] < profile.duration_s] or profile.segments()[:1]
    for t0, t1, w0, a, _ in segs:
        w1 = w0 + a * (min(t1, profile.duration_s) - t0)
        for k in orders:
            lo, hi = k * min(w0, w1), k * max(w0, w1)
            inside = (omega_n >= lo) & (omega_n <= hi)
            dist = np.maximum(lo - omega_n, omega_n - hi)
            swept = np.minimum(np.maximum(floor, math.sqrt(k * abs(a))), np.maximum(ring, floor))
            cand = np.where(inside, swept, np.maximum(dist, floor))
            width = np.minimum(width, cand)
    return width


def error_estimate(scheme: Scheme, h: float, omega_n, width, omega_exc: float) -> float:
    """e(h): the worst relative error of a mode's response (module docstring), with the forced
    response at the highest excitation frequency ``omega_exc`` as one more term (no
    amplification)."""
    omega_n = np.asarray(omega_n, float)
    e = omega_n * scheme.pole_error(omega_n * h) / np.asarray(width, float)
    return float(max(e.max(initial=0.0), scheme.pole_error(omega_exc * h)))


def largest_step(scheme: Scheme, omega_n, width, omega_exc: float, target: float = ACCURACY_TARGET) -> float:
    """The largest h with `error_estimate` ≤ ``target`` [s] (bisection in log h; e is monotonic)."""
    lo, hi = 1e-9, 1.0
    for _ in range(80):
        mid = math.sqrt(lo * hi)
        if error_estimate(scheme, mid, omega_n, width, omega_exc) <= target:
            lo = mid
        else:
            hi = mid
    return lo


@dataclass(frozen=True)
class StepChoice:
    """What `choose_explicit` decided and why.

    Attributes
    ----------
    solver : str
        "rk44" or "rk67".
    step_s : float
        The step [s] (before rounding to a whole number of steps in the run).
    limited_by : str
        "accuracy", "stability" or "output" (the sample rate the order analysis needs).
    error_estimate : float
        e(h) at the chosen step.
    """

    solver: str
    step_s: float
    limited_by: str
    error_estimate: float


def choose_explicit(profile, orders, omega_n, zeta, output_rate_hz=None, schemes=("rk44", "rk67"),
                    target: float = ACCURACY_TARGET) -> StepChoice:
    """Of ``schemes``, the one and its step that reach ``target`` with the fewest right-hand-side
    evaluations, within stability and (when the output is taken at every step, i.e.
    ``output_rate_hz`` None) no larger than 1 / `output_rate_needed`."""
    omega_n = np.asarray(omega_n, float)
    omega_exc = max(orders) * profile.max_rpm * 2 * math.pi / 60.0
    width = response_width(profile, orders, omega_n, zeta)
    w_max = max(omega_n.max(initial=0.0), omega_exc)
    limits = {"stability": STABILITY_MARGIN * EXPLICIT_STABILITY / w_max}
    if output_rate_hz is None:
        limits["output"] = 1.0 / output_rate_needed(profile.max_rpm, orders)
    best = None
    for name in schemes:
        sch = SCHEMES[name]
        cand = dict(limits, accuracy=largest_step(sch, omega_n, width, omega_exc, target))
        why = min(cand, key=cand.get)
        h = cand[why]
        cost = sch.stages / h
        if best is None or cost < best[0]:
            best = (cost, StepChoice(name, h, why, error_estimate(sch, h, omega_n, width, omega_exc)))
    return best[1]


def modal_damping_ratios(m, k, c) -> np.ndarray:
    """ζ_n of the damped system M ẍ + C ẋ + K x = 0, ordered as its undamped frequencies
    (from the eigenvalues of the first-order form: ζ = −Re λ / |λ|)."""
    n = m.shape[0]
    minv = np.linalg.inv(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    lam = np.linalg.eigvals(a)
    lam = lam[lam.imag >= 0]
    lam = lam[np.argsort(np.abs(lam))][:n]
    return np.clip(-lam.real / np.maximum(np.abs(lam), 1e-300), 0.0, 1.0)
