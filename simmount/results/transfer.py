"""`TransferResult`: FRFs per unit force or moment at the E/T CG (``simmount transfer``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..transfer import CG_DOFS, INPUTS, KINDS, magnitude_phase_db
from ._convert import figures, pandas, xarray

AXES = ("x", "y", "z")
CG = "et_cg"


def _peak_hz(p) -> dict:
    """A `simmount.peaks.Peak` found over frequency: its abscissa is Hz."""
    return {"value": p.value, "freq_hz": p.speed_rpm, "found": p.found, "grid_value": p.grid_value,
            "grid_freq_hz": p.grid_speed_rpm, "converged": p.converged}


def input_unit(name: str) -> str:
    return "N" if name.startswith("F") else "N m"


UNITS = {
    "transmissibility": "N/N for a force input, N/(N m) for a moment input; dB re 1 of that unit",
    "receptance": "m/N, m/(N m); the CG's rotations rad/N, rad/(N m); dB re 1 of that unit",
    "mobility": "m/s per N, per N m; rotations rad/s per N, per N m; dB re 1 of that unit",
    "accelerance": "m/s^2 per N, per N m; rotations rad/s^2 per N, per N m; dB re 1 of that unit",
}


@dataclass(frozen=True)
class TransferResult:
    """Transfer functions of a scenario's system.

    Attributes
    ----------
    scenario : str
    tf : simmount.transfer.TransferFunctions
    coupled : simmount.modes.Modes
        The coupled modes (marked on the plots, listed in the JSON).
    notes : tuple of str
    rigid_ground : bool
    plots : tuple of str
    peaks : dict
        `simmount.transfer.transfer_peaks`: per input the refined peak of each mount's |T|, each
        response point's vertical accelerance and the CG's direct receptance.
    """

    scenario: str
    tf: object = field(repr=False)
    coupled: object = field(repr=False)
    notes: tuple = ()
    rigid_ground: bool = False
    plots: tuple = ()
    peaks: dict = field(default_factory=dict, repr=False)

    def series(self):
        """(quantity, point, input, component, complex array (F,)) of every FRF."""
        tf = self.tf
        for i, name in enumerate(tf.inputs):
            for m, mount in enumerate(tf.mount_names):
                for a, ax in enumerate(AXES):
                    yield "transmissibility", mount, name, ax, tf.mount_force[m, a, i]
            for kind in KINDS:
                for d, dof in enumerate(CG_DOFS):
                    yield kind, CG, name, dof, tf.of_kind(tf.engine[d, i], kind)
                for p, point in enumerate(tf.response_names):
                    for a, ax in enumerate(AXES):
                        yield kind, point, name, ax, tf.of_kind(tf.response[p, a, i], kind)

    def to_json(self) -> dict:
        """The dict ``simmount transfer --json`` prints."""
        tf = self.tf
        out = {"scenario": self.scenario, "damping": tf.damping, "input_point": "E/T CG",
               "inputs": list(tf.inputs), "freq_hz": tf.freq_hz, "units": UNITS,
               "coupled_modes_hz": self.coupled.freq_hz, "coupled_mode_labels": list(self.coupled.labels),
               "notes": list(self.notes), "plots": [str(p) for p in self.plots]}
        for q, point, name, comp, h in self.series():
            mag, ph, db = magnitude_phase_db(h)
            out.setdefault(q, {}).setdefault(point, {}).setdefault(name, {})[comp] = {
                "magnitude": mag, "phase_deg": ph, "dB": db}
        tot = tf.transmissibility_magnitude()
        for m, mount in enumerate(tf.mount_names):
            for i, name in enumerate(tf.inputs):
                out["transmissibility"][mount][name]["total"] = {"magnitude": tot[m, i],
                                                                 "dB": magnitude_phase_db(tot[m, i])[2]}
        out["peaks"] = {name: {"transmissibility": {k: _peak_hz(p) for k, p in v["transmissibility"].items()},
                               "accelerance_z": {k: _peak_hz(p) for k, p in v["accelerance_z"].items()},
                               "cg_receptance": _peak_hz(v["cg_receptance"])}
                        for name, v in self.peaks.items()}
        return out

    def to_xarray(self):
        """Complex FRFs over ``freq_hz`` and ``input``: ``transmissibility`` (mount, axis),
        ``receptance`` / ``mobility`` / ``accelerance`` of the CG (cg_dof) and of the response
        points (response_point, axis)."""
        xr = xarray()
        tf = self.tf
        data = {"transmissibility": (("mount", "axis", "input", "freq_hz"), tf.mount_force,
                                     {"units": "N/N, N/(N m)"})}
        for kind in KINDS:
            data[f"cg_{kind}"] = (("cg_dof", "input", "freq_hz"), tf.of_kind(tf.engine, kind), {"units": UNITS[kind]})
            data[f"response_{kind}"] = (("response_point", "axis", "input", "freq_hz"),
                                        tf.of_kind(tf.response, kind), {"units": UNITS[kind]})
        return xr.Dataset(data, coords={"freq_hz": ("freq_hz", tf.freq_hz, {"units": "Hz"}),
                                        "input": list(tf.inputs), "mount": list(tf.mount_names),
                                        "response_point": list(tf.response_names), "axis": list(AXES),
                                        "cg_dof": list(CG_DOFS)},
                          attrs={"scenario": self.scenario, "damping": tf.damping, "input_point": "E/T CG"})

    def to_dataframe(self):
        """One row per frequency [Hz]; columns (quantity, point, input, component): the magnitudes."""
        pd = pandas()
        cols, data = [], []
        for q, point, name, comp, h in self.series():
            cols.append((q, point, name, comp))
            data.append(np.abs(h))
        return pd.DataFrame(np.array(data).T, index=pd.Index(self.tf.freq_hz, name="freq_hz"),
                            columns=pd.MultiIndex.from_tuples(cols, names=["quantity", "point", "input", "component"]))

    def text(self) -> str:
        """Per input: each mount's |T| peak and its value at the top of the band, the accelerance
        peak of each response point and the CG's direct receptance peak (refined peaks)."""
        tf = self.tf
        f = tf.freq_hz
        lines = [f"Transfer functions per unit load at the E/T CG, {f[0]:g}-{f[-1]:g} Hz ({f.size} frequencies), "
                 f"damping model: {tf.damping}",
                 "peaks: on the grid plus every coupled natural frequency inside it, each local maximum refined "
                 "to a bracket < 1e-5 Hz"]
        tot = tf.transmissibility_magnitude()
        for i, name in enumerate(tf.inputs):
            u = input_unit(name)
            pk = self.peaks.get(name)
            lines += ["", f"input {name} [{u}] at the E/T CG",
                      f"  {'mount':<12} {'peak |T| [N/' + u + ']':>16} {'at Hz':>9} {f'|T| at {f[-1]:g} Hz':>14} "
                      f"{'[dB]':>7}  found"]
            for m, mount in enumerate(tf.mount_names):
                p = pk["transmissibility"][mount] if pk else None
                top, at = (p.value, p.speed_rpm) if p else (tot[m, i].max(), f[int(np.argmax(tot[m, i]))])
                lines.append(f"  {mount:<12} {top:16.5g} {at:9.4f} {tot[m, i, -1]:14.4g} "
                             f"{20 * np.log10(max(tot[m, i, -1], 1e-300)):7.1f}  {p.how() if p else 'grid'}")
            for point in tf.response_names:
                p = pk["accelerance_z"][point]
                lines.append(f"  {point} z accelerance: peak {p.value:.5g} m/s^2 per {u} at {p.speed_rpm:.4f} Hz, "
                             f"{p.how()}")
            j = INPUTS.index(name)
            p = pk["cg_receptance"]
            unit = ("m" if j < 3 else "rad") + "/" + u
            lines.append(f"  E/T CG direct receptance {CG_DOFS[j]}/{name}: peak {p.value:.5g} {unit} at "
                         f"{p.speed_rpm:.4f} Hz, {p.how()}")
        return "\n".join(lines)

    def plot(self, path=None) -> list:
        """|T| per mount and the response points' accelerance per input, resonances marked.
        ``path``: as `FrfResult.plot`."""
        from ..plots.transfer import plot_transfer

        return figures([(("transfer", self.scenario, name),
                         lambda p, i=i, name=name: plot_transfer(self.tf, i, self.coupled, p,
                                                                 f"{self.scenario}: FRFs per unit {name} at the E/T CG"))
                        for i, name in enumerate(self.tf.inputs)], path)
