"""The whole mount system: engine, mounts, foundation and response points."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .engine import Engine
from .foundation import Foundation


@dataclass(frozen=True)
class MountSystem:
    """Engine on mounts over a modal foundation; the one object every analysis
    (frequency domain, Exudyn run-up, optimiser) is built from.

    Attributes
    ----------
    engine : Engine
    mounts : tuple of Mount
    foundation : Foundation
        ``n_modes == 0`` for rigid ground.
    response_points : tuple of str
        Foundation points whose displacement is reported (passenger compartment).
    modal_damping_ratio : float
        ζ applied to every coupled mode in Eq. (14) (paper: 0.003).
    """

    engine: Engine
    mounts: tuple
    foundation: Foundation
    response_points: tuple = ()
    modal_damping_ratio: float = 0.003

    @property
    def n_dof(self) -> int:
        """Number of DOFs of Eq. (11): foundation modes then 6 engine DOFs."""
        return self.foundation.n_modes + 6

    @property
    def mount_names(self) -> tuple:
        return tuple(m.name for m in self.mounts)

    def with_foundation(self, foundation: Foundation) -> MountSystem:
        return replace(self, foundation=foundation)

    def with_rigid_foundation(self) -> MountSystem:
        return replace(self, foundation=self.foundation.rigid())

    def with_mounts(self, mounts) -> MountSystem:
        return replace(self, mounts=tuple(mounts))

    def with_engine(self, engine: Engine) -> MountSystem:
        return replace(self, engine=engine)

    def mount_points_global(self) -> np.ndarray:
        """Mount attachment points in vehicle axes [m], shape (n_mounts, 3)."""
        return self.engine.cg + np.array([m.offset for m in self.mounts])
