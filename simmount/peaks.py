"""Exact peaks of a response over a speed range.

A peak read off a speed grid is only as good as the grid: with ζ = 0.3 % a resonance is
2ζf wide (5 rpm at 850 rpm for the 2nd order), so a 10 rpm grid can fall anywhere on its
flank. Here every peak is found on the grid **plus** every resonance speed the caller
names (60 f_n / k for each coupled natural frequency f_n and each order k), and each local
maximum near the top is then refined by zooming in on it until the bracket is narrower than
`MIN_WIDTH_RPM`; the last zoom step's change of the value is the convergence measure
(below `RTOL` = 1e-4, ten times tighter than the 0.1 % the outputs promise).

Pure numerics over a callable (`find_peaks`); the response-specific evaluators live in
`simmount.response_peaks`. Nothing here knows about mounts or modes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Convergence of a refined peak: relative change of the value in the last zoom step.
RTOL = 1e-4
#: Refinement stops when the bracket around the peak is narrower than this [rpm].
MIN_WIDTH_RPM = 1e-3
#: Points sampled per bracket and zoom step (the bracket shrinks ~8x per step).
N_ZOOM = 17
#: Zoom steps at most (from a 100 rpm bracket to 1e-3 rpm takes ~6).
MAX_STEPS = 40
#: Local maxima whose seed value is at least this fraction of the channel's seed maximum are
#: refined: a peak sampled off its top on the grid can end higher than the grid's best.
KEEP = 0.3

METHOD = ("found on the speed grid plus every coupled resonance speed 60 f_n / k of each order k, "
          f"each local maximum refined by zooming ({N_ZOOM} points per step) to a bracket below "
          f"{MIN_WIDTH_RPM:g} rpm; converged when the last step changed the value by less than {RTOL:g}")


@dataclass(frozen=True)
class Seed:
    """A speed where a peak may be: a resonance speed and what resonates there.

    Attributes
    ----------
    speed_rpm : float
    label : str
        E.g. ``"coupled mode 9 (engine pitch 72%, 28.36 Hz) x order 2"``.
    freq_hz : float
        The natural frequency met [Hz] (NaN if not a resonance).
    order : float
        The engine order meeting it (NaN if none).
    mode : int
        The mode's number, 1-based (0 if none).
    """

    speed_rpm: float
    label: str
    freq_hz: float = float("nan")
    order: float = float("nan")
    mode: int = 0


@dataclass(frozen=True)
class Peak:
    """The maximum of one channel over a speed range.

    Attributes
    ----------
    value : float
        The refined maximum (the channel's unit).
    speed_rpm : float
        Where it is [rpm].
    found : str
        The seed the winning local maximum started from: ``"grid"``, ``"range start"``,
        ``"range end"`` or a resonance `Seed`'s label.
    seed_rpm : float
        That seed's speed [rpm].
    grid_value, grid_speed_rpm : float
        The maximum over the speed grid alone and its speed (what a plain grid reports).
    steps : int
        Zoom steps of the refinement (0: the peak is at an end of the range, or not finite).
    converged : bool
        The last zoom step changed the value by less than `RTOL` (relative), or the peak is at
        an end of the range (nothing to refine).
    """

    value: float
    speed_rpm: float
    found: str
    seed_rpm: float
    grid_value: float
    grid_speed_rpm: float
    steps: int
    converged: bool

    def how(self) -> str:
        """How the peak was found, one phrase (printed beside it)."""
        if self.found in ("range start", "range end"):
            return f"at the {self.found}"
        seed = f"grid speed {self.seed_rpm:.1f} rpm" if self.found == "grid" else self.found
        if self.steps == 0:
            return f"{seed} (not refined)"
        state = "converged" if self.converged else "NOT converged"
        return f"from {seed}, refined ({self.steps} zoom steps, {state})"

    def to_json(self) -> dict:
        return {"value": self.value, "speed_rpm": self.speed_rpm, "found": self.found, "seed_rpm": self.seed_rpm,
                "grid_value": self.grid_value, "grid_speed_rpm": self.grid_speed_rpm,
                "refine_steps": self.steps, "converged": self.converged}


def resonance_seeds(freq_hz, labels, orders, lo_rpm: float, hi_rpm: float, what: str = "coupled mode") -> tuple:
    """The speeds where order k meets natural frequency f_n: 60 f_n / k, inside [lo, hi].

    Parameters
    ----------
    freq_hz : ndarray, shape (n,)
        Natural frequencies [Hz].
    labels : sequence of str, length n
        What each mode is (printed in `Peak.found`).
    orders : sequence of float
        Engine orders k [per revolution].
    lo_rpm, hi_rpm : float
        The speed range [rpm].

    Returns
    -------
    tuple of Seed, ascending in speed
    """
    out = []
    for k in orders:
        for r, (f, lab) in enumerate(zip(np.asarray(freq_hz, float), labels)):
            s = 60.0 * f / k
            if lo_rpm <= s <= hi_rpm:
                out.append(Seed(float(s), f"{what} {r + 1} ({lab}, {f:.2f} Hz) x order {k:g}", float(f), float(k),
                                r + 1))
    return tuple(sorted(out, key=lambda sd: sd.speed_rpm))


def find_peaks(evaluate, grid_rpm, seeds=(), rtol: float = RTOL, min_width: float = MIN_WIDTH_RPM) -> tuple:
    """The refined maximum of every channel of ``evaluate`` over the range of ``grid_rpm``.

    Parameters
    ----------
    evaluate : callable(speed_rpm) -> ndarray, shape (n_channels, S)
        The channels' magnitudes (≥ 0) at speeds ``speed_rpm`` (shape (S,)) [rpm]; called a few
        times with many speeds at once.
    grid_rpm : ndarray, shape (S0,)
        The speed grid; its first and last speeds bound the range [rpm].
    seeds : sequence of Seed
        Extra speeds (resonances); those outside the range are dropped.
    rtol : float
        Convergence tolerance of the value (relative), see `Peak.converged`.
    min_width : float
        Refinement stops below this bracket width (the unit of ``grid_rpm``; default
        `MIN_WIDTH_RPM`; the same finder works over frequencies in Hz).

    Returns
    -------
    tuple of Peak, one per channel
    """
    grid = np.unique(np.asarray(grid_rpm, float))
    lo, hi = float(grid[0]), float(grid[-1])
    label = {float(s): "grid" for s in grid}
    for sd in seeds:
        if lo < sd.speed_rpm < hi:
            label.setdefault(float(sd.speed_rpm), sd.label)
    label[lo], label[hi] = "range start", "range end"
    speeds = np.array(sorted(label))
    values = np.asarray(evaluate(speeds), float)
    on_grid = np.isin(speeds, grid)
    n_ch = values.shape[0]
    brackets = []  # [channel, a, b, best value, best speed, seed label, steps, last change, seed speed]
    results: list = [None] * n_ch
    for c in range(n_ch):
        v = values[c]
        gv = np.where(on_grid, v, -np.inf)
        g = int(np.argmax(gv))
        grid_best = (float(v[g]), float(speeds[g]))
        if not np.all(np.isfinite(v)):
            k = int(np.flatnonzero(~np.isfinite(v))[0])
            results[c] = Peak(float("inf"), float(speeds[k]), label[float(speeds[k])], float(speeds[k]), *grid_best,
                              0, False)
            continue
        vmax = v.max()
        left = np.r_[True, v[1:] >= v[:-1]]
        right = np.r_[v[:-1] >= v[1:], True]
        cand = np.flatnonzero(left & right & (v >= KEEP * vmax))
        entries = []
        for i in cand:
            a, b = speeds[max(i - 1, 0)], speeds[min(i + 1, speeds.size - 1)]
            change = np.inf if b - a > min_width else 0.0  # a bracket already this narrow is done
            entries.append([c, a, b, float(v[i]), float(speeds[i]), label[float(speeds[i])], 0, change,
                            float(speeds[i])])
        brackets += entries
        results[c] = grid_best  # placeholder until the brackets are refined
    active = [e for e in brackets if e[2] - e[1] > min_width]
    for _ in range(MAX_STEPS):
        if not active:
            break
        pts = [np.union1d(np.linspace(e[1], e[2], N_ZOOM), [e[4]]) for e in active]
        vals = np.asarray(evaluate(np.concatenate(pts)), float)
        start = 0
        for e, x in zip(active, pts):
            y = vals[e[0], start:start + x.size]
            start += x.size
            j = int(np.argmax(y))
            e[7] = abs(y[j] - e[3]) / max(abs(y[j]), 1e-300)
            if y[j] >= e[3]:
                e[3], e[4] = float(y[j]), float(x[j])
            j = int(np.searchsorted(x, e[4]))
            e[1], e[2] = x[max(j - 1, 0)], x[min(j + 1, x.size - 1)]
            e[6] += 1
        active = [e for e in active if e[2] - e[1] > min_width]
    out = []
    for c in range(n_ch):
        if isinstance(results[c], Peak):
            out.append(results[c])
            continue
        grid_best = results[c]
        mine = [e for e in brackets if e[0] == c]
        best = max(mine, key=lambda e: e[3])
        at_end = best[5] in ("range start", "range end") and best[4] in (lo, hi)
        converged = at_end or best[7] < rtol
        out.append(Peak(best[3], best[4], best[5], best[8], grid_best[0], grid_best[1], best[6], bool(converged)))
    return tuple(out)
