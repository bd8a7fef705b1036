"""docs/example_api.py runs as a user runs it: its own process, a working directory of its own."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_api_example_runs_and_writes_only_its_figures(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "docs" / "example_api.py")], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120, env={"MPLBACKEND": "Agg",
                                                                        "PATH": "/usr/bin:/bin",
                                                                        "TMPDIR": str(tmp_path)})
    assert r.returncode == 0, r.stderr
    assert "first coupled modes [Hz]:" in r.stdout and "run complete: True" in r.stdout
    pngs = [Path(line.split(" ", 1)[1]) for line in r.stdout.splitlines() if line.startswith("wrote ")]
    assert len(pngs) == 3 and all(p.is_file() and p.is_relative_to(tmp_path) for p in pngs)
    assert sorted(p.name for p in tmp_path.iterdir()) == [pngs[0].parent.name]  # no logs/, no .rrd
