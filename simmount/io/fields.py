"""Typed, checked access to a parsed TOML table.

Every getter names the file and the dotted field path in its `InputError`, so a
user can find the line. Tables are consumed: `Table.done()` reports keys nobody
asked for ("unknown field"), which catches typos.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

_MISSING = object()


class Table:
    """A view of one TOML table with its file and path.

    Parameters
    ----------
    data : dict
    file : str or Path
        Reported in errors.
    path : str
        Dotted field path of this table ("" at the top).
    """

    def __init__(self, data: dict, file, path: str = ""):
        if not isinstance(data, dict):
            raise InputError(file, path or "<top>", f"is a {type(data).__name__}", "a table")
        self.data = data
        self.file = file
        self.path = path
        self._used: set = set()

    def field(self, key: str) -> str:
        return f"{self.path}.{key}" if self.path else key

    def error(self, key: str, problem: str, expected: str | None = None) -> InputError:
        return InputError(self.file, self.field(key), problem, expected)

    def has(self, key: str) -> bool:
        return key in self.data

    def keys(self):
        return list(self.data.keys())

    def raw(self, key: str, default=_MISSING):
        self._used.add(key)
        if key not in self.data:
            if default is _MISSING:
                raise self.error(key, "missing field")
            return default
        return self.data[key]

    def table(self, key: str, default=_MISSING) -> Table:
        v = self.raw(key, {} if default is not _MISSING else _MISSING)
        if not isinstance(v, dict):
            raise self.error(key, f"is a {type(v).__name__}", "a table")
        return Table(v, self.file, self.field(key))

    def tables(self, key: str, default=_MISSING) -> list:
        """An array of tables (``[[key]]``) or a table of tables (``[key.name]``); ``default``: optional, none."""
        v = self.raw(key, [] if default is not _MISSING else _MISSING)
        if isinstance(v, list) and all(isinstance(x, dict) for x in v):
            return [Table(x, self.file, f"{self.field(key)}[{i}]") for i, x in enumerate(v)]
        if isinstance(v, dict) and all(isinstance(x, dict) for x in v.values()):
            return [Table(x, self.file, f"{self.field(key)}.{k}") for k, x in v.items()]
        raise self.error(key, f"is a {type(v).__name__}", "an array of tables")

    def float(self, key: str, default=_MISSING, *, positive=False, nonneg=False, lo=None, hi=None) -> float:
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise self.error(key, f"is {v!r} ({type(v).__name__})", "a number")
        v = float(v)
        if not math.isfinite(v):
            raise self.error(key, f"is {v}", "a finite number")
        if positive and v <= 0:
            raise self.error(key, f"is {v:g}", "a positive number")
        if nonneg and v < 0:
            raise self.error(key, f"is {v:g}", "a number ≥ 0")
        if lo is not None and v < lo or hi is not None and v > hi:
            raise self.error(key, f"is {v:g}", f"a number in [{lo}, {hi}]")
        return v

    def int(self, key: str, default=_MISSING, *, lo=None, hi=None) -> int:
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, int):
            raise self.error(key, f"is {v!r} ({type(v).__name__})", "an integer")
        if lo is not None and v < lo or hi is not None and v > hi:
            raise self.error(key, f"is {v}", f"an integer in [{lo}, {hi}]")
        return v

    def str(self, key: str, default=_MISSING, *, choices=None) -> str:
        v = self.raw(key, default)
        if not isinstance(v, str):
            raise self.error(key, f"is {v!r} ({type(v).__name__})", "a string")
        if choices is not None and v not in choices:
            raise self.error(key, f"is {v!r}", "one of " + ", ".join(repr(c) for c in choices))
        return v

    def bool(self, key: str, default=_MISSING) -> bool:
        v = self.raw(key, default)
        if not isinstance(v, bool):
            raise self.error(key, f"is {v!r} ({type(v).__name__})", "true or false")
        return v

    def array(self, key: str, shape=None, default=_MISSING, *, positive=False, nonneg=False) -> np.ndarray:
        """A numeric array; ``shape`` may contain None for free axes."""
        v = self.raw(key, default)
        try:
            raw = np.array(v)
            a = np.array(v, dtype=float)
        except (TypeError, ValueError):
            raise self.error(key, f"is {v!r}", "an array of numbers") from None
        if raw.dtype.kind not in "iuf":  # booleans, strings, ragged lists
            raise self.error(key, f"is {v!r}", "an array of numbers")
        if shape is not None:
            ok = a.ndim == len(shape) and all(s is None or s == n for s, n in zip(shape, a.shape))
            if not ok:
                want = "(" + ", ".join("n" if s is None else str(s) for s in shape) + ")"
                raise self.error(key, f"has shape {a.shape}", f"shape {want}")
        if not np.all(np.isfinite(a)):
            raise self.error(key, "contains non-finite values", "finite numbers")
        if positive and np.any(a <= 0):
            raise self.error(key, f"has a value {a[a <= 0].flat[0]:g}", "positive numbers")
        if nonneg and np.any(a < 0):
            raise self.error(key, f"has a value {a[a < 0].flat[0]:g}", "numbers ≥ 0")
        return a

    def done(self) -> None:
        """Raise for the first key that no getter consumed."""
        for k in self.data:
            if k not in self._used:
                raise self.error(k, "unknown field", "one of " + ", ".join(sorted(self._used)) if self._used else None)
