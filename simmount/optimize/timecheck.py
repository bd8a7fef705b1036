"""Issue-5 check of an optimum in the time domain: Exudyn run-ups of the initial and
the optimal design over the objective's speed range, peaks compared with Eq. (15)'s
frequency-domain reduction."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .cases import OptimizationResult
from .objective import Problem
from .variables import apply_design


def time_domain_check(problem: Problem, result: OptimizationResult, duration_s: float = 240.0, record: bool = True,
                      name: str = "optimize") -> dict:
    """Run up initial and optimal designs through ``problem.speed_rpm`` and compare peaks.

    The sweep must be slow against the 0.3 %-damped foundation resonances that set
    |RZ|max, or the run-up never reaches their steady-state peak: a mode of
    half-power bandwidth 2ζf needs ≈ 1/(ζω) to build up, so the default 240 s for
    600→1400 rpm (0.11 Hz/s of 2nd-order frequency) is chosen against the ≈ 0.2 Hz,
    1.5 s of a 35 Hz mode. The peak compared is the largest 2nd-order amplitude of the
    response point's z(t), order-tracked over windows of one excitation period (the
    NVH way of reading a run-up: free vibration of the low, lightly damped body modes
    started by the sweep is at other frequencies and is not the objective). The raw
    max_t |z(t)| is reported beside it.

    Returns
    -------
    dict
        ``peak_initial_m``, ``peak_final_m``, ``reduction_pct_time``,
        ``reduction_pct_freq``, ``difference_points``, ``rrd`` (list of paths).
    """
    from ..timedomain import RunSettings, run
    from ..timedomain.crosscheck import order_track

    settings = replace(RunSettings(), profile="linear", start_rpm=float(problem.speed_rpm[0]),
                       stop_rpm=float(problem.speed_rpm[-1]), duration_s=duration_s)
    j = problem.system.response_points.index(problem.response_point)
    peaks, raw, rrds = [], [], []
    space = problem.space
    for tag, x in (("initial", space.initial), (f"case{result.case}", np.array([result.final[k] for k in space.names]))):
        s = apply_design(space, problem.system, x)
        rep = run(s, problem.unbalance, settings, name=f"{name}-{tag}", record=record)
        h = rep.history
        tr = order_track(h.time_s, h.phase, h.rpm, h.response_disp[j, 2])
        peaks.append(float(np.abs(tr.amplitude).max()))
        raw.append(float(np.abs(h.response_disp[j, 2]).max()))
        rrds.append(str(rep.rrd) if rep.rrd else None)
    red_t = 100.0 * (peaks[0] - peaks[1]) / peaks[0]
    return {
        "peak_initial_m": peaks[0], "peak_final_m": peaks[1], "reduction_pct_time": red_t,
        "reduction_pct_freq": result.reduction_pct, "difference_points": red_t - result.reduction_pct,
        "raw_peak_initial_m": raw[0], "raw_peak_final_m": raw[1], "duration_s": duration_s, "rrd": rrds,
    }
