"""simmount: engine-mount systems on a flexible foundation (Lee, Yim & Lee 2001 and beyond).

The Python API (docs/api.md)::

    import simmount
    sc = simmount.load_scenario("scenarios/default.toml")
    m = simmount.modes(sc)                       # ModesResult
    r = simmount.frf(sc, speed_rpm="600:6000:10")  # FrfResult
    r.to_json(); r.to_xarray(); r.to_dataframe(); r.plot()

Functions: `load_scenario`, `modes`, `frf`, `transfer`, `static`, `run`, `optimize`, `study`;
their results: `ModesResult`, `FrfResult`, `TransferResult`, `StaticResult`, `RunResult`,
`OptimizeResult`, `StudyResult`. Every name loads its module on first use, so ``import simmount`` imports
nothing heavy (no numpy even; exudyn, rerun, matplotlib and dask only when a function
needs them).

Five API names are also the names of modules of the package (`simmount.modes`,
`simmount.transfer`, `simmount.static`, `simmount.optimize`, `simmount.study`). The attribute is the API
function; the modules stay importable with ``from`` (``from simmount.modes import
coupled_modes``, ``from simmount.optimize import cases``); only reaching them through the
attribute (``import simmount.optimize.cases as c``, ``simmount.study.run.analyse``) no
longer works, the first step being the function (docs/api.md).
"""

from __future__ import annotations

import sys
import types
from importlib import import_module

_FUNCTIONS = ("load_scenario", "modes", "frf", "transfer", "static", "run", "optimize", "study")
_RESULTS = ("ModesResult", "FrfResult", "TransferResult", "StaticResult", "RunResult", "OptimizeResult",
            "StudyResult")

__all__ = [*_FUNCTIONS, *_RESULTS]


def __getattr__(name):
    if name in _FUNCTIONS:
        return getattr(import_module(".api", __name__), name)
    if name in _RESULTS:
        return getattr(import_module(".results", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)


class _Package(types.ModuleType):
    """The package module, which keeps its API functions when a same-named submodule is imported.

    Importing ``simmount.modes`` (the module) makes the import system set the attribute
    ``simmount.modes`` to it; here that assignment is skipped, the module stays in
    ``sys.modules`` (so every ``from simmount.modes import …`` works) and the attribute
    keeps resolving, through `__getattr__`, to the API function.
    """

    def __setattr__(self, name, value):
        if name in _FUNCTIONS and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
