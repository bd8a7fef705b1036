"""Physical concepts as frozen dataclasses of arrays (SI units)."""

from .engine import Engine, inertia_tensor
from .foundation import Foundation
from .mount import Mount, axis_angle_rotation
from .system import MountSystem

__all__ = ["Engine", "Foundation", "Mount", "MountSystem", "axis_angle_rotation", "inertia_tensor"]
