"""Modal reduction of the structure model to a `simmount.model.Foundation`.

``correction="none"`` keeps the first N normal modes (the paper's 24).
``correction="residual"`` adds modal truncation augmentation: the static
responses to unit forces at the engine-mount attach points (3 per point),
M-orthogonalised against the kept modes, then a Rayleigh–Ritz solution in the
span of [kept modes, residual vectors]. The result is N + 3 n_attach
M-orthonormal pseudo-modes that diagonalise the reduced K and M, so the
frequency-domain core carries them like real modes (no change to Eq. 11).
The static flexibility at the attach points is then exact (Craig & Bampton's
residual attachment modes; Dickens, Nakagawa & Wittbrodt, "A critique of mode
acceleration and modal truncation augmentation methods", JSV 1997).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..model import Foundation
from .classify import classify_modes
from .eigen import lowest_modes
from .frame import StructureModel

CORRECTIONS = ("none", "residual")


def static_attachment_shapes(fe: StructureModel, lu=None) -> np.ndarray:
    """K⁻¹ f for a unit force in x, y, z at every attach point, shape (N, 3 n_attach).

    ``lu`` is an optional `scipy.sparse.linalg.splu` factorisation of K.
    """
    n = fe.n_dof
    rhs = np.zeros((n, 3 * len(fe.attach_names)))
    for i, d in enumerate(fe.attach_dofs):
        rhs[d, 3 * i + np.arange(3)] = 1.0
    lu = spla.splu(sp.csc_matrix(fe.k)) if lu is None else lu
    return lu.solve(rhs)


def residual_modes(fe: StructureModel, phi: np.ndarray, order: int = 1) -> tuple:
    """Rayleigh–Ritz in span[φ, residual attachment vectors].

    Parameters
    ----------
    phi : ndarray, shape (N, n)
        Kept mass-normalised modes.
    order : int
        Krylov blocks of residual vectors: block 1 is K⁻¹ f (static
        attachment shapes), block j + 1 is K⁻¹ M (block j) (inertia-relief
        of the static shapes, as in Lanczos / Krylov MTA).

    Returns
    -------
    freq_hz : ndarray, shape (n + r,)
    psi : ndarray, shape (N, n + r)
        M-orthonormal Ritz vectors; the first n reproduce ``phi`` (to round-off).
    """
    lu = spla.splu(sp.csc_matrix(fe.k))
    blocks = []
    s = static_attachment_shapes(fe, lu)
    for j in range(order):
        if j > 0:
            s = lu.solve(np.asarray(fe.m @ blocks[-1]))
        for b in [phi, *blocks]:  # M-orthogonal to the kept modes and earlier blocks
            s = s - b @ (b.T @ (fe.m @ s))
        # orthonormalise the block in the M inner product (drop dependent columns)
        g = s.T @ (fe.m @ s)
        w, v = np.linalg.eigh(0.5 * (g + g.T))
        keep = w > w.max() * 1e-12
        blocks.append(s @ (v[:, keep] / np.sqrt(w[keep])))
    basis = np.hstack([phi, *blocks])
    kr = basis.T @ (fe.k @ basis)
    mr = basis.T @ (fe.m @ basis)
    kr = 0.5 * (kr + kr.T)
    mr = 0.5 * (mr + mr.T)
    lam, y = scipy.linalg.eigh(kr, mr)
    psi = basis @ y
    return np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi), psi


def frame_drawing_nodes(fe: StructureModel) -> tuple:
    """The frame as drawn lines: side rails front to rear, then each cross-member
    left to right (drawing only).

    Returns
    -------
    names : tuple of str
        One per distinct frame node used, ``frame/rail_left/007``,
        ``frame/rail_right/007``, ``frame/cross_2/003`` (cross-members numbered from
        1 in assembly order; their end nodes are the rail nodes and keep the rail names).
    nodes : ndarray of int, shape (n_draw,)
        FE node of each name (translation DOFs ``6 node + (0, 1, 2)``).
    lines : tuple of ndarray of int
        Each line as indices into ``names`` / ``nodes``, in order along the member.
    """
    order: dict = {}
    names = []

    def index(node, name):
        if node not in order:
            order[node] = len(names)
            names.append(name)
        return order[node]

    lines = []
    for side, rail in (("rail_left", fe.rail_left), ("rail_right", fe.rail_right)):
        lines.append(np.array([index(int(j), f"frame/{side}/{i:03d}") for i, j in enumerate(rail)], dtype=int))
    # cross-member elements are assembled as chains, rail node to rail node, one
    # member after another: a new chain starts where an element does not continue the last
    chains = []
    for a, b in fe.elements[fe.element_group == "cross_member"]:
        if chains and chains[-1][-1] == a:
            chains[-1].append(int(b))
        else:
            chains.append([int(a), int(b)])
    for c, chain in enumerate(chains, start=1):
        lines.append(np.array([index(j, f"frame/cross_{c}/{i:03d}") for i, j in enumerate(chain)], dtype=int))
    return tuple(names), np.array(list(order), dtype=int), tuple(lines)


def foundation_from_shapes(fe: StructureModel, freq_hz: np.ndarray, psi: np.ndarray, names) -> Foundation:
    """`Foundation` with unit modal masses and shapes at all named points, then the
    frame's drawing nodes (`frame_drawing_nodes`) with ``polylines`` through them."""
    pnames, pts, ops = fe.point_ops()
    phi_pts = np.einsum("pin,nk->pik", ops, psi)
    dnames, dnodes, lines = frame_drawing_nodes(fe)
    phi_draw = psi[6 * dnodes[:, None] + np.arange(3)]  # (n_draw, 3, n_modes): node translations
    off = len(pnames)
    n = freq_hz.size
    return Foundation(
        freq_hz=np.asarray(freq_hz, float),
        modal_mass=np.ones(n),
        damping_ratio=np.full(n, fe.damping_ratio),
        point_names=tuple(pnames) + dnames,
        points=np.vstack([pts, fe.nodes[dnodes]]),
        phi=np.concatenate([phi_pts, phi_draw], axis=0),
        mode_names=tuple(names),
        polylines=tuple(off + line for line in lines),
    )


