"""`StaticResult`: static equilibrium under the load cases (``simmount static``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._convert import figures, pandas, xarray

DOF = ("x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad")


@dataclass(frozen=True)
class StaticResult:
    """Equilibrium of the E/T on its mounts over rigid ground, one `StaticCase` per load case.

    Attributes
    ----------
    scenario : str
    cases : tuple of simmount.static.StaticCase
        ``engine_disp`` (6,) [m, rad]; per mount ``deflection``, ``deflection_local`` (n_mounts, 3)
        [m], ``force``, ``force_local`` [N], ``compression_strain``, ``shear_strain`` [-].
    load_cases_given : bool
        False: the scenario has no ``[load_cases]`` and gravity alone was applied.
    system : simmount.model.MountSystem
    limits : simmount.io.optimize_settings limits or None
        The ``[optimize]`` deflection and strain limits the JSON's ``*_ok`` flags use.
    plots : tuple of str
        PNGs written by the CLI's ``--plot``.
    notes : tuple of str
        What the static solution leaves out of the scenario (nonlinear stops: linear rates here).
    """

    scenario: str
    cases: tuple
    load_cases_given: bool
    system: object = field(repr=False)
    limits: object = field(default=None, repr=False)
    plots: tuple = ()
    notes: tuple = ()

    @property
    def mount_names(self) -> tuple:
        return tuple(m.name for m in self.system.mounts)

    def to_json(self) -> dict:
        """The dict ``simmount static --json`` prints."""
        from ..io import report

        return {"scenario": self.scenario, "foundation": "rigid ground under the mounts",
                "load_cases_given": self.load_cases_given,
                "load_cases": report.static_json(self.cases, self.system, self.limits),
                "limits": None if self.limits is None else {
                    "deflection_m": self.limits.deflection, "compression_strain": self.limits.compression_strain,
                    "shear_strain": self.limits.shear_strain},
                "plots": [str(p) for p in self.plots], "notes": list(self.notes)}

    def to_xarray(self):
        """Dataset over ``load_case``, ``mount``, ``axis`` (x, y, z), ``pqr`` (the mount's axes) and ``dof``."""
        xr = xarray()
        st = lambda name: np.stack([getattr(c, name) for c in self.cases])  # noqa: E731
        return xr.Dataset(
            {
                "engine_disp": (("load_case", "dof"), st("engine_disp"), {"units": "m, rad"}),
                "load": (("load_case", "dof_load"), st("load"), {"units": "N, N m"}),
                "deflection_m": (("load_case", "mount", "axis"), st("deflection"), {"units": "m"}),
                "deflection_pqr_m": (("load_case", "mount", "pqr"), st("deflection_local"), {"units": "m"}),
                "deflection_norm_m": (("load_case", "mount"), st("deflection_norm"), {"units": "m"}),
                "force_N": (("load_case", "mount", "axis"), st("force"),
                            {"units": "N", "description": "force each mount puts on the foundation"}),
                "force_pqr_N": (("load_case", "mount", "pqr"), st("force_local"), {"units": "N"}),
                "compression_strain": (("load_case", "mount"), st("compression_strain"), {"units": "1"}),
                "shear_strain": (("load_case", "mount"), st("shear_strain"), {"units": "1"}),
            },
            coords={"load_case": [c.case.name for c in self.cases], "mount": list(self.mount_names),
                    "axis": ["x", "y", "z"], "pqr": ["p", "q", "r"], "dof": list(DOF),
                    "dof_load": ["F_x", "F_y", "F_z", "M_x", "M_y", "M_z"]},
            attrs={"scenario": self.scenario, "load_cases_given": int(self.load_cases_given)},
        )

    def to_dataframe(self):
        """One row per (load case, mount): deflection [m], force [N] and strains [-]."""
        pd = pandas()
        rows = []
        for c in self.cases:
            for i, m in enumerate(self.mount_names):
                r = {"load_case": c.case.name, "mount": m, "deflection_norm_m": c.deflection_norm[i],
                     "compression_strain": c.compression_strain[i], "shear_strain": c.shear_strain[i]}
                r.update({f"deflection_{a}_m": c.deflection[i, k] for k, a in enumerate("xyz")})
                r.update({f"force_{a}_N": c.force[i, k] for k, a in enumerate("xyz")})
                rows.append(r)
        return pd.DataFrame(rows).set_index(["load_case", "mount"])

    def plot(self, path=None) -> list:
        """Each mount's deflection |d| per load case (bars). ``path``: as `FrfResult.plot`."""
        from ..plots.static import plot_deflections

        names = [c.case.name for c in self.cases]
        d = np.stack([c.deflection_norm for c in self.cases])
        limit = self.limits.deflection if self.limits is not None else None
        return figures([(("static", self.scenario, "deflections"),
                         lambda p: plot_deflections(names, self.mount_names, d, p, limit,
                                                    f"{self.scenario}: static mount deflections"))], path)
