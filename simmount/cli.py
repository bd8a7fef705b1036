"""Command line: parse, call the Python API (`simmount.api`), print. No physics here.

Exit codes: 0 done; 2 bad input (one line naming the file, the field and what was
expected), a resource estimate past its limit (``--force`` runs it anyway) or an
output that cannot be created; 3 a simulation that stopped (divergence, a mount past
its stop); 4 an output that could not be written (full disk, I/O error); 1 out of
memory; 70 an internal error; 128 + n a signal (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from . import interrupts
from .errors import InputError, OutputError, SimulationError

EXIT_INPUT, EXIT_SIMULATION, EXIT_OUTPUT, EXIT_MEMORY, EXIT_INTERNAL = 2, 3, 4, 1, 70


def default_scenario() -> Path:
    """``scenarios/default.toml`` of the working directory, else of the source tree."""
    from .api import default_scenario as default

    return default()


def _load(args):
    from .api import load_scenario

    return load_scenario(args.scenario)


def _full_text(res, written) -> list:
    """The text of ``modes --full``: Tables 1–2 and where the figures went."""
    from .structure.report import format_table1, format_table2, format_table2_paper

    f = res.full
    png, dp_png = written
    return [format_table1(f["table1"]), format_table2_paper(f["table2"]),
            format_table2(f["table2_model"],
                          f"Table 2: coupled modes, modal coupling ({f['n_modes']} modes) vs full model"),
            format_table2(f["table2_residual"], f"Table 2 with the residual-flexibility correction "
                                                f"({f['n_modes']} modes + residual vectors)"),
            f"wrote {png} (Fig. 4: force transmissibility through {f['mount']})",
            f"wrote {dp_png} (the structure's dynamic stiffness and effective masses at the mount points)"]


def cmd_modes(args) -> int:
    from dataclasses import replace

    from . import api
    from .io import exports, report
    from .io.paths import LOGS, new_written_output

    sc = _load(args)
    exports.check_modes_exports(args)
    res = api.modes(sc, full=args.full, check_dir=LOGS if args.full else None)
    text = [
        f"scenario: {sc.name} ({sc.path})",
        report.energy_table("Engine on rigid ground (6 modes)", res.engine_rigid, with_foundation=False),
        report.tra_text(res.tra),
        report.foundation_table(res.foundation),
        report.energy_table(f"Coupled system, Eq. (11) ({sc.system.n_dof} DOF)", res.coupled),
    ]
    if args.full:
        written = [new_written_output(LOGS, parts, ".png", draw) for parts, draw in res.full_draws()]
        res = replace(res, pngs={"fig4_png": str(written[0]), "driving_point_png": str(written[1])})
        text += _full_text(res, written)
    exported = exports.modes_exports(sc, args)
    text += [exports.describe(w) for w in exported]
    if args.json:
        out = res.to_json()
        if exported:
            out["exports"] = exported
        print(report.dumps(out))
    else:
        print("\n\n".join(text))
    return 0


def cmd_frf(args) -> int:
    from dataclasses import replace

    from . import api
    from .io import exports, report
    from .io.paths import LOGS
    from .io.speeds import parse_rpm_range

    sc = _load(args)
    if args.export:
        exports.check_export(args.export, "--export", exports.FRF_SUFFIXES)
        if sc.excitation.kind != "inline4_secondary":
            raise InputError("<command line>", "--export", f'is given with [excitation] kind = "{sc.excitation.kind}"',
                             'kind = "inline4_secondary": the UFF 58 export carries the 2nd order\'s FRFs only')
    grid = parse_rpm_range(args.rpm) if args.rpm else None
    res = api.frf(sc, speed_rpm=grid, damping=args.damping, force=args.force,
                  check_dir=LOGS if args.plot else None)
    if args.plot:
        res = replace(res, plots=tuple(res.plot(LOGS)))
    exported = [exports.export_frf(res.flexible, res.rigid, sc.system, sc.name, args.damping, args.export)
                ] if args.export else []
    if args.json:
        out = res.to_json()
        if exported:
            out["exports"] = exported
        print(report.dumps(out))
    else:
        flex, rigid = res.flexible, res.rigid
        print(f"scenario: {sc.name} ({sc.path})\n")
        what = None
        if sc.excitation.kind == "engine":
            what = ("Forced response to every engine order (overall level sqrt(sum |X_k|^2)), orders "
                    + ", ".join(report.order_name(o) for o in res.orders.orders))
        print(report.frf_text(flex, rigid, args.damping, what))
        if sc.excitation.kind == "engine":
            print("\n" + report.orders_text(res.orders, res.rigid_orders))
        for p in res.plots:
            print(f"wrote {p}")
        for w in exported:
            print(exports.describe(w))
    return 0


class ProgressBar:
    """A one-line progress bar with ETA on a terminal; silent otherwise."""

    def __init__(self, stream):
        self.stream = stream
        self.active = stream.isatty()

    def __call__(self, fraction: float, eta_s: float) -> None:
        if not self.active:
            return
        n = int(30 * min(max(fraction, 0.0), 1.0))
        self.stream.write(f"\r[{'#' * n}{'.' * (30 - n)}] {100 * fraction:5.1f} %  ETA {eta_s:5.1f} s ")
        self.stream.flush()

    def close(self) -> None:
        if self.active:
            self.stream.write("\n")
            self.stream.flush()


def cmd_run(args) -> int:
    from dataclasses import replace

    from . import api
    from .io import report
    from .io.paths import LOGS

    sc = _load(args)
    bar = ProgressBar(sys.stderr)
    try:
        res = api.run(sc, rpm=args.rpm, duration_s=args.duration, out=args.out, progress=bar, force=args.force,
                      solver=args.solver)
    finally:
        bar.close()
    if args.plot:
        res = replace(res, plots=tuple(res.plot(LOGS)))
    if args.json:
        print(report.dumps(res.to_json()))
    else:
        print(res.report.summary_text())
        for p in res.plots:
            print(f"wrote {p}")
        print(f"\nrecording: {res.rrd}\nopen it with:  simmount view {res.rrd}")
    return 0


def cmd_view(args) -> int:
    from .recording.viewer import is_recording, latest_recording, open_viewer

    if args.rrd:
        path = Path(args.rrd)
        if not path.is_file():
            raise InputError("<command line>", "RRD", f"{path} does not exist", "an existing .rrd recording")
        if not is_recording(path):
            raise InputError(path, "RRD", "is not a Rerun recording", "an .rrd written by simmount run")
    else:
        path = latest_recording("logs")
        if path is None:
            raise InputError("<command line>", "RRD", "not given and logs/ holds no recording",
                             "an .rrd path, or run `simmount run` first")
    print(f"opening {path}", file=sys.stderr)
    return open_viewer(path)


def cmd_static(args) -> int:
    from . import api
    from .io import report

    sc = _load(args)
    res = api.static(sc)
    if args.json:
        print(report.dumps(res.to_json()))
    else:
        print(f"scenario: {sc.name} ({sc.path})")
        print("static equilibrium on the mounts over rigid ground (d: mount deflection along p, q, r; "
              "F: force on the foundation; r is the rubber's compression axis)"
              + ("" if sc.load_cases is not None else "; no [load_cases]: gravity alone") + "\n")
        print(report.static_text(res.cases, sc.system, res.limits))
    return 0


def cmd_optimize(args) -> int:
    from .optimize.cli_support import optimize_command

    return optimize_command(_load(args), args)


def cmd_study(args) -> int:
    from .study.cli_support import study_command

    sc = _load(args)
    bar = ProgressBar(sys.stderr)
    return study_command(sc, args, progress=bar if bar.active else None)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="simmount", description=__doc__.splitlines()[0] if __doc__ else None)
    sub = p.add_subparsers(dest="command", required=True)
    force = {"action": "store_true", "help": "run even past the resource limits (estimated steps, memory, file size)"}

    m = sub.add_parser("modes", help="eigen-analysis: engine on rigid ground, foundation, coupled system")
    m.add_argument("scenario", nargs="?", help="scenario .toml (default: scenarios/default.toml)")
    m.add_argument("--json", action="store_true", help="print one JSON object")
    m.add_argument("--full", action="store_true", help="also solve the full FE model (Tables 1-2)")
    m.add_argument("--export", help="write the foundation's modes to a new .unv/.uff (UFF), .pch (punch) or .npz")
    m.add_argument("--export-precision", choices=("double", "single"), default="double",
                   help="UFF 55 data type 4 (double, default) or 2 (E13.5, pyuff's writer)")
    m.add_argument("--export-rates", help="write the mount rates (principal axes, k, c) to a new .csv")
    m.set_defaults(func=cmd_modes)

    f = sub.add_parser("frf", help="forced response to the excitation's orders (default: the 2nd-order unbalance) "
                                   "over a speed range")
    f.add_argument("scenario", nargs="?")
    f.add_argument("--rpm", help="START:STOP:STEP [rpm] (default from the scenario's [frf] table)")
    f.add_argument("--damping", choices=("modal", "physical"), default="modal",
                   help="modal: Eq. 14 with zeta on every coupled mode (paper); physical: mount dampers + foundation modal damping")
    f.add_argument("--json", action="store_true")
    f.add_argument("--plot", action="store_true", help="write PNG figures into logs/")
    f.add_argument("--export", help="write the FRFs as UFF 58 (complex, Hz) to a new .unv/.uff")
    f.add_argument("--force", **force)
    f.set_defaults(func=cmd_frf)

    r = sub.add_parser("run", help="time-domain run-up in Exudyn, logged to Rerun (the main job)")
    r.add_argument("scenario", nargs="?")
    r.add_argument("--rpm", help="START:STOP [rpm] of a linear run-up")
    r.add_argument("--duration", help="simulated time [s]")
    r.add_argument("--solver", help="override [runup] solver: auto, rk44, rk67, generalized_alpha (Exudyn) or exact "
                   "(the exact discrete-time modal update, linear scenarios)")
    r.add_argument("--out", help="output .rrd path (must not exist)")
    r.add_argument("--json", action="store_true")
    r.add_argument("--force", **force)
    r.add_argument("--plot", action="store_true", help="write the order analysis as PNG figures into logs/")
    r.set_defaults(func=cmd_run)

    v = sub.add_parser("view", help="open a recording in the Rerun viewer (default: the latest under logs/)")
    v.add_argument("rrd", nargs="?", help=".rrd file (default: the most recent one in logs/)")
    v.set_defaults(func=cmd_view)

    s = sub.add_parser("static", help="static equilibrium under the scenario's load cases: mount deflections, "
                                      "strains, forces, E/T displacement")
    s.add_argument("scenario", nargs="?")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=cmd_static)

    o = sub.add_parser("optimize", help="optimal mount design, Eq. 15")
    o.add_argument("scenario", nargs="?")
    o.add_argument("--case", choices=("1", "2", "3", "all"), default="2",
                   help="1: coupling neglected; 2: coupled; 3: coupled + front-bending frequency free; all: Table 5")
    o.add_argument("--method", choices=("nelder-mead", "global"), default="nelder-mead")
    o.add_argument("--json", action="store_true")
    o.add_argument("--plot", action="store_true", help="write PNG figures into logs/")
    o.add_argument("--check-time", action="store_true",
                   help="check initial and optimum in Exudyn (dwells at the peaks, run-ups recorded to Rerun)")
    o.add_argument("--force", **force)
    o.add_argument("--robust", action="store_true",
                   help="optimise mean + k sigma (or a percentile) of Eq. 15 over the [study] tolerances")
    o.add_argument("--workers", type=int, help="Dask workers for the population (default: in this process; "
                   "with --robust or --scheduler: the machine's cores)")
    o.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    o.set_defaults(func=cmd_optimize)

    s = sub.add_parser("study", help="design study on Dask: tolerance Monte Carlo, Sobol sensitivity, grid sweep")
    s.add_argument("scenario", nargs="?")
    s.add_argument("--kind", choices=("montecarlo", "sobol", "grid"), default="montecarlo")
    s.add_argument("--samples", type=int, help="Monte Carlo samples, or SALib's N for sobol (default: [study])")
    s.add_argument("--workers", type=int, help="Dask workers of the local cluster (default: the machine's cores; "
                   "0: in this process)")
    s.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    s.add_argument("--batch-size", type=int, help="samples per task (default: [study] batch_size)")
    s.add_argument("--resume", help="continue this unfinished logs/study-….zarr (default: the newest unfinished "
                   "store of the same study)")
    s.add_argument("--time", action="store_true", help="Exudyn run-ups, one per sample (Monte Carlo)")
    s.add_argument("--json", action="store_true")
    s.add_argument("--plot", action="store_true", help="write PNG figures into logs/")
    s.add_argument("--force", **force)
    s.set_defaults(func=cmd_study)
    return p


def _fail(prefix: str, message, code: int) -> int:
    print(f"simmount: {prefix}{' '.join(str(message).split())}", file=sys.stderr)
    return code


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    with interrupts.handled():
        try:
            code = args.func(args)
            sys.stdout.flush()  # a full disk or a closed pipe under stdout is reported here, not at exit
            return code
        except BrokenPipeError:  # `simmount … | head`: the reader left; say nothing more on stdout
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            return EXIT_OUTPUT
        except InputError as e:
            return _fail("error: ", e, EXIT_INPUT)
        except SimulationError as e:
            return _fail("simulation stopped: ", e, EXIT_SIMULATION)
        except OutputError as e:
            return _fail("write failed: ", e, EXIT_OUTPUT)
        except interrupts.Interrupted as e:
            return _fail("", f"{e.reason()}; files written so far are kept and finalised", e.exit_code)
        except KeyboardInterrupt:
            return _fail("", "interrupted (Ctrl-C); files written so far are kept and finalised", 130)
        except OSError as e:  # printing the results failed (stdout on a full disk, an I/O error)
            return _fail("write failed: ", f"{e.filename or 'standard output'}: {e.strerror or e}", EXIT_OUTPUT)
        except MemoryError:
            return _fail("error: ", "out of memory; a smaller run (or no --force) stays within the estimates",
                         EXIT_MEMORY)
        except Exception as e:  # a bug: one line, the traceback only on request
            if os.environ.get("SIMMOUNT_DEBUG"):
                raise
            return _fail("internal error: ", f"{type(e).__name__}: {e} (a bug; SIMMOUNT_DEBUG=1 shows the "
                         "traceback)", EXIT_INTERNAL)


if __name__ == "__main__":
    sys.exit(main())
