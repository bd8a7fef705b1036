"""Engine speed profiles ω(t) and the integrated crank phase φ(t) = ∫ω dt.

Every profile is a piecewise-linear rpm(t) table (a linear run-up has two rows,
constant speed two equal rows), so ω(t), φ(t) and their derivatives are exact
closed forms: φ is piecewise quadratic. Beyond the last row the speed is held.

The forcing of Eqs. (12)–(13) is F_z(t) = s(t) · 4 M_p R² ω(t)² / L · cos 2φ(t),
with s(t) an optional smooth ramp-in (0 → 1, C¹, raised cosine); an engine's orders
(`simmount.excitation.OrderLoad`) give f(t) = s(t) Σ_k Re[(c_k ω² + g_k) e^{ikφ(t)}]
(`load_history`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..excitation import Unbalance, engine_load_shape, second_order_force

RPM_TO_RAD_S = 2 * np.pi / 60.0


@dataclass(frozen=True)
class SpeedProfile:
    """Piecewise-linear engine speed.

    Attributes
    ----------
    time_s : ndarray, shape (n,)
        Strictly increasing breakpoints [s], ``time_s[0] == 0``.
    speed_rpm : ndarray, shape (n,)
        Engine (crank) speed at the breakpoints [rpm], > 0.
    ramp_s : float
        Duration of the raised-cosine amplitude ramp-in [s]; 0 for none.
    phase0 : float
        Crank angle at t = 0 [rad].
    max_order : float
        Highest engine order of the excitation (2 for Eqs. 12–13): sets the highest
        excitation frequency.
    """

    time_s: np.ndarray
    speed_rpm: np.ndarray
    ramp_s: float = 0.0
    phase0: float = 0.0
    max_order: float = 2.0

    def __post_init__(self):
        t = np.asarray(self.time_s, float)
        r = np.asarray(self.speed_rpm, float)
        if t.ndim != 1 or t.shape != r.shape or t.size < 2:
            raise ValueError("time_s and speed_rpm must be 1-D of equal length ≥ 2")
        if t[0] != 0.0 or np.any(np.diff(t) <= 0):
            raise ValueError("time_s must start at 0 and increase strictly")
        if np.any(r <= 0):
            raise ValueError("speed_rpm must be positive")
        object.__setattr__(self, "time_s", t)
        object.__setattr__(self, "speed_rpm", r)
        # per segment: start time, ω0, α, φ0 (the hot path of every evaluation: built once)
        segs = self.segments()
        object.__setattr__(self, "_tables", tuple(np.array([sg[i] for sg in segs]) for i in (0, 2, 3, 4)))

    # constructors -------------------------------------------------------
    @staticmethod
    def linear(start_rpm: float, stop_rpm: float, duration_s: float, ramp_s: float = 0.0,
               max_order: float = 2.0) -> SpeedProfile:
        """Linear run-up (or run-down) from ``start_rpm`` to ``stop_rpm`` in ``duration_s``."""
        return SpeedProfile(np.array([0.0, duration_s]), np.array([start_rpm, stop_rpm], float), ramp_s,
                            max_order=max_order)

    @staticmethod
    def constant(speed_rpm: float, duration_s: float, ramp_s: float = 0.0, max_order: float = 2.0) -> SpeedProfile:
        return SpeedProfile(np.array([0.0, duration_s]), np.array([speed_rpm, speed_rpm], float), ramp_s,
                            max_order=max_order)

    @staticmethod
    def table(time_s, speed_rpm, ramp_s: float = 0.0, max_order: float = 2.0) -> SpeedProfile:
        """rpm(t) table, linear between rows."""
        return SpeedProfile(np.asarray(time_s, float), np.asarray(speed_rpm, float), ramp_s, max_order=max_order)

    # evaluation ---------------------------------------------------------
    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    @property
    def max_rpm(self) -> float:
        return float(self.speed_rpm.max())

    @property
    def min_rpm(self) -> float:
        return float(self.speed_rpm.min())

    @property
    def is_constant(self) -> bool:
        return bool(np.all(self.speed_rpm == self.speed_rpm[0]))

    def segments(self):
        """(t0, t1, ω0 [rad/s], α [rad/s²], φ0 [rad]) per segment, the last one open-ended."""
        w = self.speed_rpm * RPM_TO_RAD_S
        t = self.time_s
        a = np.diff(w) / np.diff(t)
        phi = self.phase0 + np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
        out = [(t[i], t[i + 1], w[i], a[i], phi[i]) for i in range(len(a))]
        out.append((t[-1], np.inf, w[-1], 0.0, phi[-1]))
        return out

    def _seg(self, t):
        t = np.asarray(t, float)
        t0s, w0s, als, p0s = self._tables
        if t0s.size == 2 and t.size and t.max() < t0s[1]:  # one segment reached: no lookup
            b = lambda v: np.broadcast_to(v, t.shape)  # noqa: E731
            return t - t0s[0], b(w0s[0]), b(als[0]), b(p0s[0])
        i = np.clip(np.searchsorted(self.time_s, t, side="right") - 1, 0, len(self.time_s) - 1)
        return t - t0s[i], w0s[i], als[i], p0s[i]

    def omega(self, t):
        """Crank speed ω(t) [rad/s]."""
        dt, w0, a, _ = self._seg(t)
        return w0 + a * dt

    def omega_dot(self, t):
        """dω/dt [rad/s²] (piecewise constant)."""
        _, _, a, _ = self._seg(t)
        return a

    def rpm(self, t):
        """Engine speed [rpm]."""
        return self.omega(t) / RPM_TO_RAD_S

    def phase(self, t):
        """Crank angle φ(t) = φ0 + ∫₀ᵗ ω dt [rad], exact."""
        dt, w0, a, p0 = self._seg(t)
        return p0 + w0 * dt + 0.5 * a * dt * dt

    def ramp(self, t, order: int = 1):
        """Amplitude ramp-in s(t) ∈ [0, 1] and its derivatives up to ``order`` (1 or 2) [1/s, 1/s²]."""
        t = np.asarray(t, float)
        if self.ramp_s <= 0:
            return (np.ones_like(t),) + tuple(np.zeros_like(t) for _ in range(order))
        x = np.clip(t / self.ramp_s, 0.0, 1.0)
        inside = (t > 0) & (t < self.ramp_s)
        k = np.pi / self.ramp_s
        s = 0.5 * (1 - np.cos(np.pi * x))
        ds = np.where(inside, 0.5 * k * np.sin(np.pi * x), 0.0)
        if order == 1:
            return s, ds
        return s, ds, np.where(inside, 0.5 * k * k * np.cos(np.pi * x), 0.0)

    def max_excitation_hz(self) -> float:
        """Highest excitation frequency in the profile, order `max_order` at the top speed [Hz]."""
        return self.max_order * self.max_rpm / 60.0


def force_history(u: Unbalance, profile: SpeedProfile, t, order: int = 1):
    """F_z(t) of Eq. (12) with ramp-in and integrated phase, and its time derivatives.

    Parameters
    ----------
    order : {1, 2}
        Highest derivative returned.

    Returns
    -------
    f, f_t[, f_tt] : ndarray [N], [N/s], [N/s²]
        The pitch moment is ``u.moment_arm * f`` (Eq. 13). The speed profile is piecewise
        linear, so ω̈ = 0 inside each segment (at a breakpoint the derivatives are the next
        segment's).
    """
    t = np.asarray(t, float)
    w = profile.omega(t)
    wd = profile.omega_dot(t)
    ph = profile.phase(t)
    s, ds, *d2 = profile.ramp(t, order)
    c = second_order_force(u, 1.0)  # 4 M_p R² / L
    amp = c * w * w
    amp_t = 2 * c * w * wd
    cs, sn = np.cos(2 * ph), np.sin(2 * ph)
    g = amp * cs  # without the ramp
    g_t = amp_t * cs - amp * 2 * w * sn
    f = s * g
    f_t = ds * g + s * g_t
    if order == 1:
        return f, f_t
    # g'' = A'' cos θ − 2 A' θ' sin θ − A θ'' sin θ − A θ'² cos θ, θ = 2φ, A = c ω², A'' = 2 c ω̇²
    g_tt = 2 * c * wd * wd * cs - 2 * amp_t * 2 * w * sn - amp * 2 * wd * sn - amp * 4 * w * w * cs
    return f, f_t, d2[0] * g + 2 * ds * g_t + s * g_tt


def order_coefficients(excitation) -> tuple:
    """(orders (K,), inertial (K, 6), constant (K, 6)) of an engine excitation: order k loads the
    CG with Re[(inertial_k ω² + constant_k) e^{ikφ}], complex [per (rad/s)², as is]."""
    loads = excitation.order_loads()
    k = np.array([ld.order for ld in loads])
    c = np.array([ld.shapes.T @ ld.inertial for ld in loads])
    g = np.array([ld.shapes.T @ ld.constant for ld in loads])
    return k, c, g


def load_history(excitation, profile: SpeedProfile, t, order: int = 1):
    """The excitation's load on the CG as inputs: b(t) = Σ_j shapes[j] u_j(t).

    The paper's `Unbalance`: one input, F_z of `force_history` (unchanged), shape
    (0, 0, 1, 0, l_r, 0). An engine: one input per non-zero component of (F, M),
    u_c(t) = s(t) Σ_k Re[(c_kc ω² + g_kc) e^{ikφ}], the ω̇ terms of the series
    neglected (`simmount.engine.slider_crank`), and its exact time derivatives.

    Parameters
    ----------
    order : {1, 2}
        Highest time derivative returned.

    Returns
    -------
    shapes : ndarray, shape (n_in, 6)
    u, u_t[, u_tt] : ndarray, shape (n_in, S) [N or N m, per s, per s²]
    """
    t = np.asarray(t, float)
    if isinstance(excitation, Unbalance):
        out = force_history(excitation, profile, t, order)
        return (engine_load_shape(excitation)[None, :],) + tuple(f[None, :] for f in out)
    k, c, g = order_coefficients(excitation)
    comps = np.flatnonzero(np.any(c != 0, axis=0) | np.any(g != 0, axis=0))
    w, wd, ph = profile.omega(t), profile.omega_dot(t), profile.phase(t)
    s, ds, *d2 = profile.ramp(t, order)
    e = np.exp(1j * k[:, None] * ph[None, :])  # (K, S)
    ik = 1j * k[:, None, None]
    cc = c[:, comps, None]
    amp = cc * (w * w)[None, None, :] + g[:, comps, None]  # (K, n_in, S)
    amp_t = cc * (2 * w * wd)[None, None, :]
    d1 = amp_t + ik * w[None, None, :] * amp  # d/dt of amp e^{ikφ}, over e^{ikφ}
    val = np.einsum("kcs,ks->cs", amp, e).real
    val_t = np.einsum("kcs,ks->cs", d1, e).real
    out = (np.eye(6)[comps], s * val, ds * val + s * val_t)
    if order == 1:
        return out
    # (amp e^{ikφ})'' = (amp'' + 2ikω amp' + ikω̇ amp − k²ω² amp) e^{ikφ}, amp'' = 2 c ω̇²
    amp_tt = cc * (2 * wd * wd)[None, None, :]
    d2c = amp_tt + 2 * ik * w[None, None, :] * amp_t + ik * wd[None, None, :] * amp + (ik * w[None, None, :]) ** 2 * amp
    val_tt = np.einsum("kcs,ks->cs", d2c, e).real
    return out + (d2[0] * val + 2 * ds * val_t + s * val_tt,)


def force_z_history(excitation, profile: SpeedProfile, t) -> np.ndarray:
    """F_z(t) of the excitation [N] (Eq. 12 for the paper's model), shape (S,)."""
    if isinstance(excitation, Unbalance):
        return force_history(excitation, profile, t)[0]
    shapes, u, _ = load_history(excitation, profile, t)
    return shapes[:, 2] @ u


__all__ = ["RPM_TO_RAD_S", "SpeedProfile", "force_history", "force_z_history", "load_history", "order_coefficients"]
