"""The 3D frame in the .rrd: `Foundation.polylines` drawn as line strips deformed by
display_scale · Φ q_c, read back and checked against an independent recomputation."""

from __future__ import annotations

import os
from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("rerun")
pytest.importorskip("exudyn")

from test_recording import SHORT
from test_timedomain_model import UNBALANCE, make_system

from simmount.recording import RunRecorder, read_recording
from simmount.timedomain import run

os.environ.setdefault("RERUN_STRICT", "1")
import rerun as rr

rr.set_strict_mode(True)  # bad logging calls raise instead of warning

# display scale given explicitly, so the test knows it without reading the file; large
# enough that the drawn deformation (~1 mm) is far above the float32 storage error
SCALE = 1.0e4
FPS = 40.0


def _with_frame(system):
    """The synthetic foundation plus a small drawn frame: two 5-node rails and a
    3-node cross-member sharing the rails' front nodes (random shapes)."""
    f = system.foundation
    p0 = len(f.point_names)
    x = np.linspace(0.7, -3.4, 5)
    left = np.column_stack([x, np.full(5, 0.43), np.full(5, 0.5)])
    right = left * np.array([1.0, -1.0, 1.0])
    mid = np.array([[0.7, 0.0, 0.5]])
    extra = np.vstack([left, right, mid])
    rng = np.random.default_rng(7)
    phi_extra = rng.normal(0.0, 0.1, (extra.shape[0], 3, f.n_modes))
    names = [f"frame/rail_left/{i:03d}" for i in range(5)] + [f"frame/rail_right/{i:03d}" for i in range(5)]
    lines = (p0 + np.arange(5), p0 + 5 + np.arange(5), np.array([p0, p0 + 10, p0 + 5]))
    fnd = replace(
        f,
        point_names=f.point_names + tuple(names) + ("frame/cross_1/001",),
        points=np.vstack([f.points, extra]),
        phi=np.concatenate([f.phi, phi_extra], axis=0),
        polylines=lines,
    )
    return system.with_foundation(fnd)


def _record(system, path):
    """Simulate without recording, then feed the history to a recorder with a known scale."""
    r = run(system, UNBALANCE, SHORT, name="frame", record=False)
    rec = RunRecorder(path, system, "frame", display_scale=SCALE)
    rec.log_static("settings", SHORT.speed_profile())
    rec.log_chunk(r.history, FPS)
    rec.finish("done", True)
    return r.history, read_recording(path)


def _rows(d, entity, component):
    """Per-row lists of one component and the row times [ns], sorted by time."""
    e = d[entity]
    rows = [row for c in e[component] for row in c.to_pylist()]
    t = np.concatenate([np.asarray(c.cast("int64").to_numpy()) for c in e["time"]])
    order = np.argsort(t, kind="stable")
    return [rows[i] for i in order], t[order]


@pytest.fixture(scope="module")
def framed(tmp_path_factory):
    system = _with_frame(make_system())
    h, d = _record(system, tmp_path_factory.mktemp("rrd") / "frame.rrd")
    return system, h, d


def test_frame_strips_are_the_deformed_polylines(framed):
    system, h, d = framed
    f = system.foundation
    strips, t_ns = _rows(d, "/world/frame", "LineStrips3D:strips")
    assert (
        len(strips) >= 0.6 * FPS * 0.9
    )  # one row per 1/FPS frame over the 0.6 s run (boundary frames aside)
    sample_ns = np.round(h.time_s * 1e9).astype(np.int64)
    for k in (0, len(strips) // 2, len(strips) - 1):
        row = strips[k]
        assert [len(s) for s in row] == [len(x) for x in f.polylines]  # 3 strips of 5, 5, 3 points
        # the frame's q is the logged sample at the frame's time stamp
        j = int(np.flatnonzero(sample_ns == t_ns[k])[0])
        q = h.modal[:, j]
        for s, idx in zip(row, f.polylines, strict=True):
            expect = f.points[idx] + SCALE * np.einsum("pik,k->pi", f.phi[idx], q)
            # the viewer stores positions as float32: half an ulp at |coordinate| ≤ 4 m
            # is 2.4e-7 m; 1e-6 m leaves margin for the float64 sum order
            np.testing.assert_allclose(np.asarray(s, float), expect, rtol=0, atol=1e-6)
    # the check has teeth: the deformation is 100× the tolerance, not the undeformed geometry
    assert np.max(np.abs(np.asarray(strips[-1][0]) - f.points[f.polylines[0]])) > 1e-4


def test_labelled_points_are_the_named_points_only(framed):
    _, _, d = framed
    pos, _ = _rows(d, "/world/frame/points", "Points3D:positions")
    assert all(len(p) == 4 for p in pos)  # 3 mount points + passenger_centre, no frame nodes
    labels = [row for c in d["/world/frame/points"]["Points3D:labels"] for row in c.to_pylist() if row]
    assert labels[0] == ["mount1", "mount2", "mount3", "passenger_centre"]


def test_without_polylines_the_segments_stay(tmp_path):
    """No mesh: today's drawing, 3 ring segments between the mounts + 3 spokes to the response point."""
    _, d = _record(make_system(), tmp_path / "plain.rrd")
    strips, _ = _rows(d, "/world/frame", "LineStrips3D:strips")
    assert strips and all(len(r) == 6 and all(len(s) == 2 for s in r) for r in strips)
