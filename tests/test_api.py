"""The Python API (`simmount.api`, docs/api.md) against the CLI's JSON and the analyses underneath.

Two independent paths for every expected number: the CLI's ``--json`` (argument parsing,
loading and printing, run in this process as a user runs it) and the analysis functions
called directly (`coupled_modes`, `excitation_response`, `static_equilibrium`, the
`TimeHistory` of the run). JSON numbers carry 7 significant digits (`simmount.io.report`),
so the API's ``to_json()`` goes through the same `report.dumps` before it is compared, and
equality is exact: both sides are the same deterministic computation, rounded the same way.
Arrays from ``to_xarray``/``to_dataframe`` are compared bit for bit with the functions' own
arrays (a conversion copies, it does not compute).
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import simmount
from simmount.errors import InputError
from simmount.io import report
from simmount.modes import coupled_modes, engine_rigid_modes
from simmount.order_response import excitation_response, rigid_excitation_response
from simmount.static import GRAVITY, static_equilibrium

from tests.cli_inprocess import SCENARIOS, cli, shipped, write

DEFAULT = SCENARIOS / "default.toml"


def _rounded(d: dict) -> dict:
    return json.loads(report.dumps(d))


@pytest.fixture(scope="module")
def sc():
    return simmount.load_scenario(DEFAULT)


def test_names_resolve_to_the_api_even_after_the_same_named_modules_load():
    import simmount.modes as _  # noqa: F401  (the module: importing it must not replace the function)
    import simmount.static  # noqa: F401
    import simmount.study.run  # noqa: F401

    assert callable(simmount.modes) and simmount.modes.__module__ == "simmount.api"
    assert simmount.static.__module__ == "simmount.api" and simmount.study.__module__ == "simmount.api"
    assert simmount.optimize.__module__ == "simmount.api"
    from simmount.modes import Modes  # the module itself is still what `from … import` reads

    assert Modes.__name__ == "Modes"
    assert set(simmount.__all__) <= set(dir(simmount))


def test_load_scenario_accepts_a_path_and_defaults_to_the_default_scenario(sc):
    assert simmount.load_scenario().name == sc.name
    assert simmount.modes(DEFAULT).coupled.freq_hz.tolist() == simmount.modes(sc).coupled.freq_hz.tolist()


def test_modes_json_equals_the_cli_and_xarray_holds_the_eigenvalues(sc, tmp_path):
    res = simmount.modes(sc)
    r = cli(["modes", DEFAULT, "--json"], tmp_path)
    assert r.code == 0, r.err
    assert _rounded(res.to_json()) == json.loads(r.out)
    ds = res.to_xarray()
    cm, em = coupled_modes(sc.system), engine_rigid_modes(sc.system)  # the analyses, called directly
    np.testing.assert_array_equal(ds["coupled_freq_hz"].values, cm.freq_hz)
    np.testing.assert_array_equal(ds["coupled_energy_share"].sel(dof_share="z").values, cm.energy[:, 2])
    np.testing.assert_array_equal(ds["engine_freq_hz"].values, em.freq_hz)
    assert ds["coupled_freq_hz"].attrs["units"] == "Hz" and ds.sizes["coupled_mode"] == sc.system.n_dof
    df = res.to_dataframe()
    np.testing.assert_array_equal(df["freq_hz"].to_numpy(), cm.freq_hz)
    assert list(df["label"]) == list(cm.labels)


def test_frf_json_equals_the_cli_and_the_arrays_equal_the_response(sc, tmp_path):
    res = simmount.frf(sc, speed_rpm="600:6000:50", damping="physical")
    r = cli(["frf", DEFAULT, "--rpm", "600:6000:50", "--damping", "physical", "--json"], tmp_path)
    assert r.code == 0, r.err
    assert _rounded(res.to_json()) == json.loads(r.out)
    speed = np.arange(600.0, 6000.0 + 1e-9, 50.0)
    flex = excitation_response(sc.system, sc.excitation, speed, damping="physical").overall
    rigid = rigid_excitation_response(sc.system, sc.excitation, speed, damping="physical").overall
    ds = res.to_xarray()
    np.testing.assert_array_equal(ds["speed_rpm"].values, speed)
    np.testing.assert_array_equal(ds["mount_force_N"].sel(foundation="flexible").values, flex.mount_force_magnitude())
    np.testing.assert_array_equal(ds["mount_force_N"].sel(foundation="rigid").values, rigid.mount_force_magnitude())
    np.testing.assert_array_equal(ds["response_disp_complex_m"].sel(foundation="flexible").values, flex.response_disp)
    np.testing.assert_array_equal(ds["order_mount_force_N"].sel(order=2.0, foundation="flexible").values,
                                  flex.mount_force_magnitude())  # the paper's excitation: one order, = overall
    assert ds["mount_force_N"].attrs["units"] == "N" and list(ds["mount"].values) == list(flex.mount_names)
    df = res.to_dataframe()
    m = flex.mount_names[0]
    np.testing.assert_array_equal(df[("mount_force_N", "flexible", m)].to_numpy(), flex.mount_force_magnitude()[0])
    p = flex.response_names[0]
    np.testing.assert_array_equal(df[("response_disp_m", "rigid", p)].to_numpy(), rigid.response_vertical()[0])
    np.testing.assert_array_equal(df.index.to_numpy(), speed)


def test_frf_plot_returns_figures_and_writes_only_when_given_a_directory(sc, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = simmount.frf(sc, speed_rpm="600:2000:100")
    figs = res.plot()
    assert len(figs) == 3 and all(hasattr(f, "savefig") for f in figs)  # forces, response points, isolation
    assert list(tmp_path.iterdir()) == []  # nothing written
    paths = res.plot(path=tmp_path / "figs")
    assert len(paths) == 3 and all(p.is_file() and p.suffix == ".png" and p.parent == tmp_path / "figs"
                                   for p in paths)
    import matplotlib.pyplot as plt

    for f in figs:
        plt.close(f)


def test_static_json_equals_the_cli_and_the_equilibrium(sc, tmp_path):
    res = simmount.static(sc)
    r = cli(["static", DEFAULT, "--json"], tmp_path)
    assert r.code == 0, r.err
    assert _rounded(res.to_json()) == json.loads(r.out)
    design = {n: (d.shape_factor, d.diameter) for n, d in sc.mount_design.items()}
    direct = static_equilibrium(sc.system, sc.load_cases or (GRAVITY,), design)
    ds = res.to_xarray()
    for k, c in enumerate(direct):
        np.testing.assert_array_equal(ds["deflection_m"].isel(load_case=k).values, c.deflection)
        np.testing.assert_array_equal(ds["engine_disp"].isel(load_case=k).values, c.engine_disp)
    df = res.to_dataframe()
    c0, m0 = direct[0], sc.system.mounts[0].name
    assert df.loc[(c0.case.name, m0), "force_z_N"] == c0.force[0, 2]
    assert df.loc[(c0.case.name, m0), "deflection_norm_m"] == c0.deflection_norm[0]


def test_optimize_json_equals_the_cli_for_a_capped_case(tmp_path):
    d = shipped("default.toml")
    d["optimize"]["max_evaluations"] = 30  # the paths from the API and the CLI matter, not the optimum
    s = write(d, tmp_path / "s.toml")
    r = cli(["optimize", s, "--case", "2", "--json"], tmp_path)
    assert r.code == 0, r.err
    cli_out = json.loads(r.out)
    res = simmount.optimize(s, case=2)
    api_out = _rounded(res.to_json())
    assert api_out["scenario_out"] is None and "scenario_toml" in api_out  # out=None: nothing written
    assert cli_out["scenario_out"].startswith("logs/optimum-")
    timing = {"wall_s", "scenario_out", "scenario_toml"}
    assert {k: v for k, v in api_out.items() if k not in timing} == {
        k: v for k, v in cli_out.items() if k not in timing}
    ds = res.to_xarray()
    (case,) = res.cases
    np.testing.assert_array_equal(ds["history_m"].sel(case=2).values[: len(case.history)], case.history)
    for name, value in case.final.items():
        assert ds["final"].sel(case=2, variable=name).item() == value
    df = res.to_dataframe()
    assert df.loc[2, "reduction_pct"] == case.reduction_pct
    assert res.optimum_toml(0) == api_out["scenario_toml"]


def test_run_json_equals_the_cli_without_a_recording(tmp_path):
    r = cli(["run", DEFAULT, "--duration", "2", "--json"], tmp_path)
    assert r.code == 0, r.err
    cli_out = json.loads(r.out)
    res = simmount.run(DEFAULT, duration_s=2, record=False)
    assert res.rrd is None and res.complete
    api_out = _rounded(res.to_json())
    # timings differ run to run; the recording (path, SDK version) exists on the CLI's side only
    differ = {"wall_s", "solve_wall_s", "integration_wall_s", "record_wall_s", "orders_wall_s", "rrd", "versions"}
    assert {k: v for k, v in api_out.items() if k not in differ} == {
        k: v for k, v in cli_out.items() if k not in differ}
    assert api_out["versions"]["exudyn"] == cli_out["versions"]["exudyn"]
    h = res.history
    ds = res.to_xarray()
    np.testing.assert_array_equal(ds["time_s"].values, h.time_s)
    np.testing.assert_array_equal(ds["rpm"].values, h.rpm)
    np.testing.assert_array_equal(ds["mount_force_N"].values, h.mount_force)
    assert ds["mount_force_N"].attrs["units"] == "N" and ds.sizes["axis"] == 3
    df = res.to_dataframe()
    m = res.mount_names[0]
    np.testing.assert_array_equal(df[f"mount_force_N[{m}]"].to_numpy(), h.mount_force_magnitude()[0])
    assert df[f"mount_force_N[{m}]"].max() == pytest.approx(api_out["peak_mount_force_N"][m], rel=1e-6)  # 7 digits


def test_study_json_equals_the_cli_in_process(tmp_path, monkeypatch):
    for side in ("cli_side", "api_side"):  # two stores, so that neither run resumes the other's
        (tmp_path / side).mkdir()
    r = cli(["study", DEFAULT, "--samples", "64", "--workers", "0", "--json"], tmp_path / "cli_side")
    assert r.code == 0, r.err
    cli_out = json.loads(r.out)
    monkeypatch.chdir(tmp_path / "api_side")
    res = simmount.study(DEFAULT, samples=64, workers=0)
    differ = {"wall_s", "dataset"}  # a timing, and each side's own store
    api_out = json.loads(json.dumps(res.to_json(), default=float))  # as the CLI prints it
    assert {k: v for k, v in api_out.items() if k not in differ} == {
        k: v for k, v in cli_out.items() if k not in differ}
    df = res.to_dataframe()
    ds = res.to_xarray()
    assert len(df) == 64
    np.testing.assert_array_equal(df["rz_max_m"].to_numpy(), ds["rz_max_m"].values)
    first = ds["input"].values.tolist()[0]
    np.testing.assert_array_equal(df[first].to_numpy(), ds["inputs"].values[:, 0])
    assert cli_out["outputs"]["rz_max_m"]["mean"] == pytest.approx(float(np.nanmean(df["rz_max_m"])), rel=1e-12)


def test_bad_input_raises_the_cli_message(tmp_path):
    with pytest.raises(InputError) as e:
        simmount.frf(DEFAULT, speed_rpm="600:100:10")
    r = cli(["frf", DEFAULT, "--rpm", "600:100:10"], tmp_path)
    assert r.code == 2 and str(e.value) in r.err
    with pytest.raises(InputError, match="damping"):
        simmount.frf(DEFAULT, damping="viscous")
    with pytest.raises(InputError):
        simmount.load_scenario(tmp_path / "missing.toml")


def test_to_dataframe_without_pandas_says_how_to_get_it(sc, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now raises ImportError
    with pytest.raises(ImportError, match=r"simmount\[dataframe\]"):
        simmount.modes(sc).to_dataframe()


def test_robust_optimize_json_equals_the_cli(tmp_path):
    """`optimize(robust=True)` and `simmount optimize --robust --json`: the same search, the same robust
    measures (the same seeds), compared after the CLI's 7-digit rounding."""
    d = shipped("default.toml")
    d["optimize"]["max_evaluations"] = 30  # the paths from the API and the CLI matter, not the optimum
    d["study"]["robust"] = {"samples": 4, "measure": "percentile", "percentile": 80.0, "validation_samples": 20}
    s = write(d, tmp_path / "s.toml")
    r = cli(["optimize", s, "--case", "2", "--robust", "--json"], tmp_path)
    assert r.code == 0, r.err
    cli_out = json.loads(r.out)
    api_out = _rounded(simmount.optimize(s, case=2, robust=True).to_json())
    assert api_out["robust"]["samples"] == 4 and api_out["robust"]["validation_final"]["samples"] == 20
    timing = {"wall_s", "scenario_out", "scenario_toml"}
    assert {k: v for k, v in api_out.items() if k not in timing} == {
        k: v for k, v in cli_out.items() if k not in timing}
    with pytest.raises(InputError, match="check_time"):
        simmount.optimize(s, case=2, robust=True, check_time=True)
