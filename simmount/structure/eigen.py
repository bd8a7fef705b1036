"""Generalised symmetric eigenproblem K φ = ω² M φ for the structure models.

Small models are solved densely (LAPACK, all modes); large ones with ARPACK in
shift-invert mode about a negative shift σ, so that a free–free model (singular
K) still factorises and the lowest modes converge first.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

DENSE_LIMIT = 300


def lowest_modes(k, m, n_modes: int, sigma_hz: float = -1.0, method: str = "auto") -> tuple:
    """The ``n_modes`` lowest modes.

    Parameters
    ----------
    k, m : scipy.sparse matrix or ndarray, shape (N, N)
        Symmetric stiffness (positive semi-definite) and mass (positive definite).
    n_modes : int
    sigma_hz : float
        Shift of the shift-invert iteration, as a frequency [Hz]; σ = −(2π f)²
        for negative values (below every eigenvalue), +(2π f)² otherwise.
    method : {"auto", "dense", "shift-invert"}
        "auto" is dense up to `DENSE_LIMIT` DOFs.

    Returns
    -------
    freq_hz : ndarray, shape (n_modes,)
        Ascending [Hz] (round-off negatives clipped to 0).
    phi : ndarray, shape (N, n_modes)
        Mass-normalised shapes (φ^T M φ = I).
    """
    n = k.shape[0]
    n_modes = min(int(n_modes), n)
    if method == "auto":
        method = "dense" if n <= DENSE_LIMIT else "shift-invert"
    if method == "dense":
        kd = k.toarray() if sp.issparse(k) else np.asarray(k)
        md = m.toarray() if sp.issparse(m) else np.asarray(m)
        lam, phi = scipy.linalg.eigh(kd, md, subset_by_index=(0, n_modes - 1), check_finite=False)
    elif method == "shift-invert":
        sig = np.sign(sigma_hz) * (2 * np.pi * sigma_hz) ** 2
        kc = sp.csc_matrix(k)
        mc = sp.csc_matrix(m)
        lu = spla.splu((kc - sig * mc).tocsc())
        op = spla.LinearOperator(kc.shape, matvec=lu.solve, dtype=float)
        # a fixed start vector: ARPACK's default is random, which made the shapes (and all that
        # uses them, e.g. an optimiser's path) differ at round-off from one process to the next
        v0 = np.random.default_rng(0).standard_normal(n)
        lam, phi = spla.eigsh(kc, n_modes, mc, sigma=sig, which="LM", OPinv=op, v0=v0)
        order = np.argsort(lam)
        lam, phi = lam[order], phi[:, order]
        # ARPACK returns M-orthonormal vectors already; renormalise against round-off.
        phi = phi / np.sqrt(np.einsum("ij,ij->j", phi, mc @ phi))
    else:
        raise ValueError(f"method must be 'auto', 'dense' or 'shift-invert', got {method!r}")
    # sign convention: the largest component of each shape is positive (solver-independent)
    big = np.abs(phi).argmax(axis=0)
    phi = phi * np.sign(phi[big, np.arange(phi.shape[1])])
    return np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi), phi
