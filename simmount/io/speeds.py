"""Speed grids (``[frf] speed_rpm``, ``[optimize] speed_rpm``, ``frf --rpm``) as checked
settings that know their size before any array exists (the resource guard needs it)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from . import bounds as B
from .fields import Table


@dataclass(frozen=True)
class SpeedGrid:
    """Engine speeds ``start, start + step, …`` up to ``stop`` (included when on the grid) [rpm].

    Attributes
    ----------
    start, stop, step : float
        [rpm], 0 < start ≤ stop, step > 0.
    file, field : str
        Where the grid was given (messages of the resource guard name them).
    """

    start: float
    stop: float
    step: float
    file: str = "<input>"
    field: str = "speed_rpm"

    @property
    def count(self) -> int:
        """Number of speeds, computed without building them."""
        return math.floor((self.stop - self.start) / self.step + 1e-9) + 1

    def values(self) -> np.ndarray:
        """The speeds [rpm], shape (count,)."""
        return self.start + self.step * np.arange(self.count)


def speed_grid(start, stop, step, file, where) -> SpeedGrid:
    """A checked `SpeedGrid`: finite, speeds within `bounds.SPEED_RPM`, step within `bounds.SPEED_STEP_RPM`."""
    lo, hi = B.SPEED_RPM
    vals = (start, stop, step)
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
        raise InputError(file, where, f"is start={start}, stop={stop}, step={step}", "finite numbers")
    if start <= 0 or step <= 0 or stop < start:
        raise InputError(
            file, where, f"is start={start:g}, stop={stop:g}, step={step:g} (an empty range)",
            "0 < start ≤ stop and step > 0",
        )
    if not (lo <= start <= hi and lo <= stop <= hi):
        raise InputError(file, where, f"is start={start:g}, stop={stop:g}", f"speeds in [{lo:g}, {hi:g}] rpm")
    if not B.SPEED_STEP_RPM[0] <= step <= B.SPEED_STEP_RPM[1]:
        raise InputError(file, where, f"has step={step:g}",
                         f"a step in [{B.SPEED_STEP_RPM[0]:g}, {B.SPEED_STEP_RPM[1]:g}] rpm")
    return SpeedGrid(float(start), float(stop), float(step), str(file), where)


def parse_speed_table(t: Table, start: float, stop: float, step: float) -> SpeedGrid:
    """``{ start, stop, step }`` with the given defaults."""
    g = speed_grid(t.float("start", start), t.float("stop", stop), t.float("step", step), t.file, t.path)
    t.done()
    return g


def parse_rpm_range(text: str, file="<command line>", where="--rpm", default_step: float | None = None) -> SpeedGrid:
    """``"START:STOP[:STEP]"`` [rpm] (``--rpm`` of every command) → `SpeedGrid`.

    Without STEP the grid takes ``default_step`` (the scenario's ``[frf]`` step); without a
    default a STEP is required. (``run --rpm`` takes the same syntax and refuses a STEP with
    its reason: `simmount.io.runup_settings.parse_rpm_pair`.)
    """
    expected = "START:STOP[:STEP] in rpm, e.g. 600:6000 or 600:6000:10"
    vals = _numbers(text, file, where, expected)
    if len(vals) == 2:
        if default_step is None:
            raise InputError(file, where, f"is {text!r} (no STEP)", expected.replace("[:STEP]", ":STEP"))
        vals.append(float(default_step))
    if len(vals) != 3:
        raise InputError(file, where, f"is {text!r}", expected)
    return speed_grid(*vals, file=file, where=where)


def _numbers(text, file, where, expected) -> list:
    parts = str(text).split(":")
    try:
        return [float(p) for p in parts]
    except ValueError:
        raise InputError(file, where, f"is {text!r}", expected) from None



def resolve_grid(default: SpeedGrid, speed_rpm) -> SpeedGrid:
    """The grid ``speed_rpm`` names: None → ``default``; a `SpeedGrid` as is; ``"START:STOP[:STEP]"``
    with STEP defaulting to ``default.step``."""
    if speed_rpm is None:
        return default
    if isinstance(speed_rpm, SpeedGrid):
        return speed_rpm
    return parse_rpm_range(speed_rpm, default_step=default.step)


def parse_freq_range(text: str, file="<command line>", where="--freq-hz", default_step: float = 0.1) -> np.ndarray:
    """``"START:STOP[:STEP]"`` [Hz] (``transfer --freq-hz``) → the frequencies, START + k STEP ≤ STOP."""
    expected = (f"START:STOP[:STEP] in Hz, 0 < START <= STOP within [{B.FRF_FREQ_HZ[0]:g}, {B.FRF_FREQ_HZ[1]:g}], "
                f"STEP in [{B.FRF_STEP_HZ[0]:g}, {B.FRF_STEP_HZ[1]:g}], e.g. 1:200:0.1")
    parts = str(text).split(":")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise InputError(file, where, f"is {text!r}", expected) from None
    if len(vals) == 2:
        vals.append(default_step)
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise InputError(file, where, f"is {text!r}", expected)
    a, b, step = vals
    lo, hi = B.FRF_FREQ_HZ
    if not (lo <= a <= b <= hi and B.FRF_STEP_HZ[0] <= step <= B.FRF_STEP_HZ[1]):
        raise InputError(file, where, f"is {text!r}", expected)
    n = math.floor((b - a) / step + 1e-9) + 1
    return a + step * np.arange(n)
