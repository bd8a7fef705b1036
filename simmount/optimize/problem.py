"""Build an optimisation `Problem` from a scenario's ``[optimize]`` and ``[load_cases]`` tables."""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..io.fields import Table
from ..io.scenario import Scenario, speed_grid
from .constraints import Limits, LoadCase
from .objective import Problem
from .variables import TABLE3, DesignSpace

KINDS = ("compression_strain", "shear_strain", "deflection_m")


def _initial_from_mounts(sc: Scenario, names, t: Table) -> dict:
    """Table 3 values of the scenario's current mounts (the optimiser's start)."""
    m = {n: next(mm for mm in sc.system.mounts if mm.name == n) for n in names}
    for n in names:
        md = sc.mount_design.get(n)
        if md is None or md.incline_deg is None:
            raise t.error("mounts", f"mount {n!r} is not given by shape_factor, diameter_m and incline_deg",
                          "mounts defined by rubber geometry and an incline angle")
    o1, o2, o3 = (m[n].offset for n in names)
    if abs(o1[1]) > 1e-9 or abs(o3[0] - o2[0]) > 1e-9 or abs(o3[2] - o2[2]) > 1e-9:
        raise t.error("mounts", "the three mounts do not follow Table 3's layout",
                      "mount1 at (-x1, 0, -z1), mount2 at (x2, y2, -b), mount3 at (x2, -y3, -b)")
    v = {"x1": -o1[0], "z1": -o1[2], "x2": o2[0], "y2": o2[1], "b": -o2[2], "y3": -o3[1]}
    for i, n in enumerate(names, start=1):
        md = sc.mount_design[n]
        v[f"alpha{i}"], v[f"S{i}"], v[f"d{i}"] = md.incline_deg, md.shape_factor, md.diameter
    return v


def front_bending_index(foundation, key, t: Table) -> int:
    """Index of case 3's free mode: ``key`` is a 1-based mode number or the start of a mode name."""
    n = foundation.n_modes
    if isinstance(key, int) and not isinstance(key, bool):
        if not 1 <= key <= n:
            raise t.error("front_bending_mode", f"is {key}", f"a mode number in 1..{n}")
        return key - 1
    if not isinstance(key, str):
        raise t.error("front_bending_mode", f"is {key!r}", "a mode number or the start of a mode name")
    modes = [foundation.mode_name(k) for k in range(n)]
    hits = [k for k, nm in enumerate(modes) if nm.lower().startswith(key.lower())]
    if not hits:
        raise t.error("front_bending_mode", f"{key!r} names no foundation mode",
                      "a mode number or the start of a mode name, one of " + ", ".join(repr(m) for m in modes))
    return hits[0]


def load_cases_from(t: Table) -> tuple:
    cases = []
    for name in t.keys():
        c = t.table(name)
        checks = c.raw("checks", ["strain", "deflection"])
        if not (isinstance(checks, list) and set(checks) <= {"strain", "deflection"}):
            raise c.error("checks", f"is {checks!r}", 'a list from "strain", "deflection"')
        cases.append(LoadCase(name, c.array("accel_g", (3,)), c.array("moment_N_m", (3,), default=[0.0, 0.0, 0.0]),
                              "strain" in checks, "deflection" in checks))
        c.done()
    t.done()
    if not cases:
        raise InputError(t.file, t.path, "is empty", "at least one load case")
    return tuple(cases)


def build_problem(sc: Scenario, case: int) -> Problem:
    """The problem of the paper's case 1, 2 or 3 on scenario ``sc``."""
    if "optimize" not in sc.sections:
        raise InputError(sc.path, "optimize", "missing table", "an [optimize] table (see scenarios/default.toml)")
    if "load_cases" not in sc.sections:
        raise InputError(sc.path, "load_cases", "missing table", "a [load_cases] table (see scenarios/default.toml)")
    t: Table = sc.sections["optimize"]
    names = tuple(t.raw("mounts", ["mount1", "mount2", "mount3"]))
    known = sc.system.mount_names
    if len(names) != 3 or any(n not in known for n in names):
        raise t.error("mounts", f"is {list(names)!r}", f"three mount names from {list(known)}")
    if sc.rubber is None:
        raise InputError(sc.path, "rubber", "missing table", "a [rubber] table (S and d need the rubber model)")
    sym = t.bool("symmetric_front", False)
    point = t.str("response_point", sc.system.response_points[0] if sc.system.response_points else "")
    if point not in sc.system.response_points:
        raise t.error("response_point", f"is {point!r}", f"one of {list(sc.system.response_points)}")
    sp = t.table("speed_rpm", {})
    speed = speed_grid(sp.float("start", 600.0), sp.float("stop", 1400.0), sp.float("step", 10.0), sc.path,
                       sp.path)
    sp.done()
    vt = t.table("variables")
    init = _initial_from_mounts(sc, names, t)
    free = [k for k, _ in TABLE3 if not (sym and k in ("S3", "d3"))]
    lower, upper = [], []
    for k in free:
        lo, hi = vt.array(k, (2,))
        if not lo < hi:
            raise vt.error(k, f"is [{lo:g}, {hi:g}]", "[lower, upper] with lower < upper")
        if not lo <= init[k] <= hi:
            raise vt.error(k, f"bounds [{lo:g}, {hi:g}] exclude the scenario's initial value {init[k]:g}",
                           "bounds around the mounts' current design")
        lower.append(lo)
        upper.append(hi)
    if sym:
        for k in ("S3", "d3"):
            vt.raw(k, None)
    vt.done()
    axes = tuple(sc.mount_design[n].incline_axis for n in names)
    space = DesignSpace(tuple(free), np.array(lower), np.array([init[k] for k in free]), np.array(upper), names,
                        axes, sc.rubber, sym)
    fb = t.raw("front_bending_mode", "Front bending")
    fb_bounds = t.array("front_bending_bounds_hz", (2,), default=[30.0, 50.0], positive=True)
    if case == 3:
        k = front_bending_index(sc.system.foundation, fb, t)
        f0 = float(sc.system.foundation.freq_hz[k])
        if not fb_bounds[0] <= f0 <= fb_bounds[1]:
            raise t.error("front_bending_bounds_hz", f"excludes the mode's {f0:.2f} Hz", "bounds around it")
        space = space.with_foundation_frequency(fb_bounds, f0, k)
    w = t.table("weights_m", {})
    weights = {k: w.float(k, 1.0e-5, nonneg=True) for k in KINDS}
    w.done()
    lt = t.table("limits", {})
    limits = Limits(lt.float("compression_strain", 0.20, positive=True), lt.float("shear_strain", 0.30, positive=True),
                    lt.float("deflection_m", 0.017, positive=True))
    lt.done()
    for k in ("max_evaluations", "global"):
        t.raw(k, None)
    t.done()
    return Problem(space, sc.system, sc.unbalance, speed, point, load_cases_from(sc.sections["load_cases"]),
                   limits, weights, coupled=case != 1)


def search_settings(sc: Scenario) -> dict:
    """``max_evaluations`` and the ``global`` table of ``[optimize]``, checked."""
    data = sc.sections["optimize"].data
    t = Table({k: data[k] for k in ("max_evaluations", "global") if k in data}, sc.path, "optimize")
    out = {"max_evaluations": t.int("max_evaluations", 20000, lo=10)}
    g = t.table("global", {})
    out["global"] = {"seed": g.int("seed", 0), "popsize": g.int("popsize", 12, lo=4), "maxiter": g.int("maxiter", 150, lo=1)}
    g.done()
    return out
