"""Exact peaks (issue 18, item 1): the peak finder against closed forms, and every peak of
``simmount frf --json`` against independent dense scans of the response."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from simmount.api import load_scenario
from simmount.assembly import assemble
from simmount.order_response import excitation_response, rigid_excitation_response
from simmount.peaks import Seed, find_peaks, resonance_seeds

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT / "scenarios" / "default.toml"


def sdof_magnitude(w, wn, zeta):
    """|Ω² / (ω_n² − Ω² + 2iζω_nΩ)|: an unbalance-driven single-DOF (force ∝ Ω²)."""
    return np.abs(w**2 / (wn**2 - w**2 + 2j * zeta * wn * w))


@pytest.mark.parametrize("zeta", [0.003, 0.05])
def test_single_dof_peak_closed_form(zeta):
    # max of Ω²|H| is at Ω = ω_n / sqrt(1 − 2ζ²), value 1 / (2ζ sqrt(1 − ζ²)) (e.g. Rao, Mechanical
    # Vibrations, rotating unbalance); the 2nd order of rpm: Ω = 2 · 2π rpm / 60.
    fn = 28.36
    wn = 2 * np.pi * fn
    grid = np.arange(600.0, 6000.0 + 1e-9, 10.0)
    ev = lambda s: sdof_magnitude(4 * np.pi * np.asarray(s) / 60.0, wn, zeta)[None, :]  # noqa: E731
    (p,) = find_peaks(ev, grid, resonance_seeds([fn], ["test mode"], [2], 600.0, 6000.0))
    w_peak = wn / np.sqrt(1 - 2 * zeta**2)
    rpm_peak = w_peak * 60.0 / (4 * np.pi)
    # refined to a 1e-3 rpm bracket on a peak 2ζ·850 ≥ 5 rpm wide: the value to ~1e-8, the speed to 1e-3 rpm
    assert p.value == pytest.approx(1 / (2 * zeta * np.sqrt(1 - zeta**2)), rel=1e-6)
    assert p.speed_rpm == pytest.approx(rpm_peak, abs=2e-3)
    assert p.converged and "test mode" in p.found
    assert p.value >= p.grid_value


def test_two_close_peaks_and_range_end():
    # two modes 1 % apart with different heights, and a channel rising to the end of the range
    w1, w2 = 2 * np.pi * 30.0, 2 * np.pi * 30.3
    def ev(s):
        w = 4 * np.pi * np.asarray(s) / 60.0
        a = np.abs(1 / (w1**2 - w**2 + 2j * 0.003 * w1 * w) + 0.7 / (w2**2 - w**2 + 2j * 0.003 * w2 * w))
        return np.vstack([a, np.asarray(s, float)])
    grid = np.arange(600.0, 1400.0 + 1e-9, 10.0)
    seeds = (Seed(30.0 * 30, "m1"), Seed(30.3 * 30, "m2"))
    p, q = find_peaks(ev, grid, seeds)
    dense = np.arange(880.0, 920.0, 1e-4)
    # a 1e-4 rpm scan (the peak is 5 rpm wide): its max is the true max to ~1e-9
    assert p.value == pytest.approx(ev(dense)[0].max(), rel=1e-6)
    assert q.value == 1400.0 and q.found == "range end" and q.converged


def _dense_max(values, speed):
    k = int(np.argmax(values))
    return values[k], speed[k]


@pytest.fixture(scope="module")
def frf_json():
    r = subprocess.run([sys.executable, "-m", "simmount.cli", "frf", str(DEFAULT), "--json"], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_frf_json_peaks_equal_a_fine_grid_around_them(frf_json):
    # Acceptance: on the default grid each peak equals the max of a 0.01 rpm grid around it to 0.1 %.
    sc = load_scenario(DEFAULT)
    peaks = frf_json["peaks"]
    assert frf_json["rpm"][1] - frf_json["rpm"][0] == 10.0  # the default grid
    for fnd, route in (("flexible", excitation_response), ("rigid", rigid_excitation_response)):
        block = peaks if fnd == "flexible" else peaks["rigid"]
        for ch in ("mount_force_N", "response_disp_m"):
            for name, p in block[ch].items():
                lo, hi = max(600.0, p["speed_rpm"] - 5.0), min(6000.0, p["speed_rpm"] + 5.0)
                s = np.arange(lo, hi + 1e-9, 0.01)
                r = route(sc.system, sc.excitation, s).overall
                v = (r.mount_force_magnitude()[sc.system.mount_names.index(name)] if ch == "mount_force_N"
                     else r.response_vertical()[sc.system.response_points.index(name)])
                vmax, _ = _dense_max(v, s)
                # 0.1 % is the promise; the refinement converges to 1e-4, the 0.01 rpm grid samples a
                # ≥ 5 rpm wide peak to ~1e-5: 1e-3 holds with room
                assert p["value"] == pytest.approx(vmax, rel=1e-3), (fnd, ch, name)


def test_frf_peaks_are_the_global_maxima(frf_json):
    # An independent scan of the whole range at 0.05 rpm (108,001 speeds): nothing higher anywhere.
    sc = load_scenario(DEFAULT)
    s = np.arange(600.0, 6000.0 + 1e-9, 0.05)
    r = excitation_response(sc.system, sc.excitation, s).overall
    fm, z = r.mount_force_magnitude(), r.response_vertical()
    for i, m in enumerate(sc.system.mount_names):
        # a 0.05 rpm scan of a ≥ 5 rpm wide peak reads its top to ~1e-4; the refined peak to 1e-4
        assert fm[i].max() == pytest.approx(frf_json["peaks"]["mount_force_N"][m]["value"], rel=1e-3)
    for j, n in enumerate(sc.system.response_points):
        assert z[j].max() == pytest.approx(frf_json["peaks"]["response_disp_m"][n]["value"], rel=1e-3)
        a = frf_json["peaks"]["response_accel_m_s2"][n]["value"]
        w = 4 * np.pi * s / 60.0  # the one 2nd order: a = Ω² |z|
        assert (w**2 * z[j]).max() == pytest.approx(a, rel=1e-3)


def test_physical_damping_peaks(frf_json):
    # the other damping model's peaks (the comparison frf prints) against a direct 0.01 rpm scan
    sc = load_scenario(DEFAULT)
    comp = frf_json["damping_comparison"]
    assert comp["model"] == "physical"
    for name, p in comp["peaks"]["mount_force_N"].items():
        s = np.arange(p["speed_rpm"] - 5.0, p["speed_rpm"] + 5.0, 0.01)
        r = excitation_response(sc.system, sc.excitation, s, damping="physical").overall
        v = r.mount_force_magnitude()[sc.system.mount_names.index(name)]
        assert p["value"] == pytest.approx(v.max(), rel=1e-3)  # as above
    # every pair reported as differing by > 2x does, by the values printed beside it
    for d in comp["differ"]:
        assert max(d["ratio"], 1 / d["ratio"]) > 2.0
        assert d["ratio"] == pytest.approx(d["value"] / d["other_value"], rel=1e-6)


def test_engine_per_order_peaks():
    # an engine scenario's per-order peaks through the API, against each order's own 0.01 rpm scan
    from simmount.api import frf
    from simmount.order_response import order_response

    sc = load_scenario(ROOT / "scenarios" / "inline3.toml")
    res = frf(sc, speed_rpm="600:3000:20")
    mats = assemble(sc.system, with_damping=False)
    for ld, pk in zip(sc.excitation.order_loads(), res.peaks.per_order):
        for i, m in enumerate(sc.system.mount_names):
            p = pk.mount_force_N[m]
            s = np.arange(max(600.0, p.speed_rpm - 5), min(3000.0, p.speed_rpm + 5) + 1e-9, 0.01)
            v = order_response(sc.system, ld, s, mats=mats).mount_force_magnitude()[i]
            assert p.value == pytest.approx(v.max(), rel=1e-3), (ld.order, m)  # as above
