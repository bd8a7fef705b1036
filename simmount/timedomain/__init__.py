"""Time-domain run-ups in Exudyn (`run_scenario`), logged to Rerun and cross-checked
against the frequency-domain core. Importing this package does not import exudyn or
rerun; `run` does. A scenario's ``[runup]`` table is parsed when the scenario loads
(`simmount.io.runup_settings.parse_runup`).

The names below load their modules on first use (PEP 562), so the scenario parser can
import `simmount.timedomain.settings` without loading the orchestration on every command.
"""

from importlib import import_module

_HOMES = {
    "RunReport": "run_report",
    "TimeHistory": "time_history",
    "run": "runup",
    "run_scenario": "runup",
    "RunSettings": "settings",
    "SpeedProfile": "speed_profile",
}

__all__ = ["RunReport", "RunSettings", "SpeedProfile", "TimeHistory", "run", "run_scenario"]


def __getattr__(name):
    if name in _HOMES:
        return getattr(import_module(f".{_HOMES[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
