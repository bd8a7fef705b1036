"""Run settings of a time-domain run-up (`RunSettings`).

Parsed and checked from a scenario's ``[runup]`` table when the scenario loads
(`simmount.io.runup_settings`); every key, unit, default and bound is in
docs/scenario.md. `RunSettings.check_step` holds the checks that need the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from .speed_profile import SpeedProfile

PROFILES = ("linear", "constant", "table")
STARTS = ("harmonic", "ramp", "rest")
SOLVER_NAMES = ("auto", "rk44", "rk67", "generalized_alpha", "exact")
EXUDYN_SOLVERS = ("rk44", "rk67", "generalized_alpha")
DAMPING_NAMES = ("modal", "physical")

# Stability bound |ω h| on the imaginary axis of the explicit schemes (RK44: 2√2;
# RK67 taken as the same, conservatively) and the margin kept below it.
EXPLICIT_STABILITY = {"rk44": 2.0 * np.sqrt(2.0), "rk67": 2.0 * np.sqrt(2.0)}
STABILITY_MARGIN = 0.5
# Implicit generalized-α is unconditionally stable, but a mode with fewer steps per
# period than this is integrated meaninglessly (period error ≫ 1 %).
MIN_STEPS_PER_MODE_PERIOD = 8
# Steps per period of max(f_exc,max, f_mode,max) where ``steps_per_period`` is not given and
# no accuracy rule applies (generalized-α).
DEFAULT_STEPS_PER_PERIOD = 10.0
# The exact solver's input is a quintic over each step, error ≤ (Ωh)⁶/46080 of its amplitude
# (`statespace`): steps per sample so that this stays ≤ EXACT_INPUT_TOL at the highest
# excitation frequency (1 step per 0.5 ms sample at 200 Hz: 1.3e-6).
EXACT_INPUT_TOL = 1e-5


@dataclass(frozen=True)
class RunSettings:
    """Solver and run settings (SI; rpm suffixed).

    Attributes
    ----------
    profile : {"linear", "constant", "table"}
    start_rpm, stop_rpm : float
        Linear run-up end speeds [rpm] (default 600 → 6000).
    speed_rpm : float
        Constant-speed value [rpm].
    table_time_s, table_rpm : ndarray
        rpm(t) table rows [s], [rpm].
    duration_s : float
        Simulated time [s] (linear/constant; a table runs to its last row).
    start : {"harmonic", "ramp", "rest"}
        Initial state: the harmonic solution at the initial speed (no transient at
        constant speed), rest with a raised-cosine force ramp-in over ``ramp_s``, or
        rest with the full force at t = 0 (shows the transient).
    ramp_s : float
        Ramp-in duration [s].
    solver : {"auto", "rk44", "rk67", "generalized_alpha", "exact"}
        The Exudyn scheme, "auto" (see `resolved`: RK44 or RK67, whichever reaches the
        accuracy target with fewer evaluations), or "exact": the exact discrete-time modal
        update of the linear equations (`exact_solver`; linear scenarios only).
    step_s : float or None
        Time step [s]; None: chosen by `resolved` (``auto_step_s``).
    steps_per_period : float or None
        Steps per period of the highest excitation or coupled-mode frequency, instead of
        the accuracy rule (`step_rule`); the rule for generalized-α, default 10.
    output_rate_hz : float or None
        Sample rate of the histories [Hz]; None: every step. Rounded to a whole
        number of steps.
    damping : {"modal", "physical"}
        As in the frequency-domain core.
    chunk_s : float
        Simulated time per Exudyn solve (progress, Ctrl-C granularity) [s].
    nonlinear : bool
        Use the mounts' ``nonlinear`` tables where present.
    crosscheck : bool
        Run the frequency-domain and state-space cross-checks.
    frames_per_s : float or None
        Rate of the transient 3D view in the recording [1/s]; None: every k-th output
        sample keeping ≥ 5 frames per period of the highest excitation frequency (it is
        resolved; a lower rate aliases it, and the view says so).
    display_scale : float or None
        Magnification of engine and frame motion in the 3D view; None: auto.
    frf_points : int
        Speeds at which the core's |F|(rpm) is logged beside the envelope.
    source : str
        The scenario file, named in messages.
    max_order : float
        Highest engine order of the excitation (2: Eqs. 12–13); set by the run from its
        excitation, it scales the highest excitation frequency.
    auto_step_s, exact_substeps, step_note, step_error_estimate :
        Set by `resolved`: the step it chose [s], the exact solver's steps per sample, what
        limited the step (for the report) and the accuracy rule's error estimate there.
    overridden : frozenset of str
        Settings given on the command line (``"rpm"``, ``"duration_s"``, ``"solver"``):
        messages name ``--rpm`` / ``--duration`` / ``--solver`` for them instead of the
        ``[runup]`` key.
    """

    profile: str = "linear"
    start_rpm: float = 600.0
    stop_rpm: float = 6000.0
    speed_rpm: float = 3000.0
    table_time_s: np.ndarray = None
    table_rpm: np.ndarray = None
    duration_s: float = 20.0
    start: str = "harmonic"
    ramp_s: float = 0.5
    solver: str = "auto"
    step_s: float | None = None
    steps_per_period: float | None = None
    output_rate_hz: float | None = None
    damping: str = "modal"
    chunk_s: float = 0.5
    nonlinear: bool = True
    crosscheck: bool = True
    frames_per_s: float | None = None
    display_scale: float | None = None
    frf_points: int = 541
    source: str = "<defaults>"
    mode_max_hz: float | None = None
    overridden: frozenset = frozenset()
    max_order: float = 2.0
    auto_step_s: float | None = None
    exact_substeps: int = 1
    step_note: str = ""
    step_error_estimate: float | None = None

    def speed_profile(self) -> SpeedProfile:
        ramp = self.ramp_s if self.start == "ramp" else 0.0
        k = self.max_order
        if self.profile == "linear":
            return SpeedProfile.linear(self.start_rpm, self.stop_rpm, self.duration_s, ramp, k)
        if self.profile == "constant":
            return SpeedProfile.constant(self.speed_rpm, self.duration_s, ramp, k)
        return SpeedProfile.table(self.table_time_s, self.table_rpm, ramp, k)

    def resolved(self, modes_hz, zeta=0.0, orders=None) -> RunSettings:
        """Settings with ``solver="auto"`` replaced by a concrete scheme and the step chosen.

        Parameters
        ----------
        modes_hz : ndarray, shape (n,)
            Undamped coupled natural frequencies [Hz].
        zeta : float or ndarray, shape (n,)
            Their damping ratios (0: the most conservative).
        orders : sequence of float, optional
            The excitation's engine orders (default ``(max_order,)``).

        An Exudyn RK scheme without ``step_s`` or ``steps_per_period``: the accuracy rule of
        `step_rule` (the largest step whose estimated worst relative error of a mode's
        response is ≤ 5e-3, within stability and the order analysis's sample rate), and for
        "auto" RK44 or RK67, whichever takes fewer right-hand-side evaluations. "exact": the
        sample interval the order analysis needs (or ``output_rate_hz``), divided into
        steps so that the quintic input's error stays ≤ `EXACT_INPUT_TOL`.
        """
        from . import step_rule as sr

        f = np.asarray(modes_hz, float)
        out = replace(self, mode_max_hz=float(f.max()) if f.size else None)
        orders = tuple(orders) if orders is not None else (self.max_order,)
        prof = self.speed_profile()
        if self.solver == "exact":
            fs = self.output_rate_hz or sr.output_rate_needed(prof.max_rpm, orders)
            w_exc = 2 * np.pi * prof.max_excitation_hz()
            x = (46080.0 * EXACT_INPUT_TOL) ** (1 / 6)  # largest Ωh with (Ωh)⁶/46080 ≤ tol
            sub = max(1, math.ceil(w_exc / (fs * x))) if self.step_s is None else 1
            h = self.step_s or 1.0 / (fs * sub)
            return replace(out, auto_step_s=None if self.step_s else h, exact_substeps=sub,
                           step_note="the exact update: step = sample interval / "
                                     f"{sub} (input error ≤ {EXACT_INPUT_TOL:g})")
        if self.step_s is not None or self.steps_per_period is not None or self.solver == "generalized_alpha":
            solver = "rk67" if self.solver == "auto" else self.solver
            return replace(out, solver=solver, step_note="as given" if self.step_s or self.steps_per_period
                           else f"{DEFAULT_STEPS_PER_PERIOD:g} steps per period")
        schemes = ("rk44", "rk67") if self.solver == "auto" else (self.solver,)
        z = np.broadcast_to(np.asarray(zeta, float), f.shape)
        ch = sr.choose_explicit(prof, orders, 2 * np.pi * f, z, self.output_rate_hz, schemes)
        why = {"accuracy": f"accuracy: estimated worst error {ch.error_estimate:.2g} ≤ {sr.ACCURACY_TARGET:g}",
               "stability": "stability of the highest mode",
               "output": f"the order analysis's sample rate (order {sr.CUT_MAX_ORDER:g} at top speed; "
                         f"estimated worst error {ch.error_estimate:.2g})"}[ch.limited_by]
        return replace(out, solver=ch.solver, auto_step_s=ch.step_s, step_note=why,
                       step_error_estimate=ch.error_estimate)

    def with_rpm(self, start_rpm: float, stop_rpm: float) -> RunSettings:
        """Override as from ``--rpm START:STOP`` (equal values: constant speed)."""
        over = self.overridden | {"rpm"}
        if start_rpm == stop_rpm:
            return replace(self, profile="constant", speed_rpm=float(start_rpm), overridden=over)
        return replace(self, profile="linear", start_rpm=float(start_rpm), stop_rpm=float(stop_rpm), overridden=over)

    def with_solver(self, solver: str) -> RunSettings:
        """Override as from ``--solver``."""
        return replace(self, solver=solver, overridden=self.overridden | {"solver"})

    def with_duration(self, duration_s: float) -> RunSettings:
        return replace(self, duration_s=float(duration_s), overridden=self.overridden | {"duration_s"})

    def where(self, key: str) -> tuple:
        """(file, field) naming setting ``key`` in a message: the command line's option when
        it was overridden there, else the scenario's ``runup.<key>``."""
        if key == "duration_s" and "duration_s" in self.overridden and self.profile != "table":
            return "<command line>", "--duration"
        if key in ("start_rpm", "stop_rpm", "speed_rpm") and "rpm" in self.overridden:
            return "<command line>", "--rpm"
        if key == "solver" and "solver" in self.overridden:
            return "<command line>", "--solver"
        if key == "duration_s" and self.profile == "table":
            key = "table_time_s"
        return self.source, f"runup.{key}"

    @property
    def simulated_s(self) -> float:
        return self.speed_profile().duration_s

    def step(self) -> float:
        """The time step [s]: ``step_s``; the step `resolved` chose; or 1 / (steps_per_period ·
        max(f_exc,max, f_mode,max)) — each rounded to a whole number of steps in the run."""
        if self.step_s is not None:
            return self.step_s
        t = self.simulated_s
        if self.auto_step_s is not None:
            return t / math.ceil(t / self.auto_step_s - 1e-9)
        f = max(self.speed_profile().max_excitation_hz(), self.mode_max_hz or 0.0)
        spp = self.steps_per_period or DEFAULT_STEPS_PER_PERIOD
        return t / math.ceil(t * spp * f)  # a whole number of steps in the run

    def output_every(self) -> int:
        """Steps between samples."""
        if self.output_rate_hz is None:
            return self.exact_substeps if self.solver == "exact" else 1
        return max(1, int(round(1.0 / (self.output_rate_hz * self.step()))))

    def check_step(self, f_max_mode_hz: float, file=None) -> None:
        """Raise `InputError` if the run is shorter than two periods of the 2nd order at its
        lowest speed, or the step too large for the highest mode (an Exudyn scheme) or the
        excitation."""
        p = self.speed_profile()
        t_min = 2.0 / (2.0 * p.min_rpm / 60.0)
        if p.duration_s < t_min:
            f, key = self.where("duration_s")
            raise InputError(
                f, key, f"{p.duration_s:g} s is shorter than two periods of the 2nd order at {p.min_rpm:g} rpm",
                f"at least {t_min:.3g} s",
            )
        h = self.step()
        field = "runup.step_s" if self.step_s is not None else "runup.steps_per_period"
        w = 2 * np.pi * f_max_mode_hz
        if self.solver == "auto":
            raise ValueError("resolve solver='auto' first (RunSettings.resolved)")
        if self.solver in EXPLICIT_STABILITY:
            bound = STABILITY_MARGIN * EXPLICIT_STABILITY[self.solver] / w
            if h > bound:
                raise InputError(
                    file or self.source,
                    field,
                    f"time step {h:.3g} s is too large for the highest "
                    f"coupled mode ({f_max_mode_hz:.1f} Hz): {self.solver} needs h ≤ {bound:.3g} s",
                    f"a step ≤ {bound:.3g} s",
                )
        elif self.solver == "generalized_alpha":  # "exact" is exact at any step: no bound from the modes
            bound = 1.0 / (MIN_STEPS_PER_MODE_PERIOD * f_max_mode_hz)
            if h > bound:
                raise InputError(
                    file or self.source,
                    field,
                    f"time step {h:.3g} s leaves fewer than "
                    f"{MIN_STEPS_PER_MODE_PERIOD} steps per period of the highest coupled mode "
                    f"({f_max_mode_hz:.1f} Hz)",
                    f"a step ≤ {bound:.3g} s",
                )
        f_exc = self.speed_profile().max_excitation_hz()
        if h * f_exc > 0.25:
            raise InputError(
                file or self.source,
                field,
                f"time step {h:.3g} s gives fewer than 4 steps per period "
                f"of the highest excitation ({f_exc:.1f} Hz)",
                f"a step ≤ {0.25 / f_exc:.3g} s",
            )
        if self.output_every() * h * f_exc > 0.25:
            raise InputError(
                file or self.source,
                "runup.output_rate_hz",
                f"fewer than 4 samples per excitation period ({f_exc:.1f} Hz)",
                f"≥ {4 * f_exc:.0f} Hz",
            )
