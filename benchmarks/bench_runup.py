"""Benchmark of the default 20 s run-up (600 → 6000 rpm, 2nd order 20 → 200 Hz).

What it prints, every figure a median of ``--repeat`` runs, the runs of different kinds
interleaved (A B C A B C …) so that a change of the machine's load hits all alike:

* **in-run** (the run's own ``wall_s``, in this process): the Exudyn run (the default
  solver) without and with the Rerun recording, and the exact solver (``solver = "exact"``)
  with the recording; the Exudyn integration alone;
* **whole process**: ``simmount run`` and ``simmount run --solver exact`` as processes
  (interpreter start, imports, scenario, run, recording), wall and CPU;
* **against solve_ivp at equal accuracy**: ``scipy.integrate.solve_ivp`` (DOP853) on the same
  first-order linear system, its rtol tightened from 1e-3 in ~3× steps until its envelope error (RMS over all
  excitation periods of the 2nd-order envelope against the exact state-space reference's,
  worst mount) is ≤ the Exudyn run's; then Exudyn runs (no recording) and solve_ivp runs
  interleaved, the ratio of the medians and the range of the pairwise ratios;
* the machine's load and free cores at the start and the end; when fewer than one core was
  free the figures are marked as not from a quiet machine;
* the cross-checks of the last runs (history error, eigenfrequencies, the order-2 blocks);
* with ``--orders-overhead``: what the order analysis and its logging add to the recorded
  run, against the same run with ``orders=False`` and the transient at 50 frames/s (the
  recording as it was before them), interleaved, ratio of the medians (wall and process CPU).

Usage::

    python benchmarks/bench_runup.py [SCENARIO] [--repeat 5] [--ivp-repeat 3] [--skip-ivp]
                                     [--skip-process] [--orders-overhead] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import scipy.integrate

from simmount.assembly import assemble
from simmount.excitation import engine_load_shape
from simmount.response import engine_load
from simmount.timedomain import crosscheck as xc
from simmount.timedomain import run
from simmount.timedomain.speed_profile import force_history
from simmount.timedomain.statespace import damping_matrix, initial_state, reference_response

ROOT = Path(__file__).resolve().parents[1]
# tried loosest first: the comparison is against the cheapest solve_ivp that is as accurate as Exudyn
RTOLS = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8, 1e-9)


def load_now() -> dict:
    """1-minute load average, the machine's cores and how many of them the load leaves free."""
    la = os.getloadavg()[0]
    n = os.cpu_count() or 1
    return {"load_1min": la, "cores": n, "free_cores": max(0.0, n - la)}


def envelope_error(h, force, ref_force) -> float:
    """RMS over all excitation periods of the 2nd-order envelope error, worst mount."""
    a = xc.order_track(h.time_s, h.phase, h.rpm, force)
    b = xc.order_track(h.time_s, h.phase, h.rpm, ref_force)
    ea = np.sqrt(np.sum(np.abs(a.amplitude) ** 2, axis=1))
    eb = np.sqrt(np.sum(np.abs(b.amplitude) ** 2, axis=1))
    return float(np.max(np.sqrt(np.mean((ea - eb) ** 2, axis=1) / np.mean(eb**2, axis=1))))


def mount_forces(mats, x, v, damping):
    f = np.einsum("mij,mjn,ns->mis", mats.mount_k, mats.mount_b, x)
    if damping == "physical":
        f = f + np.einsum("mij,mjn,ns->mis", mats.mount_c, mats.mount_b, v)
    return f


def solve_ivp_run(system, unbalance, settings, t_eval, x0, v0, rtol):
    """DOP853 on s' = A s + b F_z(t), dense output on ``t_eval``; (wall [s], x, v)."""
    mats = assemble(system)
    n = mats.m.shape[0]
    c = damping_matrix(system, mats, settings.damping)
    minv = np.linalg.inv(mats.m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ mats.k, -minv @ c]])
    b = np.concatenate([np.zeros(n), minv @ engine_load(system, engine_load_shape(unbalance))])
    prof = settings.speed_profile()

    def rhs(t, s):
        return a @ s + b * force_history(unbalance, prof, t)[0]

    t0 = time.perf_counter()
    sol = scipy.integrate.solve_ivp(rhs, (0, t_eval[-1]), np.concatenate([x0, v0]), method="DOP853",
                                    t_eval=t_eval, rtol=rtol, atol=rtol * 1e-6)
    return time.perf_counter() - t0, sol.y[:n], sol.y[n:]


