"""The command line end to end (subprocess, as a user runs it)."""

import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from simmount.io.toml_write import dumps
from tests.test_scenario import inline

ROOT = Path(__file__).resolve().parents[1]
RIGID = ROOT / "scenarios" / "rigid.toml"


def simmount(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "simmount.cli", *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def write_toml(path: Path, d: dict) -> Path:
    path.write_text(dumps(d))
    assert tomllib.loads(path.read_text()) == d  # the writer round-trips the scenario subset
    return path


def test_modes_json_keys():
    r = simmount("modes", RIGID, "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert len(out["engine_rigid_hz"]) == 6 and out["foundation_hz"] == [] and len(out["coupled_hz"]) == 6
    assert len(out["coupled"]["labels"]) == 6 and set(out["coupled"]["energy_share"]) >= {"z", "pitch", "foundation"}


def test_frf_json_and_plots(tmp_path):
    sc = write_toml(tmp_path / "inline.toml", inline())
    r = simmount("frf", sc, "--rpm", "600:6000:100", "--json", "--plot", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert len(out["rpm"]) == 55
    assert set(out["mount_force_N"]) == {"mount1", "mount2", "mount3"}
    assert len(out["response_disp_m"]["passenger_centre"]) == 55
    assert set(out["rigid"]) >= {"mount_force_N", "response_disp_m"}
    pngs = sorted((tmp_path / "logs").glob("*.png"))
    assert len(pngs) == 3 and all(p.read_bytes()[:4] == b"\x89PNG" for p in pngs)  # forces, response, isolation
    # a second run writes new files, never over the first ones
    before = {p: p.stat().st_mtime_ns for p in pngs}
    assert simmount("frf", sc, "--rpm", "600:1000:200", "--plot", cwd=tmp_path).returncode == 0
    assert len(list((tmp_path / "logs").glob("*.png"))) == 6
    assert all(p.stat().st_mtime_ns == t for p, t in before.items())


def test_text_tables():
    r = simmount("frf", RIGID, "--rpm", "600:6000:200")
    assert r.returncode == 0 and "peak |F| [N]" in r.stdout  # a rigid-ground scenario: one foundation
    r = simmount("modes", RIGID)
    assert r.returncode == 0 and "kinetic-energy share" in r.stdout


@pytest.mark.parametrize("args,words", [
    (["frf", "{bad}"], "engine.mass_kg: is -1"),
    (["frf", RIGID, "--rpm", "900:600:10"], "--rpm: is start=900"),
    (["modes", "/nonexistent/x.toml"], "does not exist"),
])
def test_bad_input_exits_2_without_traceback(tmp_path, args, words):
    d = tomllib.loads(RIGID.read_text())
    d["engine"]["mass_kg"] = -1.0
    bad = write_toml(tmp_path / "bad.toml", d)
    r = simmount(*[str(bad) if a == "{bad}" else a for a in args])
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and words in r.stderr
