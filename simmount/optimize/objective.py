"""Objective of Eq. (15): |RZ|max of the passenger-compartment centre plus exterior penalties."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assembly import assemble
from ..excitation import Unbalance, crank_speed, engine_load_shape, excitation_frequency, second_order_force
from ..model import MountSystem
from ..modes import undamped_modes
from ..response import engine_load, foundation_response_to_mount_forces, modal_frf
from .constraints import Limits, constraint_values, exterior_penalty
from .variables import DesignSpace, apply_design

#: Tolerance on the normalised constraints g = value / limit − 1 for "feasible".
FEASIBILITY_TOL = 1e-6

#: The paper's three cases (§V).
CASES = {
    1: "coupling neglected: rigid-foundation mount forces applied to the foundation model",
    2: "coupled, 24 foundation modes",
    3: "coupled, foundation front-bending frequency free",
}


@dataclass(frozen=True)
class Problem:
    """One optimisation problem (Eq. 15) over a design space.

    Attributes
    ----------
    space : DesignSpace
    system : MountSystem
        The base system; `apply_design` sets the variables on it.
    unbalance : Unbalance
    speed_rpm : ndarray, shape (S,)
        Speeds of the objective (paper: 600–1400 rpm).
    response_point : str
    load_cases : tuple of LoadCase
    limits : Limits
    weights : dict
        W_i per constraint kind [m].
    coupled : bool
        False for case 1 (rigid-foundation forces drive the foundation model).
    """

    space: DesignSpace
    system: MountSystem
    unbalance: Unbalance
    speed_rpm: np.ndarray
    response_point: str
    load_cases: tuple
    limits: Limits
    weights: dict
    coupled: bool = True


@dataclass(frozen=True)
class Evaluation:
    """Objective terms at one design.

    Attributes
    ----------
    rz_max : float
        max over the speeds of |z| at the response point [m] (|RZ|max of Table 5),
        in the model the problem optimises (rigid-forces view for case 1).
    penalty : float
        Σ W_i (|g_i| + g_i) [m].
    constraints : dict
        ``{"<case>/<mount>/<kind>": (g, value)}``.
    """

    rz_max: float
    penalty: float
    constraints: dict

    @property
    def total(self) -> float:
        return self.rz_max + self.penalty

    @property
    def feasible(self) -> bool:
        """All g ≤ 1e-6: within one part per million of every limit. An exterior penalty
        (Eq. 15) leaves an optimum on an active constraint just outside it, by about
        (∂|RZ|/∂g) / 2W; at W = 1e-4 m that is ~1e-7 here (17.0000015 mm for 17 mm)."""
        return all(g <= FEASIBILITY_TOL for g, _ in self.constraints.values())


def _with_resonances(speed_rpm, omega_n) -> np.ndarray:
    """The speed grid plus the speeds whose 2nd order hits a natural frequency in the range.

    With ζ = 0.3 % a resonance peak is 2ζf wide (0.2 Hz, 6 rpm at 35 Hz): a 10 rpm grid
    can miss it, and an optimiser would learn to park resonances between grid points.
    Adding Ω = ω_n (the peak of a lightly damped mode to O(ζ²)) makes max over the
    grid the max over the continuous range.
    """
    rpm_n = np.asarray(omega_n) / (2 * np.pi) * 30.0
    inside = rpm_n[(rpm_n > speed_rpm[0]) & (rpm_n < speed_rpm[-1])]
    return np.union1d(speed_rpm, inside)


def response_amplitude(system: MountSystem, unbalance: Unbalance, speed_rpm, point: str, coupled: bool = True,
                       resonances: bool = True) -> tuple:
    """|z| of ``point`` over the speeds [m] — the lean path of the optimiser.

    ``coupled=False``: the case-1 model (engine on rigid ground; its mount forces drive the
    foundation), as `simmount.response.rigid_foundation_response`.

    Returns
    -------
    speed_rpm, z : ndarray, shape (S',)
        The speeds (the grid plus, with ``resonances``, the resonance speeds inside it,
        see `_with_resonances`) and the amplitudes there.
    """
    speed_rpm = np.asarray(speed_rpm, float)
    j = system.response_points.index(point)
    zeta = system.modal_damping_ratio
    if coupled:
        mats = assemble(system, with_damping=False)
        wn, u = undamped_modes(mats.m, mats.k)
        sp = _with_resonances(speed_rpm, wn) if resonances else speed_rpm
        omega = excitation_frequency(sp)
        load = engine_load(system, engine_load_shape(unbalance))
        z = modal_frf(mats.response_phi[j, 2][None, :], u, wn, np.full(wn.shape, zeta), load, omega)[0]
        return sp, np.abs(z) * second_order_force(unbalance, crank_speed(sp))
    rigid = system.with_rigid_foundation()
    mats = assemble(rigid, with_damping=False)
    wn, u = undamped_modes(mats.m, mats.k)
    sp = _with_resonances(speed_rpm, np.concatenate([wn, system.foundation.omega])) if resonances else speed_rpm
    omega = excitation_frequency(sp)
    nm = len(system.mounts)
    defl = modal_frf(mats.mount_b.reshape(3 * nm, 6), u, wn, np.full(wn.shape, zeta), engine_load_shape(unbalance),
                     omega).reshape(nm, 3, -1)
    force = np.einsum("mij,mjs->mis", mats.mount_k, defl) * second_order_force(unbalance, crank_speed(sp))
    z = foundation_response_to_mount_forces(system, force, omega)[j, 2]
    return sp, np.abs(z)


def evaluate(problem: Problem, x) -> Evaluation:
    """Eq. (15) at design ``x`` (variables in their units)."""
    s = apply_design(problem.space, problem.system, x)
    v = problem.space.as_dict(x)
    design = {name: (v[f"S{i}"], v[f"d{i}"]) for i, name in enumerate(problem.space.mount_names, start=1)}
    g = constraint_values(s, design, problem.load_cases, problem.limits)
    rz = float(response_amplitude(s, problem.unbalance, problem.speed_rpm, problem.response_point,
                                  problem.coupled)[1].max())
    return Evaluation(rz, exterior_penalty(g, problem.weights), g)


def coupled_rz_max(problem: Problem, x) -> float:
    """|RZ|max of design ``x`` in the coupled model (how every case is finally judged)."""
    s = apply_design(problem.space, problem.system, x)
    return float(response_amplitude(s, problem.unbalance, problem.speed_rpm, problem.response_point, True)[1].max())
