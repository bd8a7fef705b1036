"""simmount from Python: what an NVH engineer types in a notebook (docs/api.md).

Run from anywhere: ``python docs/example_api.py``. Figures go into a temporary
directory; nothing else is written (the run-up is not recorded). CI runs this file
(tests/test_api_example.py).
"""

import json
import tempfile
from pathlib import Path

import simmount

sc = simmount.load_scenario()  # scenarios/default.toml: the paper's jeep on the built-in structure

# Modes of the engine on rigid ground, the foundation and the coupled system (Eq. 11)
m = simmount.modes(sc)
print("first coupled modes [Hz]:", m.coupled.freq_hz[:6].round(2).tolist())
print(m.to_dataframe().head())

# Forced response to the 2nd-order unbalance, modal damping (Eq. 14), flexible vs rigid foundation
r = simmount.frf(sc, speed_rpm="600:6000:20", damping="modal")
ds = r.to_xarray()
# the refined peaks (grid + every resonance speed, each refined), not the max of the 20 rpm grid
peaks = {m: (round(p.value, 1), round(p.speed_rpm, 1)) for m, p in r.peaks.flexible.mount_force_N.items()}
print("peak transmitted force per mount [N, at rpm]:", peaks)
grid_max = ds["mount_force_N"].sel(foundation="flexible").max("speed_rpm")
print("  the 20 rpm grid's maxima [N]:", dict(zip(ds["mount"].values.tolist(), grid_max.values.round(1).tolist())))
at_3000 = ds["response_disp_m"].sel(foundation="flexible", speed_rpm=3000.0)
print("passenger-compartment |z| at 3000 rpm [um]:", (1e6 * at_3000.values).round(3).tolist())

out = Path(tempfile.mkdtemp(prefix="simmount-example-"))
for png in r.plot(path=out):  # Figs. 5-10 style, as `simmount frf --plot` draws them
    print("wrote", png)

# Static equilibrium under the load cases
s = simmount.static(sc)
print(s.to_dataframe()[["deflection_norm_m", "compression_strain"]].round(5))

# A 2 s run-up in Exudyn, not recorded; the same dict `simmount run --json` prints
run = simmount.run(sc, duration_s=2.0, record=False)
print("run complete:", run.complete, "- sweep peak |F| [N] (a 2 s sweep, not the steady state):",
      {k: round(v, 1) for k, v in run.to_json()["peak_mount_force_N"].items()})
print(json.dumps(run.to_json()["crosscheck"], default=float)[:200], "...")
