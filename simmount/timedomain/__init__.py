"""Time-domain run-ups in Exudyn (`run_scenario`), logged to Rerun and cross-checked
against the frequency-domain core. Importing this package does not import exudyn or
rerun; `run` does."""

from .runup import RunReport, TimeHistory, run, run_scenario
from .settings import RunSettings, parse_runup
from .speed_profile import SpeedProfile

__all__ = ["RunReport", "RunSettings", "SpeedProfile", "TimeHistory", "parse_runup", "run", "run_scenario"]
