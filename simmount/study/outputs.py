"""The outputs of a frequency-domain study, evaluated for a batch of samples.

Each output is an array with the sample axis first (names and extra dimensions in
`output_layout`); all come from one call of `batched_peaks.evaluate_refined` (the steps of
`optimize.batched.evaluate_batch`, with the peaks refined):

* ``rz_max_m``: |RZ|max of Eq. (15) — max |z| at the response point over the speed
  range: found on the grid plus the resonance speeds inside it, then refined by zooming
  (`simmount.study.batched_peaks`, as `simmount.peaks` does for ``frf``) [m];
* ``peak_force_N`` (mount): the refined max over the same range of |f| = √Σ|f_k|² (Eq. 3) [N];
* ``coupled_freq_hz`` (mode): the lowest coupled natural frequencies (Eq. 11) [Hz];
* ``static_deflection_m`` (load_case, mount): |x_m − x_mc| under each load case [m];
* ``strain`` (strain_check): compression and shear strains of the checked mounts [-];
* ``constraint_g`` (constraint): normalised constraints g = value / limit − 1 [-];
* ``g_max``: the worst g; ``penalty_m``: Σ W(|g| + g); ``objective_m``: Eq. (15) with the
  refined |RZ|max [m];
* ``valid``: the sample is physical (`model.valid_members`); the other outputs are
  NaN where it is not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .batched_peaks import evaluate_refined
from .model import StudyModel, apply_inputs, valid_members


def output_layout(model: StudyModel, outputs) -> dict:
    """name → (extra dims, {dim: labels}) of each output (the sample axis is implied)."""
    ctx = model.ctx
    keys = ctx.constraint_keys()
    mounts = list(ctx.mount_names)
    out = {}
    for name in outputs:
        if name in ("rz_max_m", "g_max", "penalty_m", "objective_m"):
            out[name] = ((), {})
        elif name == "peak_force_N":
            out[name] = (("mount",), {"mount": mounts})
        elif name == "coupled_freq_hz":
            out[name] = (("mode",), {"mode": list(range(1, model.coupled_modes + 1))})
        elif name == "static_deflection_m":
            out[name] = (("load_case", "mount"), {"load_case": [lc.name for lc in ctx.load_cases], "mount": mounts})
        elif name == "strain":
            out[name] = (("strain_check",), {"strain_check": [k for k, *_, kind in keys if kind != "deflection_m"]})
        elif name == "constraint_g":
            out[name] = (("constraint",), {"constraint": [k for k, *_ in keys]})
    out["valid"] = ((), {})
    return out


def evaluate_outputs(model: StudyModel, values: np.ndarray, outputs) -> dict:
    """The ``outputs`` of B samples, ``values`` shape (B, n_inputs) → {name: ndarray (B, ...)}."""
    p = apply_inputs(model, values)
    ok = valid_members(p)
    if not ok.all():  # evaluate the nominal in their place, then blank them
        p = _replace_invalid(p, ok, model)
    r = evaluate_refined(model.ctx, p, forces="peak_force_N" in outputs)
    keys = model.ctx.constraint_keys()
    out = {}
    for name in outputs:
        if name == "rz_max_m":
            out[name] = r["rz_max"]
        elif name == "peak_force_N":
            out[name] = r["peak_force"]
        elif name == "coupled_freq_hz":
            k = model.coupled_modes
            f = r["omega"][:, :k] / (2 * np.pi)
            out[name] = np.pad(f, ((0, 0), (0, k - f.shape[1])), constant_values=np.nan)
        elif name == "static_deflection_m":
            out[name] = r["deflection"]
        elif name == "strain":
            cols = [j for j, (*_, kind) in enumerate(keys) if kind != "deflection_m"]
            out[name] = r["values"][:, cols]
        elif name == "constraint_g":
            out[name] = r["g"]
        elif name == "g_max":
            out[name] = r["g"].max(axis=1) if keys else np.full(p.size, np.nan)
        elif name == "penalty_m":
            out[name] = r["penalty"]
        elif name == "objective_m":
            out[name] = r["total"]
    for name, a in out.items():
        a = np.asarray(a, float)
        a[~ok] = np.nan
        out[name] = a
    out["valid"] = ok
    return out


def _replace_invalid(p, ok, model: StudyModel):
    """``p`` with its unphysical members replaced by the nominal parameters."""
    nom = model.nominal
    fields = {}
    for k in p.__dataclass_fields__:
        a = getattr(p, k).copy()
        a[~ok] = getattr(nom, k)[0]
        fields[k] = a
    return type(p)(**fields)


@dataclass(frozen=True)
class FrequencyStudy:
    """The evaluator of a frequency-domain study: ``evaluate(values) → {output: array}``.

    Attributes
    ----------
    model : StudyModel
    outputs : tuple of str
    """

    model: StudyModel
    outputs: tuple

    @property
    def inputs(self) -> tuple:
        return self.model.inputs

    def layout(self) -> dict:
        return output_layout(self.model, self.outputs)

    def evaluate(self, values: np.ndarray) -> dict:
        return evaluate_outputs(self.model, values, self.outputs)
