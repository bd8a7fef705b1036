"""Output paths: names from one cleaning function, nothing outside logs/ or --out,
writability checked before the work, no empty or partial file left behind."""

from __future__ import annotations

import errno
import json
import os

import pytest

from simmount.io.paths import MAX_NAME_CHARS, clean_name, new_output
from tests.cli_inprocess import SCENARIOS, cli, shipped, tree, write

RIGID = SCENARIOS / "rigid.toml"
HOSTILE = ["x/../../escape", "../up", "/abs/path", "a\\b", "..", ".hidden", "sp ace", "ü-nicode", "y" * 300, "-dash", ""]


@pytest.mark.parametrize("name", HOSTILE, ids=range(len(HOSTILE)))
def test_clean_name_is_a_safe_file_name_part(name):
    c = clean_name(name)
    assert 0 < len(c) <= MAX_NAME_CHARS
    assert set(c) <= set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.+-")
    assert not c.startswith((".", "-", "+")) and ".." not in c and "/" not in c


def test_clean_name_keeps_safe_names_and_separates_cleaned_ones():
    assert clean_name("paper-jeep") == "paper-jeep"  # unchanged: the names users know
    cleaned = {clean_name(n) for n in ["a/b", "a_b", "a b", "a\\b", "y" * 300, "y" * 301]}
    assert len(cleaned) == 6  # a changed or cut name carries a hash of the original


def test_new_output_never_overwrites(tmp_path):
    a = new_output(tmp_path, ("run", "x/../y"), ".rrd")
    b = new_output(tmp_path, ("run", "x/../y"), ".rrd")
    assert a != b and a.parent == b.parent == tmp_path and a.stat().st_size == 0


def _only_logs_changed(root, before):
    """Every path created under ``root`` since ``before`` lies in logs/."""
    new = set(tree(root)) - set(before)
    outside = sorted(p for p in new if not (p == "logs" or p.startswith("logs" + os.sep)))
    assert not outside, outside
    return sorted(p for p in new if p.startswith("logs" + os.sep))


@pytest.mark.parametrize("name", ["x/../../escape", "z" * 300, "a\\..\\b"])
def test_frf_plots_stay_in_logs(tmp_path, name):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    d = shipped("rigid.toml")
    d["name"] = name
    s = write(d, work / "s.toml")
    before = tree(tmp_path)
    r = cli(["frf", s, "--plot", "--rpm", "600:900:100"], work)
    assert r.code == 0, r.err
    rel = os.path.relpath(work, tmp_path)
    new = set(tree(tmp_path)) - set(before)
    assert new and all(p.startswith(os.path.join(rel, "logs")) for p in new), sorted(new)
    pngs = sorted((work / "logs").glob("*.png"))
    assert len(pngs) == 2 and all(len(p.name) <= MAX_NAME_CHARS + 40 for p in pngs)  # rigid: forces, isolation


def test_optimize_writes_only_into_logs(tmp_path):
    d = shipped("default.toml")
    d["name"] = "x/../../escape"
    d["optimize"]["max_evaluations"] = 10  # the paths matter here, not the optimum
    s = write(d, tmp_path / "s.toml")
    before = tree(tmp_path)
    r = cli(["optimize", s, "--case", "1", "--json"], tmp_path)
    assert r.code == 0, r.err
    written = _only_logs_changed(tmp_path, before)
    assert len(written) == 1 and written[0].endswith(".toml") and "escape" in written[0]
    assert json.loads(r.out)["scenario_out"].startswith("logs/optimum-x_escape-")


def test_modes_full_figure_stays_in_logs(tmp_path):
    d = shipped("default.toml")
    d["name"] = "../../fig/escape"
    s = write(d, tmp_path / "s.toml")
    before = tree(tmp_path)
    r = cli(["modes", s, "--full", "--json"], tmp_path)
    assert r.code == 0, r.err
    written = _only_logs_changed(tmp_path, before)  # Fig. 4 and the driving-point figure
    assert len(written) == 2 and all(p.endswith(".png") for p in written)
    out = json.loads(r.out)
    assert out["fig4_png"].startswith("logs/fig4-fig_escape-")
    assert out["driving_point_png"].startswith("logs/driving-point-fig_escape-")


