"""Run the command line in this process (`simmount.cli.main`): ~100× faster than a
subprocess, so the property-based and bad-input tests can afford hundreds of runs."""

from __future__ import annotations

import contextlib
import copy
import io
import os
import tomllib
from dataclasses import dataclass
from pathlib import Path

from simmount.cli import main
from simmount.io.toml_write import dumps

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


@dataclass
class Result:
    code: object  # int exit code, or the exception that escaped main (a bug)
    out: str
    err: str

    @property
    def err_lines(self) -> list:
        return [line for line in self.err.splitlines() if line.strip()]


def cli(args, cwd) -> Result:
    """``simmount ARGS`` in ``cwd``; an exception escaping `main` is returned, not raised."""
    out, err = io.StringIO(), io.StringIO()
    old = os.getcwd()
    os.chdir(cwd)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main([str(a) for a in args])
            except SystemExit as e:  # argparse
                code = e.code
            except BaseException as e:  # noqa: BLE001 - reported to the test as the outcome
                code = e
    finally:
        os.chdir(old)
    return Result(code, out.getvalue(), err.getvalue())


def shipped(name: str) -> dict:
    """A shipped scenario as a dict, its file references made absolute (it is written elsewhere)."""
    d = tomllib.loads((SCENARIOS / name).read_text())
    f = d.get("foundation", {})
    for key in ("structure", "file"):
        if key in f and not str(f[key]).startswith("builtin:"):  # a built-in name works from anywhere
            f[key] = str(SCENARIOS / f[key])
    return d


def write(d: dict, path: Path) -> Path:
    path.write_text(dumps(copy.deepcopy(d)))
    return path


def tree(root: Path) -> dict:
    """``{relative path: size}`` of every file and directory under ``root``."""
    out = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for n in dirnames + filenames:
            p = Path(dirpath) / n
            out[str(p.relative_to(root))] = p.stat().st_size if p.is_file() else -1
    return out
