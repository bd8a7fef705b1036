"""True transfer functions (issue 18, item 3): ``simmount transfer`` on a rigid-foundation scenario
against the closed form of a symmetric 6-DOF isolator, and its UFF 58 export read back in pyuff
with its function types, units and DOF codes."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from simmount.io.toml_write import dumps

M, IXX, IYY, IZZ = 200.0, 10.0, 25.0, 20.0
A, B = 0.4, 0.3            # four mounts at (±A, ±B, 0): in the CG plane, every DOF decoupled
KS, KR = 6.0e4, 2.5e5      # shear, compression [N/m]
CS, CR = 40.0, 300.0       # their viscous dampers [N s/m] (physical damping model)
CORNERS = [(1, 1), (1, -1), (-1, 1), (-1, -1)]


def symmetric_scenario(path: Path) -> Path:
    d = {
        "name": "symmetric-isolator",
        "engine": {"mass_kg": M, "inertia_kg_m2": {"xx": IXX, "yy": IYY, "zz": IZZ, "xy": 0.0, "xz": 0.0, "yz": 0.0}, "cg_m": [0.0, 0.0, 0.5]},
        "mounts": [{"name": f"m{i + 1}", "offset_m": [sx * A, sy * B, 0.0], "stiffness_N_per_m": [KS, KS, KR],
                    "damping_N_s_per_m": [CS, CS, CR], "foundation_point": f"m{i + 1}"}
                   for i, (sx, sy) in enumerate(CORNERS)],
        "excitation": {"reciprocating_mass_kg": 0.5, "crank_radius_m": 0.04, "rod_length_m": 0.15,
                       "moment_arm_m": 0.0},
        "foundation": {"kind": "rigid"},
        "response": {"modal_damping_ratio": 0.003},
    }
    path.write_text(dumps(d))
    return path


def simmount(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "simmount.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


# Closed forms of four identical mounts at (±a, ±b, 0) with vertical compression axes (Harris' Shock
# and Vibration Handbook, "Vibration isolation": decoupled modes of a symmetric mounting): each input
# drives one DOF with stiffness k_j, damper c_j and inertia m_j.
DOF = {  # input: (CG DOF index, inertia, stiffness, damping)
    "Fx": (0, M, 4 * KS, 4 * CS), "Fy": (1, M, 4 * KS, 4 * CS), "Fz": (2, M, 4 * KR, 4 * CR),
    "Mx": (3, IXX, 4 * KR * B**2, 4 * CR * B**2), "My": (4, IYY, 4 * KR * A**2, 4 * CR * A**2),
    "Mz": (5, IZZ, 4 * KS * (A**2 + B**2), 4 * CS * (A**2 + B**2)),
}


def closed_form_receptance(inp, w, damping, zeta=0.003):
    _, m, k, c = DOF[inp]
    if damping == "physical":
        return 1.0 / (k - w**2 * m + 1j * w * c)
    wn = np.sqrt(k / m)  # Eq. 14: the mode's own ζ, a mass-normalised mode (1/√m)
    return 1.0 / (m * (wn**2 - w**2 + 2j * zeta * wn * w))


def as_complex(entry):
    return np.asarray(entry["magnitude"]) * np.exp(1j * np.radians(entry["phase_deg"]))


@pytest.mark.parametrize("damping", ["modal", "physical"])
def test_rigid_foundation_transfer_equals_closed_form(tmp_path, damping):
    sc = symmetric_scenario(tmp_path / "sym.toml")
    r = simmount("transfer", sc, "--input", "all", "--freq-hz", "0.5:40:0.05", "--damping", damping, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    f = np.asarray(out["freq_hz"])
    w = 2 * np.pi * f
    for inp, (j, m, k, c) in DOF.items():
        h = closed_form_receptance(inp, w, damping)
        cg = out["receptance"]["et_cg"][inp]
        got = as_complex(cg[("x", "y", "z", "rx", "ry", "rz")[j]])
        # a 6x6 eigen-problem or direct solve against the closed form: round-off, plus the JSON's
        # 7 significant digits of magnitude and phase (phase 1e-5 deg → 2e-7 relative)
        np.testing.assert_allclose(got, h, rtol=2e-6)
        np.testing.assert_allclose(as_complex(out["mobility"]["et_cg"][inp][("x", "y", "z", "rx", "ry", "rz")[j]]),
                                   1j * w * h, rtol=2e-6)
        np.testing.assert_allclose(as_complex(out["accelerance"]["et_cg"][inp][("x", "y", "z", "rx", "ry",
                                                                                 "rz")[j]]), -(w**2) * h, rtol=2e-6)
        # every other CG DOF stays still: the layout decouples them exactly (round-off of a 6x6 solve)
        for other, dof in enumerate(("x", "y", "z", "rx", "ry", "rz")):
            if other != j:
                assert np.max(cg[dof]["magnitude"]) <= 1e-9 * np.max(np.abs(h))
    # force transmissibility of a vertical unit force: each mount carries a quarter of
    # (k + iΩc) x (physical; Eq. 3 + the damper) or k x (modal: Eq. 3, stiffness force only)
    h = closed_form_receptance("Fz", w, damping)
    t_mount = (KR + (1j * w * CR if damping == "physical" else 0.0)) * h
    for name in ("m1", "m2", "m3", "m4"):
        tz = as_complex(out["transmissibility"][name]["Fz"]["z"])
        np.testing.assert_allclose(tz, t_mount, rtol=2e-6)  # as above
        total = np.asarray(out["transmissibility"][name]["Fz"]["total"]["magnitude"])
        np.testing.assert_allclose(total, np.abs(t_mount), rtol=2e-6)
        db = np.asarray(out["transmissibility"][name]["Fz"]["total"]["dB"])
        np.testing.assert_allclose(db, 20 * np.log10(np.abs(t_mount)), atol=1e-5)  # 7 digits of a dB value
    # the refined peak of the bounce receptance sits on the closed form's maximum
    pk = out["peaks"]["Fz"]["cg_receptance"]
    fine = np.linspace(0.5, 40, 400001)
    ref = np.abs(closed_form_receptance("Fz", 2 * np.pi * fine, damping))
    # a 1e-4 Hz scan reads the ≥ 0.02 Hz wide peak to ~1e-5; the refinement converges to 1e-4
    assert pk["value"] == pytest.approx(ref.max(), rel=1e-4)


def test_transfer_uff58_reads_back_in_pyuff(tmp_path):
    import pyuff

    sc = symmetric_scenario(tmp_path / "sym.toml")
    unv = tmp_path / "frf.unv"
    r = simmount("transfer", sc, "--input", "Fz,My", "--freq-hz", "1:30:0.5", "--damping", "physical",
                 "--export", unv, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    nodes = out["exports"][0]["nodes"]
    cg = nodes["E/T CG"]
    uff = pyuff.UFF(str(unv))
    sets = uff.read_sets()
    types = [s["type"] for s in sets]
    assert types[:2] == [164, 2411] and set(types[2:]) == {58}
    node_sets = sets[1]
    i = list(node_sets["node_nums"]).index(cg)
    np.testing.assert_allclose([node_sets[c][i] for c in "xyz"], [0.0, 0.0, 0.5])  # the E/T CG's position
    f = np.asarray(out["freq_hz"])
    by_id = {s["id2"].strip(): s for s in sets[2:]}
    # transmissibility: function type 5, reaction force (9) over excitation force (13), N / N
    t = by_id["transmissibility m1 Z / Fz"]
    assert (t["func_type"], t["ordinate_spec_data_type"], t["orddenom_spec_data_type"]) == (5, 9, 13)
    assert (t["ordinate_force_unit_exp"], t["orddenom_force_unit_exp"]) == (1, 1)
    assert t["ordinate_axis_units_lab"].strip() == "N" and t["orddenom_axis_units_lab"].strip() == "N"
    assert (t["rsp_node"], t["rsp_dir"], t["ref_node"], t["ref_dir"]) == (nodes["m1"], 3, cg, 3)
    assert t["abscissa_spec_data_type"] == 18 and t["abscissa_axis_units_lab"].strip() == "Hz"
    np.testing.assert_allclose(t["x"], f, rtol=1e-12)
    ref = as_complex(out["transmissibility"]["m1"]["Fz"]["z"])
    np.testing.assert_allclose(t["data"], ref, rtol=2e-6)  # E20.12 in the file, 7 digits in the JSON
    # accelerance of the CG: function type 4, acceleration (12) over excitation force, m/s^2 per N
    a = by_id["accelerance E/T CG Z / Fz"]
    assert (a["func_type"], a["ordinate_spec_data_type"], a["orddenom_spec_data_type"]) == (4, 12, 13)
    assert a["ordinate_axis_units_lab"].strip() == "m/s^2" and a["ordinate_len_unit_exp"] == 1
    w = 2 * np.pi * f
    np.testing.assert_allclose(a["data"], -(w**2) * closed_form_receptance("Fz", w, "physical"), rtol=1e-10)
    # a moment input: reference direction 5 (+Y rotation), denominator N m (force and length exponent 1);
    # a rotation response: direction 5, numerator rad (length exponent 0)
    m = by_id["receptance E/T CG RY / My"]
    assert (m["ref_dir"], m["rsp_dir"], m["orddenom_len_unit_exp"], m["orddenom_force_unit_exp"],
            m["ordinate_len_unit_exp"]) == (5, 5, 1, 1, 0)
    assert m["orddenom_axis_units_lab"].strip() == "N m" and m["ordinate_axis_units_lab"].strip() == "rad"
    np.testing.assert_allclose(m["data"], closed_form_receptance("My", w, "physical"), rtol=1e-10)