def test_run_name_with_a_nul_byte_is_refused_and_a_long_one_is_cut(tmp_path):
    d = shipped("rigid.toml")
    d["name"] = "q" * 300
    s = write(d, tmp_path / "s.toml")
    r = cli(["run", s, "--duration", "0.2", "--json"], tmp_path)
    assert r.code == 0, r.err
    rrd = json.loads(r.out)["rrd"]
    assert rrd.startswith("logs/run-") and len(os.path.basename(rrd)) <= MAX_NAME_CHARS + 30
    d["name"] = "bad\x00name"
    r = cli(["run", write(d, tmp_path / "t.toml"), "--duration", "0.2"], tmp_path)
    assert r.code == 2 and "name: is 'bad\\x00name'" in r.err


@pytest.mark.parametrize("command", [["frf", RIGID, "--plot", "--rpm", "600:700:50"], ["run", RIGID, "--duration", "0.2"],
                                     ["optimize", SCENARIOS / "default.toml"],
                                     ["modes", SCENARIOS / "default.toml", "--full"]],
                         ids=["frf --plot", "run", "optimize", "modes --full"])
def test_logs_a_regular_file_is_refused_before_the_work(tmp_path, command, monkeypatch):
    (tmp_path / "logs").write_text("not a directory")
    from simmount.optimize import cases

    monkeypatch.setattr(cases, "optimize_problem", lambda *a, **k: pytest.fail("optimised before the check"))
    r = cli(command, tmp_path)
    assert r.code == 2 and len(r.err_lines) == 1, r.err
    assert "logs: <output directory>: is a regular file" in r.err
    assert (tmp_path / "logs").read_text() == "not a directory"


def test_unwritable_logs_is_refused_before_optimising(tmp_path, monkeypatch):
    """The write probe fails (as on a read-only logs/; root ignores chmod, so the failure is
    injected at os.open): optimize refuses at once instead of losing its work at the end."""
    from simmount.io import paths
    from simmount.optimize import cases

    real_open = os.open

    def ro_open(path, flags, *a):
        if ".simmount-probe" in str(path) or str(path).startswith("logs"):
            raise OSError(errno.EROFS, "Read-only file system")
        return real_open(path, flags, *a)

    monkeypatch.setattr(paths.os, "open", ro_open)
    monkeypatch.setattr(cases, "optimize_problem", lambda *a, **k: pytest.fail("optimised before the check"))
    r = cli(["optimize", SCENARIOS / "default.toml"], tmp_path)
    assert r.code == 2 and "is not writable (Read-only file system)" in r.err, r.err


