"""Calibration plumbing: knobs read, set and written back into the TOML; command-line parsing."""

from pathlib import Path

import numpy as np
import pytest

from simmount.structure import calibrate as cal
from simmount.structure.params import read_structure_params

STRUCTURE = Path(__file__).resolve().parents[1] / "scenarios" / "jeep_structure.toml"


def test_knobs_written_back_round_trip_with_comments_kept(tmp_path):
    path = tmp_path / "s.toml"
    text = STRUCTURE.read_text()
    path.write_text(text)
    p = read_structure_params(path)
    values = np.array([cal.get_knob(p, k) for k in cal.KNOBS])
    scaled = values * np.linspace(1.05, 1.3, values.size)  # a different factor per knob: catches mix-ups
    cal.write_knobs(path, cal.set_knobs(p, scaled))
    back = read_structure_params(path)
    # written with 4 significant digits: relative error ≤ 5e-4
    np.testing.assert_allclose([cal.get_knob(back, k) for k in cal.KNOBS], scaled, rtol=5e-4)
    new, old = path.read_text().splitlines(), text.splitlines()
    assert len(new) == len(old)
    for a, b in zip(old, new):
        if "#" in a:  # every comment survives on its line
            assert a[a.index("#"):] in b


def test_rows_and_stages_options():
    assert cal._rows("1,2,24") == [0, 1, 16]
    assert cal._rows(None) is None
    assert cal._stages("B,AB") == ("B", "AB")
    with pytest.raises(SystemExit):
        cal._rows("17")  # the paper lists modes 1-16 and 24
    with pytest.raises(SystemExit):
        cal._stages("A,C")