def process_runs(scenario: str, repeat: int) -> dict:
    """``simmount run`` and ``simmount run --solver exact`` as processes, interleaved: wall and
    CPU (user + system of the child) medians [s]."""
    exe = Path(sys.executable).parent / "simmount"
    cmds = {"exudyn": [str(exe), "run", scenario], "exact": [str(exe), "run", scenario, "--solver", "exact"]}
    out = {k: {"wall_s": [], "cpu_s": []} for k in cmds}
    with tempfile.TemporaryDirectory() as d:
        for k in range(repeat + 1):  # the first round warms the file cache, not counted
            for name, cmd in cmds.items():
                r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                t0 = time.perf_counter()
                p = subprocess.run(cmd, cwd=d, capture_output=True, text=True, check=False)
                wall = time.perf_counter() - t0
                r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                if p.returncode != 0:
                    raise RuntimeError(f"{' '.join(cmd)} exited {p.returncode}: {p.stderr[-500:]}")
                if k:
                    out[name]["wall_s"].append(wall)
                    out[name]["cpu_s"].append((r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime))
    return {k: {"wall_s": statistics.median(v["wall_s"]), "cpu_s": statistics.median(v["cpu_s"]),
                "wall_s_all": v["wall_s"]} for k, v in out.items()}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "default.toml"))
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--ivp-repeat", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--skip-ivp", action="store_true", help="skip the solve_ivp comparison (minutes)")
    ap.add_argument("--skip-process", action="store_true", help="skip the whole-process runs")
    ap.add_argument("--orders-overhead", action="store_true",
                    help="also time the recorded run against one without the order analysis")
    args = ap.parse_args(argv)

    from simmount.io.scenario import load_scenario

    load0 = load_now()
    sc = load_scenario(args.scenario)
    system, unbalance, name = sc.system, sc.unbalance, sc.name
    settings = sc.runup
    exact = replace(settings, solver="exact")
    t0 = time.perf_counter()
    import simmount.recording  # noqa: F401  (the rerun import, timed once here, not in the runs)

    import_rerun_s = time.perf_counter() - t0
    before = replace(settings, frames_per_s=50.0)  # the transient's rate before the order analysis
    kinds = {
        "exudyn": lambda d, k: run(system, unbalance, settings, record=False),
        "exudyn_rec": lambda d, k: run(system, unbalance, settings, out=Path(d) / f"e{k}.rrd"),
        "exact_rec": lambda d, k: run(system, unbalance, exact, out=Path(d) / f"x{k}.rrd"),
        "exact": lambda d, k: run(system, unbalance, exact, record=False),
    }
    if args.orders_overhead:
        kinds["before_orders_rec"] = lambda d, k: run(system, unbalance, before, out=Path(d) / f"b{k}.rrd",
                                                      orders=False)
    walls = {k: [] for k in kinds}
    integ = {k: [] for k in kinds}
    cpus = {k: [] for k in kinds}  # process CPU, all threads (rerun's writers included)
    last = {}
    with tempfile.TemporaryDirectory() as d:
        for k in range(args.repeat):
            for kind, f in kinds.items():
                c0 = time.process_time()
                r = f(d, k)
                cpus[kind].append(time.process_time() - c0)
                walls[kind].append(r.wall_s)
                integ[kind].append(r.integration_wall_s)
                last[kind] = r
        rrd_mb = (Path(d) / "e0.rrd").stat().st_size / 1e6
    med = {k: statistics.median(v) for k, v in walls.items()}
    rep = last["exudyn"]
    h, st = rep.history, rep.settings

    ivp = {"rtol": None}
    if not args.skip_ivp:
        mats = assemble(system)
        prof = st.speed_profile()
        x0, v0 = initial_state(system, unbalance, prof, st.start, st.damping, mats)
        ref = reference_response(system, unbalance, prof, st.damping, h.time_s, x0, v0, mats=mats)
        f_ref = mount_forces(mats, ref.x, ref.v, st.damping)
        exu_err = envelope_error(h, h.mount_force, f_ref)
        for rtol in RTOLS:
            _, x, v = solve_ivp_run(system, unbalance, st, h.time_s, x0, v0, rtol)
            err = envelope_error(h, mount_forces(mats, x, v, st.damping), f_ref)
            if err <= exu_err:
                ivp.update(rtol=rtol, envelope_err=err)
                break
        ivp["exudyn_envelope_err"] = exu_err
        if ivp["rtol"] is not None:
            ew, iw = [], []
            for _ in range(args.ivp_repeat):  # interleaved: Exudyn, solve_ivp, Exudyn, …
                ew.append(run(system, unbalance, settings, record=False).wall_s)
                iw.append(solve_ivp_run(system, unbalance, st, h.time_s, x0, v0, ivp["rtol"])[0])
            pairs = [b / a for a, b in zip(ew, iw, strict=True)]
            ivp.update(wall_s=statistics.median(iw), exudyn_wall_s=statistics.median(ew),
                       ratio=statistics.median(iw) / statistics.median(ew), ratio_min=min(pairs), ratio_max=max(pairs))
    proc = None if args.skip_process else process_runs(args.scenario, max(3, args.repeat // 2 + 1))
    load1 = load_now()
    quiet = min(load0["free_cores"], load1["free_cores"]) >= 1.0

    cc = rep.crosscheck
    out = {
        "case": name, "solver": st.solver, "step_s": st.step(), "steps": rep.steps, "samples": h.n_samples,
        "step_chosen_by": st.step_note,
        "in_run_wall_s": med, "in_run_wall_s_all": walls,
        "integration_wall_s": {k: statistics.median(v) for k, v in integ.items()},
        "rrd_MB": rrd_mb, "import_rerun_s": import_rerun_s,
        "process_cpu_in_run_s": {k: statistics.median(v) for k, v in cpus.items()},
        "process": proc, "solve_ivp": ivp,
        "history_rms_rel_err": cc.get("history_rms_rel_err"), "eig_max_rel_err": cc.get("eig_max_rel_err"),
        "order2_blocks": cc.get("order2_blocks"), "order2_blocks_total": cc.get("order2_blocks_total"),
        "exact_exudyn_segment_rms_rel_err": last["exact_rec"].crosscheck.get("exudyn_segment_rms_rel_err"),
        "load_start": load0, "load_end": load1, "quiet": quiet,
        "peak_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }
    if args.json:
        print(json.dumps(out))
        return
    note = "" if quiet else "  [NOT a quiet machine: fewer than one core was free; absolute times are inflated]"
    print(f"load {load0['load_1min']:.2f} → {load1['load_1min']:.2f} on {load0['cores']} cores (free "
          f"{load0['free_cores']:.1f} → {load1['free_cores']:.1f}){note}")
    print(f"case {name}: {st.solver}, h = {st.step():.4g} s ({st.step_note}), {rep.steps} steps, "
          f"{h.n_samples} samples; medians of {args.repeat}, interleaved")
    fmt = lambda k: f"{med[k]:.2f} s (runs {', '.join(f'{x:.2f}' for x in walls[k])})"  # noqa: E731
    print(f"  in-run, Exudyn, no recording      {fmt('exudyn')}; its integration "
          f"{statistics.median(integ['exudyn']):.2f} s")
    print(f"  in-run, Exudyn, with recording    {fmt('exudyn_rec')}  (target ≤ 1.3 s; {rrd_mb:.0f} MB; importing "
          f"rerun once {import_rerun_s:.2f} s, not in the runs)")
    print(f"  in-run, exact, with recording     {fmt('exact_rec')}  (target ≤ 0.4 s)")
    print(f"  in-run, exact, no recording       {fmt('exact')}; its stepping {statistics.median(integ['exact']):.2f} s")
    if args.orders_overhead:
        wb, wr = med["before_orders_rec"], med["exudyn_rec"]
        cb, cr = statistics.median(cpus["before_orders_rec"]), statistics.median(cpus["exudyn_rec"])
        print(f"  recording before the order analysis (orders=False, transient 50 frames/s) {fmt('before_orders_rec')}"
              f" → the order analysis and its logging add {100 * (wr / wb - 1):+.1f} % wall (target ≤ +25 %), "
              f"{100 * (cr / cb - 1):+.1f} % process CPU ({cb:.2f} → {cr:.2f} s)")
    if proc:
        for k, label in (("exudyn", "simmount run"), ("exact", "simmount run --solver exact")):
            p = proc[k]
            print(f"  process, {label:28s} wall {p['wall_s']:.2f} s (runs "
                  f"{', '.join(f'{x:.2f}' for x in p['wall_s_all'])}), CPU {p['cpu_s']:.2f} s"
                  + ("  (target ≤ 2.5 s)" if k == "exudyn" else ""))
    if ivp.get("wall_s"):
        print(f"  solve_ivp DOP853 at Exudyn's accuracy (envelope error {ivp['envelope_err']:.2e} ≤ Exudyn's "
              f"{ivp['exudyn_envelope_err']:.2e}): rtol {ivp['rtol']:.0e}, {ivp['wall_s']:.2f} s vs Exudyn "
              f"{ivp['exudyn_wall_s']:.2f} s, interleaved × {args.ivp_repeat} → {ivp['ratio']:.1f}× (pairs "
              f"{ivp['ratio_min']:.1f}–{ivp['ratio_max']:.1f}×; target ≥ 15×)")
    elif not args.skip_ivp:
        print(f"  solve_ivp DOP853 did not reach Exudyn's envelope error {ivp['exudyn_envelope_err']:.2e} "
              f"down to rtol {RTOLS[-1]:.0e}")
    print(f"  cross-checks: history RMS {cc.get('history_rms_rel_err'):.2e} (≤ 5e-3), eigenfrequencies "
          f"{cc.get('eig_max_rel_err'):.1e} (≤ 1e-6), order 2 on {cc.get('order2_blocks')} of "
          f"{cc.get('order2_blocks_total')} blocks; exact vs Exudyn on its segment "
          f"{out['exact_exudyn_segment_rms_rel_err']:.2e}")
    print(f"  peak RSS {out['peak_rss_MB']:.0f} MB")


if __name__ == "__main__":
    main()