def test_optimum_is_printed_when_it_cannot_be_written(tmp_path, monkeypatch):
    """The disk fills during the optimisation: exit 4, and the optimal scenario is in the
    output instead of lost."""
    from pathlib import Path

    def full(self, *a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    d = shipped("default.toml")
    d["optimize"]["max_evaluations"] = 10
    s = write(d, tmp_path / "s.toml")
    monkeypatch.setattr(Path, "write_text", full)
    r = cli(["optimize", s, "--case", "2", "--json"], tmp_path)
    assert r.code == 4 and "No space left on device" in r.err
    out = json.loads(r.out)
    assert out["scenario_out"] is None and "[optimize.variables]" in out["scenario_toml"]
    assert not [p for p in (tmp_path / "logs").iterdir()]


def test_plot_write_error_leaves_no_file(tmp_path, monkeypatch):
    import simmount.plots.response as pr

    def enospc(*a, **k):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(pr, "plot_mount_forces", enospc)
    r = cli(["frf", RIGID, "--plot", "--rpm", "600:700:50"], tmp_path)
    assert r.code == 4 and "No space left on device" in r.err and len(r.err_lines) == 1
    assert list((tmp_path / "logs").iterdir()) == []


def test_out_is_never_claimed_by_a_refused_run(tmp_path):
    """A validation failure after --out was given leaves no 0-byte file blocking the name."""
    d = shipped("rigid.toml")
    d["runup"] = {"solver": "rk44", "step_s": 0.01}  # too large for the excitation: refused at run start
    s = write(d, tmp_path / "s.toml")
    out = tmp_path / "sub" / "x.rrd"
    r = cli(["run", s, "--out", out], tmp_path)
    assert r.code == 2 and "runup.step_s" in r.err
    assert not out.exists()
    r = cli(["run", RIGID, "--duration", "0.2", "--out", out], tmp_path)
    assert r.code == 0 and out.stat().st_size > 0, r.err


def test_out_that_exists_is_untouched(tmp_path):
    out = tmp_path / "keep.rrd"
    out.write_bytes(b"precious")
    r = cli(["run", RIGID, "--duration", "0.2", "--out", out], tmp_path)
    assert r.code == 2 and "--out: already exists" in r.err
    assert out.read_bytes() == b"precious"


def test_out_under_a_regular_file(tmp_path):
    (tmp_path / "f").write_text("x")
    r = cli(["run", RIGID, "--duration", "0.2", "--out", tmp_path / "f" / "x.rrd"], tmp_path)
    assert r.code == 2 and len(r.err_lines) == 1 and "--out: is a regular file" in r.err, r.err


def test_stdout_on_a_full_disk(tmp_path):
    """`simmount modes --json > file` on a full disk: exit 4 and a message, not exit 0 with a
    truncated file or a traceback at interpreter exit (stdout is flushed inside main)."""
    import contextlib
    import io

    from simmount.cli import main

    class Full(io.StringIO):
        def flush(self):
            raise OSError(errno.ENOSPC, "No space left on device")

    err = io.StringIO()
    with contextlib.redirect_stdout(Full()), contextlib.redirect_stderr(err):
        code = main(["modes", str(RIGID), "--json"])
    assert code == 4 and err.getvalue().strip() == "simmount: write failed: standard output: No space left on device"


def test_interrupt_while_writing_a_plot_leaves_no_partial_file(tmp_path, monkeypatch):
    import simmount.plots.response as pr

    def half_then_interrupted(flex, rigid, path, *args, **kwargs):  # plot_mount_forces, cut short
        path.write_bytes(b"\x89PNG half")
        raise KeyboardInterrupt

    monkeypatch.setattr(pr, "plot_mount_forces", half_then_interrupted)
    r = cli(["frf", RIGID, "--plot", "--rpm", "600:700:50"], tmp_path)
    assert r.code == 130 and len(r.err_lines) == 1
    assert list((tmp_path / "logs").iterdir()) == []


@pytest.mark.parametrize("robust", [False, True], ids=["nominal", "robust"])
def test_optimum_that_cannot_be_written_is_printed_and_exits_4(tmp_path, monkeypatch, robust):
    """A write error after the search (the disk filled while it ran): the results still reach the
    user — the JSON with the optimum's scenario text in `scenario_toml` — and the exit code is 4."""
    from simmount.errors import OutputError
    from simmount.optimize import cli_support

    def full(*a, **k):
        raise OutputError("logs/optimum-….toml: No space left on device")

    monkeypatch.setattr(cli_support, "write_optimum", full)
    d = shipped("default.toml")
    d["optimize"]["max_evaluations"] = 10  # the paths matter here, not the optimum
    d["study"]["robust"] = {"samples": 2, "measure": "mean_std", "k": 1.0, "validation_samples": 4}
    s = write(d, tmp_path / "s.toml")
    r = cli(["optimize", s, "--case", "2", "--json"] + (["--robust"] if robust else []), tmp_path)
    assert r.code == 4 and "No space left" in r.err, r.err
    out = json.loads(r.out)
    assert out["scenario_out"] is None and "[optimize]" in out["scenario_toml"]
    assert ("robust" in out) == robust
