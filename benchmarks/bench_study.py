"""Design-study cost (issue 12 targets), all measured in one run, medians of repeats.

* batched Eq. (15) evaluation inside a task: evaluations per second on one core
  (target ≥ 5,000), beside the scalar `objective.evaluate` measured in the same run;
* a 10,000-sample Monte Carlo of the default scenario's tolerance study (all outputs)
  on a LocalCluster of 2 workers: wall time;
* throughput per worker against the in-process loop (the same batches, the same
  store writes): overhead ≤ 10 %;
* 2 workers against 1: speed-up ≥ 1.7×, printed with the load average and the free cores
  (cores − load) around each repeat and the cores the 2-worker runs actually got (CPU
  seconds of all processes / wall); when they did not get a second core (median < 1.6) the
  scaling is marked as not measurable here (on one free core a 2-worker run shows 1.0–1.3×
  whatever the code);
* memory for 10⁶ samples (streaming): peak RSS of the client and the workers for 10⁶
  samples against 10⁴, each in a fresh process (bounded: about equal).

Run:  python benchmarks/bench_study.py [SCENARIO] [--no-million]
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _setup(path):
    from simmount.io.scenario import load_scenario
    from simmount.study.cli_support import frequency_evaluator

    sc = load_scenario(path)
    return sc, frequency_evaluator(sc, sc.study.random_inputs())


def bench_batched(sc, ev) -> dict:
    from simmount.optimize.objective import evaluate
    from simmount.optimize.problem import build_problem
    from simmount.study.outputs import FrequencyStudy
    from simmount.blas import single_threaded_blas
    from simmount.study.sampling import monte_carlo

    eq15 = FrequencyStudy(ev.model, ("objective_m",))  # Eq. (15) only: |RZ|max + penalties
    values = monte_carlo(ev.inputs, 1, 0, 2000)
    p = build_problem(sc, 2)
    with single_threaded_blas():
        eq15.evaluate(values[:100])
        t_batch = statistics.median(timeit.repeat(lambda: eq15.evaluate(values), number=1, repeat=7)) / len(values)
        t_all = statistics.median(timeit.repeat(lambda: ev.evaluate(values), number=1, repeat=5)) / len(values)
        x0 = p.space.initial
        t_scalar = float(np.median(timeit.repeat(lambda: evaluate(p, x0), number=50, repeat=11)) / 50)
    return {"eq15_per_s_per_core": 1 / t_batch, "eq15_batched_us": t_batch * 1e6,
            "all_outputs_per_s_per_core": 1 / t_all, "scalar_evaluate_ms": t_scalar * 1e3,
            "speedup_vs_scalar": t_scalar / t_batch}


def _fresh(logs: Path) -> Path:
    """A new directory per run, so that no run looks through the stores of the others."""
    return Path(tempfile.mkdtemp(dir=logs))


def bench_cluster(ev, logs: Path, n: int, repeats: int) -> dict:
    """In-process, 1-worker and 2-worker runs of the same study, interleaved repeat by repeat
    (so that a change of the machine's load hits all three alike), both clusters already up."""
    from distributed import Client

    from simmount.study.cluster import local_cluster
    from simmount.study.run import make_plan, run_study

    plan = make_plan("montecarlo", ev.inputs, n, 500, 3)
    walls = {"inprocess": [], "1": [], "2": []}
    cpu = {"inprocess": [], "1": [], "2": []}  # CPU seconds of all processes involved (load-independent)
    loads = []  # 1-minute load average before each repeat
    with local_cluster(1) as c1, Client(c1) as k1, local_cluster(2) as c2, Client(c2) as k2:
        clusters = {"1": (c1, k1), "2": (c2, k2)}
        for c, _ in clusters.values():  # workers import simmount once
            run_study(ev, make_plan("montecarlo", ev.inputs, 1000, 500, 4), name="warm", logs=_fresh(logs),
                      scheduler=c.scheduler_address)
        for _ in range(repeats):
            loads.append(os.getloadavg()[0])
            c0 = time.process_time()
            walls["inprocess"].append(run_study(ev, plan, name="bench", logs=_fresh(logs), workers=0).wall_s)
            cpu["inprocess"].append(time.process_time() - c0)
            for w, (c, client) in clusters.items():
                w0 = sum(client.run(time.process_time).values())
                c0 = time.process_time()
                walls[w].append(run_study(ev, plan, name="bench", logs=_fresh(logs), scheduler=c.scheduler_address,
                                          worker_writes=True).wall_s)  # as on the CLI's own LocalCluster
                cpu[w].append(time.process_time() - c0 + sum(client.run(time.process_time).values()) - w0)
    loads.append(os.getloadavg()[0])
    med = {k: statistics.median(v) for k, v in walls.items()}
    mcpu = {k: statistics.median(v) for k, v in cpu.items()}
    cores = os.cpu_count() or 1
    # the cores the 2-worker runs got: all processes' CPU seconds over the wall, per repeat
    got = [c / w for c, w in zip(cpu["2"], walls["2"], strict=True)]
    # the load average (another job's, and ours, lagging by a minute) only hints at free cores; what
    # decides is whether the 2-worker runs ran on two cores at all: CPU seconds per wall second ≥ 1.6
    free = [max(0.0, cores - la) for la in loads]
    trusted = statistics.median(got) >= 1.6
    return {"samples": n, "wall_s": med, "cpu_s": mcpu, "per_worker_vs_inprocess": med["inprocess"] / med["1"],
            "two_vs_one": med["1"] / med["2"], "cpu_overhead": mcpu["1"] / mcpu["inprocess"] - 1, "walls": walls,
            "loads": loads, "free_cores": free, "cores_got_by_two_workers": got, "scaling_trusted": trusted,
            "cores": cores}


def bench_10k(ev, logs: Path, limit_m: float) -> dict:
    from simmount.study.run import analyse, make_plan, run_study

    t0 = time.perf_counter()
    run = run_study(ev, make_plan("montecarlo", ev.inputs, 10000, 500, 20261216), name="bench10k", logs=logs,
                    workers=2)
    a = analyse(run, ev.layout(), {"rz_max_m": limit_m})
    return {"wall_s_study": run.wall_s, "wall_s_with_statistics": time.perf_counter() - t0, "limit_m": limit_m,
            "rz_max_m": a["outputs"]["rz_max_m"], "p_exceed": a["exceedance"]["rz_max_m"]}


def memory_child(scenario: str, n: int, logs: str) -> None:
    """Run in a fresh process: n samples (|RZ|max only) on 2 workers; print peak RSS [MB]."""
    from simmount.study import cluster
    from simmount.study.outputs import FrequencyStudy
    from simmount.study.run import analyse, make_plan, run_study

    _, ev = _setup(scenario)
    ev = FrequencyStudy(ev.model, ("rz_max_m",))
    with cluster.open_client(2) as client:
        run = run_study(ev, make_plan("montecarlo", ev.inputs, n, 5000, 5), name=f"mem{n}", logs=logs,
                        scheduler=client.scheduler.address, worker_writes=True)
        after_run = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        stats = analyse(run, ev.layout())["outputs"]["rz_max_m"]
        workers = client.run(lambda: resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
    print(json.dumps({"n": n, "wall_s": run.wall_s, "client_peak_run_mb": after_run,
                      "client_peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                      "worker_peak_mb": max(workers.values()), "mean": stats["mean"]}))


def bench_memory(scenario: str, logs: Path, sizes) -> dict:
    out = {}
    for n in sizes:
        r = subprocess.run([sys.executable, __file__, "--memory-child", scenario, str(n), str(logs)],
                           capture_output=True, text=True, timeout=3600)
        if r.returncode != 0:
            raise RuntimeError(r.stderr[-2000:])
        out[n] = json.loads(r.stdout.strip().splitlines()[-1])
    return out


def main(argv) -> None:
    if "--memory-child" in argv:
        i = argv.index("--memory-child")
        memory_child(argv[i + 1], int(argv[i + 2]), argv[i + 3])
        return
    args = [a for a in argv[1:] if not a.startswith("--")]
    scenario = args[0] if args else str(ROOT / "scenarios" / "default.toml")
    logs = Path(tempfile.mkdtemp(prefix="bench-study-"))
    # the machine may be shared: the 1-minute load average says how much (2 cores: 2.0 is full)
    print(f"load average at start: {os.getloadavg()[0]:.2f}")
    try:
        sc, ev = _setup(scenario)
        b = bench_batched(sc, ev)
        print(f"batched Eq. 15: {b['eq15_per_s_per_core']:.0f} evaluations/s per core ({b['eq15_batched_us']:.0f} us "
              f"each; target >= 5,000/s); all study outputs {b['all_outputs_per_s_per_core']:.0f}/s; scalar "
              f"objective.evaluate {b['scalar_evaluate_ms']:.3f} ms in the same run: {b['speedup_vs_scalar']:.1f}x")
        t = bench_10k(ev, logs, sc.study.limits.get("rz_max_m", 5.0e-5))  # the scenario's [study] limit
        print(f"10,000-sample Monte Carlo, default tolerance study, all outputs, LocalCluster of 2 workers: "
              f"{t['wall_s_study']:.2f} s (cluster start included), {t['wall_s_with_statistics']:.2f} s with the "
              f"statistics; |RZ|max mean {t['rz_max_m']['mean']:.4e} m, P(> {t['limit_m']:.3g} m) {t['p_exceed']['p']:.4f}")
        c = bench_cluster(ev, logs, 20000, 5)
        w = c["wall_s"]
        print(f"{c['samples']} samples, median of 5 (interleaved): in-process {w['inprocess']:.2f} s, 1 worker {w['1']:.2f} s, "
              f"2 workers {w['2']:.2f} s (clusters already running)")
        print(f"  throughput per worker / in-process loop: {c['per_worker_vs_inprocess']:.3f} (target >= 0.90, "
              f"overhead {100 * (1 - c['per_worker_vs_inprocess']):.1f} %); CPU seconds of all processes: "
              f"in-process {c['cpu_s']['inprocess']:.2f}, 1 worker {c['cpu_s']['1']:.2f} (+{100 * c['cpu_overhead']:.1f} %),"
              f" 2 workers {c['cpu_s']['2']:.2f}")
        print(f"  2 workers vs 1: {c['two_vs_one']:.2f}x (target >= 1.7x); load before each repeat and after: "
              f"{', '.join(f'{x:.2f}' for x in c['loads'])} on {c['cores']} cores, free cores "
              f"{min(c['free_cores']):.1f}–{max(c['free_cores']):.1f}; the 2-worker runs got "
              f"{min(c['cores_got_by_two_workers']):.2f}–{max(c['cores_got_by_two_workers']):.2f} cores")
        if not c["scaling_trusted"]:
            print("  → the scaling cannot be measured here: the 2-worker runs did not get a second core (median "
                  f"{statistics.median(c['cores_got_by_two_workers']):.2f} cores; another job held it), so 2 vs 1 "
                  "worker says nothing about the code; rerun on a quiet machine")
        elif min(c["free_cores"]) < 1.0:
            print("  → the load average left no core free, yet the 2-worker runs got "
                  f"{statistics.median(c['cores_got_by_two_workers']):.2f} cores (median): the other jobs yielded; "
                  "the ratio stands, its absolute times do not")
        if "--no-million" not in argv:
            m = bench_memory(scenario, logs, (10**4, 10**6))
            a, z = m[10**4], m[10**6]
            print(f"memory, |RZ|max only, 2 workers, peak RSS: 10^4 samples client {a['client_peak_run_mb']:.0f} MB "
                  f"(run) / {a['client_peak_mb']:.0f} MB (with statistics), worker {a['worker_peak_mb']:.0f} MB; 10^6 "
                  f"samples ({z['wall_s']:.0f} s) client {z['client_peak_run_mb']:.0f} / {z['client_peak_mb']:.0f} MB, "
                  f"worker {z['worker_peak_mb']:.0f} MB; ratios 10^6/10^4: client "
                  f"{z['client_peak_run_mb'] / a['client_peak_run_mb']:.2f} (run), "
                  f"{z['client_peak_mb'] / a['client_peak_mb']:.2f} (with statistics), worker "
                  f"{z['worker_peak_mb'] / a['worker_peak_mb']:.2f}")
        print(f"load average at the end: {os.getloadavg()[0]:.2f}")
    finally:
        shutil.rmtree(logs, ignore_errors=True)


if __name__ == "__main__":
    main(sys.argv)
