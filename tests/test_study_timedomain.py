"""Time-domain studies: one Exudyn run-up per sample, each with its own .rrd and one row."""

import copy

import numpy as np
import pytest

from simmount.io.scenario import scenario_from_dict
from simmount.study import store
from simmount.study.run import analyse, make_plan, run_study
from simmount.study.timedomain import time_study
from simmount.timedomain import run
from tests.test_scenario import inline

STOP = {"gap_pos_m": 2.0e-5, "stop_stiffness_N_m": 2.0e5, "smoothing_m": 1.0e-5, "limit_pos_m": 1.0e-3}


def scenario(tmp_path):
    d = inline()
    # the Exudyn model needs ≥ 3 foundation modes per mount point (independent interface rows)
    n = 12
    rng = np.random.default_rng(3)
    modes = d["foundation"]["modes"]
    modes["freq_hz"] = np.linspace(18.0, 160.0, n).tolist()
    modes["modal_mass_kg"] = [1.0] * n
    for p in modes["points"].values():
        p["phi"] = rng.normal(0, 0.1, (3, n)).tolist()
    d["mounts"][1]["nonlinear"] = {"r": copy.deepcopy(STOP)}
    d["runup"] = {"profile": "constant", "speed_rpm": 900.0, "duration_s": 0.4, "start": "harmonic",
                  "crosscheck": False}
    d["study"] = {"seed": 2, "samples": 3, "outputs": ["peak_force_N", "peak_response_m", "complete"],
                  "time": {"record": True},
                  "inputs": [{"field": "mounts[1].nonlinear.r.gap_pos_m", "distribution": "uniform",
                              "half_width_rel": 0.5}]}
    return scenario_from_dict(d, tmp_path / "s.toml")


@pytest.mark.slow
def test_each_sample_is_a_run_with_its_own_recording(tmp_path):
    sc = scenario(tmp_path)
    ev = time_study(sc, sc.study.inputs, sc.study, logs=tmp_path / "logs")
    plan = make_plan("time", ev.inputs, 3, 1, sc.study.seed)
    r = run_study(ev, plan, name="td", logs=tmp_path / "logs", workers=2)
    assert r.workers == 2
    summary = analyse(r, ev.layout())
    assert summary["incomplete"] == 0, store.column(r.path, "error")
    assert len(summary["recordings"]) == 3
    rrd = store.column(r.path, "rrd")
    assert len(set(rrd)) == 3 and all((tmp_path / "logs").joinpath(p.split("/")[-1]).stat().st_size > 0 for p in rrd)
    # each row is the run of its sample: the sample's gap run directly gives the same peaks. Equal
    # to round-off, not bitwise: the worker is another process (single-threaded BLAS, other memory
    # alignment), and the eigen-solution's sums may come out an ulp apart (measured 3e-16 relative);
    # the samples' gaps differ by up to 50 %, so 1e-12 still tells one sample's run from another's
    gaps = store.column(r.path, "inputs")[:, 0]
    assert np.ptp(gaps) > 0
    nl = ev._nonlinear_for({("mount2", "r", "gap_pos_m"): float(gaps[1])})
    direct = run(sc.system, sc.unbalance, ev.settings, nonlinear=nl, record=False)
    forces = store.column(r.path, "peak_force_N")
    np.testing.assert_allclose(forces[1], [direct.peak_mount_force_N[m] for m in sc.system.mount_names], rtol=1e-12)


def test_linear_time_studies_take_the_exact_solver(tmp_path):
    """`time_study` on a linear scenario (no stops) with ``solver = "auto"`` runs the exact
    update; with stops (or a solver given) it keeps Exudyn."""
    import dataclasses

    sc = scenario(tmp_path)
    assert time_study(sc, sc.study.inputs, sc.study).settings.solver == "auto"  # the stops need Exudyn
    lin = dataclasses.replace(sc, nonlinear={})
    assert time_study(lin, lin.study.inputs, lin.study).settings.solver == "exact"
    given = dataclasses.replace(lin, runup=dataclasses.replace(lin.runup, solver="rk67"))
    assert time_study(given, given.study.inputs, given.study).settings.solver == "rk67"
