"""Time-domain studies: one Exudyn run-up per sample (e.g. Monte Carlo over the stop gaps).

Distributed like the frequency-domain studies (`run.run_study`), with one sample per
task: each run writes its own ``.rrd`` under ``logs/`` (a new name,
``run-<scenario>-sample<n>-<UTC time>.rrd``, claimed by the run's own preflight) and
one row of results —
peak |F| per mount, peak |u| per response point, whether the run completed (a mount
driven past its travel limit stops a run; the row says so, with the message, and the
study goes on) and the recording's path.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..errors import SimulationError
from .model import system_for_sample


@dataclass(frozen=True)
class TimeStudy:
    """The evaluator of a time-domain study.

    Attributes
    ----------
    scenario : Scenario
        Without its FE structure (the reduced foundation is all a run needs).
    inputs : tuple of StudyInput
    settings : RunSettings
        The scenario's [runup] with the [study.time] overrides.
    nonlinear : dict
        Mount name → `MountNonlinearity` of the scenario (the stops the inputs move).
    logs : str
        Directory of the recordings (on the worker's file system).
    name : str
    record : bool
        Write a .rrd per run.
    force : bool
        Runs past the resource guard's limits (``--force``).
    """

    scenario: object
    inputs: tuple
    settings: object
    nonlinear: dict
    logs: str
    name: str
    record: bool = True
    force: bool = False

    def layout(self) -> dict:
        s = self.scenario.system
        return {"peak_force_N": (("mount",), {"mount": list(s.mount_names)}),
                "peak_response_m": (("point",), {"point": list(s.response_points)}),
                "complete": ((), {}), "rrd": ((), {}), "error": ((), {})}

    def _nonlinear_for(self, changes: dict) -> dict:
        out = dict(self.nonlinear)
        for (mount, axis, key), v in changes.items():
            nl = out[mount]
            a = "pqr".index(axis)
            stop = replace(nl.axes[a], **{key: v})
            out[mount] = replace(nl, axes=tuple(stop if i == a else x for i, x in enumerate(nl.axes)))
        return out

    def evaluate(self, values: np.ndarray, start: int = 0) -> dict:
        from ..timedomain import run

        s = self.scenario.system
        b = values.shape[0]
        force = np.full((b, len(s.mounts)), np.nan)
        resp = np.full((b, len(s.response_points)), np.nan)
        complete = np.zeros(b, bool)
        rrd = np.array([""] * b, dtype=object)
        error = np.array([""] * b, dtype=object)
        for r, v in enumerate(values):
            system, unb, _, changes = system_for_sample(self.scenario, self.inputs, v)
            try:
                rep = run(system, unb, self.settings, nonlinear=self._nonlinear_for(changes),
                          name=f"{self.name}-sample{start + r:06d}", record=self.record, keep_history=False,
                          force=self.force, logs_dir=Path(self.logs), source=self.scenario.path)
            except SimulationError as e:  # the row says why; the study goes on
                error[r] = str(e)
                rrd[r] = str(e.rrd) if e.rrd is not None else ""
                continue
            rrd[r] = str(rep.rrd) if rep.rrd is not None else ""
            complete[r] = True
            force[r] = [rep.peak_mount_force_N[m] for m in s.mount_names]
            resp[r] = [rep.peak_response_disp_m[p] for p in s.response_points]
        return {"peak_force_N": force, "peak_response_m": resp, "complete": complete, "rrd": rrd.astype(str),
                "error": error.astype(str)}

    def run_estimate(self):
        """`simmount.resources.Estimate` of one run (the nominal sample's system)."""
        from .. import resources
        from ..timedomain.runup import resolved_settings

        system = self.scenario.system
        excitation = getattr(self.scenario, "excitation", None) or self.scenario.unbalance
        return resources.runup_estimate(system, resolved_settings(system, excitation, self.settings), self.record)


def time_study(sc, inputs, spec, logs="logs", force: bool = False) -> TimeStudy:
    """The `TimeStudy` of scenario ``sc``: its typed ``runup`` settings with ``spec.time``'s
    overrides, and its mounts' stops (``sc.nonlinear``). A linear scenario (no stops) with
    ``solver = "auto"`` runs the exact solver (`simmount.timedomain.exact_solver`), ~5× faster
    than Exudyn on the default run; one with stops runs Exudyn."""
    settings = sc.runup
    if spec.time.rpm is not None:
        settings = settings.with_rpm(*spec.time.rpm)
    if spec.time.duration_s is not None:
        settings = settings.with_duration(spec.time.duration_s)
    settings = replace(settings, crosscheck=False)  # a study wants the run's peaks, not its self-checks
    nonlinear = dict(sc.nonlinear) if settings.nonlinear else {}
    if settings.solver == "auto" and not any(nl.any() for nl in nonlinear.values()):
        settings = replace(settings, solver="exact")  # a linear scenario: the exact update (docs/runup.md)
    return TimeStudy(replace(sc, structure=None), tuple(inputs), settings, nonlinear, str(logs), sc.name,
                     spec.time.record, force)
