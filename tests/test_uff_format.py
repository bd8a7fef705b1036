"""UFF exports (issue 18, item 7) read by pyuff, the field's reader, and by a second reader that
follows the format's definitions column by column (tests/uff_spec.py), against the model."""

import numpy as np
import pytest
import pyuff

from simmount.io.scenario import load_scenario
from tests import uff_spec
from tests.cli_inprocess import SCENARIOS, cli, shipped, write


@pytest.fixture(scope="module")
def foundation():
    return load_scenario(SCENARIOS / "default.toml").system.foundation


@pytest.fixture(scope="module")
def double_export(tmp_path_factory):
    d = tmp_path_factory.mktemp("uff")
    r = cli(["modes", SCENARIOS / "default.toml", "--export", "f.unv"], d)
    assert r.code == 0, r.err
    return d / "f.unv"


def test_default_export_reads_in_pyuff(double_export, foundation):
    sets = pyuff.UFF(str(double_export)).read_sets()
    types = [int(s["type"]) for s in sets]
    assert types.count(2414) == foundation.n_modes and 2411 in types and 164 in types and 82 in types
    modes = [s for s in sets if s["type"] == 2414]
    phi = foundation.phi / np.sqrt(foundation.modal_mass)
    for k, s in enumerate(modes):
        assert (s["analysis_type"], s["data_type"], s["dataset_location"]) == (2, 4, 1)
        vals = np.array(s["data_at_node"])[: len(foundation.point_names)]
        # 17 significant digits (1P3E25.16) hold a double exactly
        np.testing.assert_array_equal(vals, phi[:, :, k])
        assert s["record12_field2"] == pytest.approx(foundation.freq_hz[k], rel=5e-7)  # record 12's 7 digits


def test_default_export_against_the_format_definition(double_export, foundation):
    parsed = uff_spec.read(double_export)
    nums = [n for n, _ in parsed]
    assert nums[0] == 164 and nums[1] == 2411
    units = parsed[0][1]
    assert (units["units_code"], units["length"], units["force"]) == (1, 1.0, 1.0)  # SI
    nodes = parsed[1][1]
    np.testing.assert_array_equal(nodes["xyz"], foundation.points)  # 1P3D25.16: exact
    ids = list(nodes["node_nums"])
    assert ids == list(range(1, len(foundation.point_names) + 1))
    # trace lines: every polyline of the structure, through nodes that exist
    traces = [d for n, d in parsed if n == 82]
    assert len(traces) == len(foundation.polylines)
    for t, line in zip(traces, foundation.polylines):
        assert t["nodes"] == [int(i) + 1 for i in line] and set(t["nodes"]) <= set(ids)
    modes = [d for n, d in parsed if n == 2414]
    phi = foundation.phi / np.sqrt(foundation.modal_mass)
    for k, d in enumerate(modes):
        assert (d["location"], d["analysis_type"], d["characteristic"], d["result_type"], d["data_type"],
                d["nvaldc"]) == (1, 2, 2, 8, 4, 3)  # nodes, normal mode, 3 DOF translation, displacement, double
        assert d["int_data"][5] == k + 1  # record 10 field 6: the mode number
        freq, lam, mm, zeta = d["real_data"][1:5]
        assert freq == pytest.approx(foundation.freq_hz[k], rel=5e-7) and mm == 1.0
        assert lam == pytest.approx((2 * np.pi * foundation.freq_hz[k]) ** 2, rel=5e-7)
        assert zeta == pytest.approx(foundation.damping_ratio[k], rel=5e-7)
        exact = float(d["id"][4].split("FREQUENCY")[1])
        assert exact == foundation.freq_hz[k]  # ID line 5 carries all 17 digits
        np.testing.assert_array_equal(d["values"], phi[:, :, k])


def test_single_precision_export_against_the_format_definition(tmp_path, foundation):
    r = cli(["modes", SCENARIOS / "default.toml", "--export", "s.unv", "--export-precision", "single"], tmp_path)
    assert r.code == 0, r.err
    parsed = uff_spec.read(tmp_path / "s.unv")
    modes = [d for n, d in parsed if n == 55]
    assert len(modes) == foundation.n_modes and sum(1 for n, _ in parsed if n == 82) == len(foundation.polylines)
    phi = foundation.phi / np.sqrt(foundation.modal_mass)
    for k, d in enumerate(modes):
        assert (d["analysis_type"], d["data_type"], d["ndv"]) == (2, 2, 3)
        # E13.5: 6 significant digits, 5e-6 relative, absolute against each mode's largest value
        np.testing.assert_allclose(d["values"][:, :3], phi[:, :, k], atol=5e-6 * np.abs(phi[:, :, k]).max())
        assert d["real_data"][0] == pytest.approx(foundation.freq_hz[k], rel=5e-6)
    assert [s["type"] for s in pyuff.UFF(str(tmp_path / "s.unv")).read_sets()].count(55) == foundation.n_modes


def test_frf_export_against_the_format_definition(tmp_path):
    # the transfer functions' 58 records as the definition lays them out, against pyuff's reading
    r = cli(["transfer", SCENARIOS / "default.toml", "--freq-hz", "1:50:0.5", "--export", "t.unv"], tmp_path)
    assert r.code == 0, r.err
    parsed = uff_spec.read(tmp_path / "t.unv")
    frfs = [d for n, d in parsed if n == 58]
    theirs = [s for s in pyuff.UFF(str(tmp_path / "t.unv")).read_sets() if s["type"] == 58]
    assert len(frfs) == len(theirs) > 0
    for mine, p in zip(frfs, theirs):
        assert mine["func_type"] in (4, 5) and mine["func_type"] == p["func_type"]
        assert (mine["numerator"]["spec"], mine["denominator"]["spec"]) == (p["ordinate_spec_data_type"],
                                                                           p["orddenom_spec_data_type"])
        assert mine["denominator"]["spec"] == 13 and mine["abscissa"]["spec"] == 18
        assert mine["spacing"] == 1 and mine["num_pts"] == 99
        np.testing.assert_allclose(mine["x"], np.arange(1, 50.25, 0.5), rtol=1e-12)
        np.testing.assert_array_equal(mine["data"], p["data"])  # both read the same E20.12 columns


def test_a_2414_mode_without_a_named_node_is_refused(double_export, tmp_path):
    # 2414's note 8: no entry is not zero; drop node 4 (passenger_centre) from the first mode
    lines = double_export.read_text().split("\n")
    start = lines.index("  2414")
    k = next(i for i in range(start + 14, len(lines)) if lines[i].strip() == "4")
    bad = tmp_path / "bad.unv"
    bad.write_text("\n".join(lines[:k] + lines[k + 2:]))
    d = shipped("default.toml")
    d["foundation"] = {"kind": "file", "file": str(bad),
                       "nodes": {"mount1": 1, "mount2": 2, "mount3": 3, "passenger_centre": 4}}
    r = cli(["modes", write(d, tmp_path / "s.toml")], tmp_path)
    assert r.code == 2 and len(r.err_lines) == 1 and "dataset 2414 #1" in r.err and "node 4" in r.err
