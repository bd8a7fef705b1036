"""The forcing of the Exudyn model as exudyn.symbolic expressions of time.

No exudyn import here: the symbolic module comes in as ``esym`` (as in
`nonlinear.symbolic_mount_force`), so the `exudyn_*` modules stay its only importers.
Both forms use the exact piecewise crank phase of the speed profile,
φ = p0 + ω0 (t − t0) + α (t − t0)² / 2 (the force must use the integrated phase).
"""

from __future__ import annotations

import numpy as np

from ..excitation import Unbalance, second_order_force
from .speed_profile import SpeedProfile


def run_segments(profile: SpeedProfile) -> list:
    """The profile's segments that a run of ``profile.duration_s`` reaches: the open-ended hold
    after the last row starts at the run's end, where the last segment's closed form takes the
    same values (ω and φ are continuous), so it is left out of the expressions (an
    ``IfThenElse`` fewer per evaluation, ~1 µs per RK67 step)."""
    segs = profile.segments()
    return [sg for sg in segs if sg[0] < profile.duration_s] or segs[:1]


def _segment_terms(t, t0, w0, a, p0):
    """ω = w0 + a (t − t0) and φ = p0 + (t − t0) (w0 + a (t − t0)/2), as expressions of t."""
    dt = t if t0 == 0.0 else t - t0
    w = w0 + a * dt if a else w0
    ph = p0 + dt * (w0 + (0.5 * a) * dt) if a else p0 + w0 * dt
    return w, ph


def paper_force_function(unbalance: Unbalance, profile: SpeedProfile, esym):
    """Python closure F_z(t) written with exudyn.symbolic operations (Eq. 12), over the
    segments the run reaches (`run_segments`)."""
    c = float(second_order_force(unbalance, 1.0))
    segs = run_segments(profile)
    ramp = float(profile.ramp_s)

    def fz(t):
        # piecewise: ω = w0 + a (t − t0), φ = p0 + w0 (t − t0) + a (t − t0)²/2
        expr = None
        for t0, t1, w0, a, p0 in reversed(segs):
            w, ph = _segment_terms(t, float(t0), float(w0), float(a), float(p0))
            val = c * w * w * esym.cos(2.0 * ph)
            expr = val if expr is None else esym.IfThenElse(t < float(t1), val, expr)
        if ramp > 0:
            s = 0.5 - 0.5 * esym.cos(np.pi / ramp * t)
            expr = esym.IfThenElse(t < ramp, s * expr, expr)
        return expr

    return fz


def _segment_state(segs, t):
    """ω and φ of each profile segment as symbolic expressions of t (innermost: the last)."""
    return [(float(t1), *_segment_terms(t, float(t0), float(w0), float(a), float(p0))) for t0, t1, w0, a, p0 in segs]


def engine_component_function(terms, profile: SpeedProfile, esym):
    """Closure t → s(t) Σ_k [(A_k ω² + B_k) cos kφ − (C_k ω² + D_k) sin kφ] in exudyn.symbolic,
    ``terms`` = [(k, A, B, C, D)] (the real and imaginary parts of c_k and g_k), over the
    segments the run reaches (`run_segments`)."""
    segs = run_segments(profile)
    ramp = float(profile.ramp_s)

    def part(x, y, w2):  # x ω² + y, skipping zero parts
        if x and y:
            return x * w2 + y
        return x * w2 if x else y

    def f(t):
        expr = None
        for t1, w, ph in reversed(_segment_state(segs, t)):
            w2 = w * w
            val = None
            for k, a, b, c, d in terms:
                for coef, trig in ((part(a, b, w2), esym.cos), (part(c, d, w2), esym.sin)):
                    if isinstance(coef, float) and coef == 0.0:
                        continue
                    term = coef * trig(k * ph)
                    if trig is esym.sin:
                        term = -term
                    val = term if val is None else val + term
            expr = val if expr is None else esym.IfThenElse(t < t1, val, expr)
        if ramp > 0:
            s = 0.5 - 0.5 * esym.cos(np.pi / ramp * t)
            expr = esym.IfThenElse(t < ramp, s * expr, expr)
        return expr

    return f