def reduce_structure(fe: StructureModel, n_modes: int = 24, correction: str = "none",
                     residual_order: int = 1) -> Foundation:
    """Modal foundation of the structure (the paper's M_g, K_g, u_c).

    Parameters
    ----------
    fe : StructureModel
    n_modes : int
        Normal modes kept (paper: 24).
    correction : {"none", "residual"}
        "residual" appends 3 residual attachment pseudo-modes per attach point
        (see module docstring); sizes n_modes and n_modes + 3 n_attach residual_order.
    residual_order : int
        Krylov blocks of residual vectors (`residual_modes`), "residual" only.

    Returns
    -------
    Foundation
        Modal masses 1 (mass-normalised shapes), damping ratio of the structure,
        points = attach points, response points, then the frame's drawing nodes
        (``frame/...``, with ``polylines`` through them), mode names from
        `classify_modes` ("residual k" for the pseudo-modes).
    """
    if correction not in CORRECTIONS:
        raise ValueError(f"correction must be one of {CORRECTIONS}, got {correction!r}")
    f, phi = lowest_modes(fe.k, fe.m, n_modes)
    names = [t.label for t in classify_modes(fe, phi)]
    if correction == "none":
        return foundation_from_shapes(fe, f, phi, names)
    fr, psi = residual_modes(fe, phi, residual_order)
    # Ritz vectors below the N-th frequency are the kept modes again (to round-off)
    names_r = names + [f"residual {i + 1}" for i in range(fr.size - n_modes)]
    return foundation_from_shapes(fe, fr, psi, names_r)


def n_modes_below(fe: StructureModel, freq_hz: float, n_max: int = 400) -> int:
    """Number of structure modes below ``freq_hz`` [Hz] (at least 1, at most ``n_max``).

    Forced response with the residual correction is accurate (< 1 %) when the kept
    modes span the excitation band with margin: ``n_modes_below(fe, 1.25 * f_max)``
    (the default structure, 600–6000 rpm: 43 modes + 9 residual vectors, < 0.1 %).
    """
    n = 24
    while True:
        f, _ = lowest_modes(fe.k, fe.m, min(n, n_max, fe.n_dof))
        if f[-1] > freq_hz or n >= n_max or n >= fe.n_dof:
            return max(1, int(np.sum(f < freq_hz)))
        n *= 2
