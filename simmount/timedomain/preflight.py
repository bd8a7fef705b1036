"""Checks before a run-up starts, and the claim of its output: a refused run writes nothing.

Order (`preflight`): the step against the highest coupled mode and the excitation,
the time-domain model's need for independent mode shapes at the mounts, the output
directory's writability, the resource estimate (`simmount.resources`) — and only then
the ``.rrd`` is claimed, so a validation failure never leaves an empty file behind.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import resources
from ..errors import InputError
from ..io.paths import check_output_dir, claim_output, new_output
from ..model import MountSystem


def check_time_domain(system: MountSystem, file) -> None:
    """The Exudyn model's change of foundation coordinates needs independent mode-shape
    rows at the mount points (`exudyn_model._interface_transform`): an `InputError` before
    anything is built or written, instead of a failed run."""
    f = system.foundation
    if f.n_modes == 0:
        return
    phi_b = np.vstack([f.shape_at(m.foundation_point) for m in system.mounts])
    rank = int(np.linalg.matrix_rank(phi_b))
    if rank < phi_b.shape[0]:
        raise InputError(
            file, "foundation",
            f"the time domain needs independent mode-shape rows at the {len(system.mounts)} mount points "
            f"(rank {rank} < {phi_b.shape[0]} with {f.n_modes} modes)",
            "at least 3 modes per mount point with independent shapes there, and one foundation point per mount",
        )


def preflight(system: MountSystem, settings, modes, file, name: str, record: bool, out, logs_dir,
              force: bool, exudyn: bool = True) -> tuple:
    """Every check of a run with resolved ``settings``; returns (estimate, claimed .rrd or None).

    Parameters
    ----------
    modes : simmount.modes.Modes
        Coupled modes of ``system`` (the step check needs the highest).
    file : str or Path
        The scenario, named in messages.
    name : str
        Scenario name, cleaned into the recording's file name.
    out : Path or None
        The user's ``--out`` (must not exist), else a new name under ``logs_dir``.
    exudyn : bool
        The run integrates in Exudyn (its model's needs are checked); False for the exact solver.
    """
    settings.check_step(float(modes.freq_hz.max()), file=file)
    if exudyn:
        check_time_domain(system, file)
    est = resources.runup_estimate(system, settings, record)
    # the step decides the cost when it is given, else the duration does
    where = (file, "runup.step_s") if settings.step_s is not None else settings.where("duration_s")
    target = None
    if record:  # the directory first: an unwritable one is the first thing to say
        target = check_output_dir(Path(out).parent, "--out") if out is not None else check_output_dir(logs_dir)
        if out is not None and (Path(out).exists() or Path(out).is_symlink()):
            claim_output(out)  # raises: already exists
    resources.check(est, where[0], where[1], force=force, directory=target)
    if not record:
        return est, None
    return est, claim_output(out) if out is not None else new_output(logs_dir, ("run", name), ".rrd")
