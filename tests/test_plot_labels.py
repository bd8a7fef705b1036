"""Study plots speak engineering (issue 18, item 6): every input of the default [study] gets a name
with 1-based mount numbers and the foundation's mode names, and a unit people read."""

import re
from pathlib import Path

from simmount.io.scenario import load_scenario
from simmount.plots.labels import field_label, output_label

ROOT = Path(__file__).resolve().parents[1]


def test_default_study_inputs_have_engineering_names():
    sc = load_scenario(ROOT / "scenarios" / "default.toml")
    f = sc.system.foundation
    names = tuple(f.mode_name(k) for k in range(f.n_modes))
    for inp in sc.study.inputs:
        label, scale = field_label(inp.field, names)
        assert label != inp.field and "[" in label and not re.search(r"\[\d\]", label), inp.field
        m = re.fullmatch(r"mounts\[(\d)\]\.offset_m\[(\d)\]", inp.field)
        if m:  # 0-based index i is mount i + 1; offsets in mm
            assert label == f"mount {int(m.group(1)) + 1} offset {'xyz'[int(m.group(2))]} [mm]" and scale == 1e3
        m = re.fullmatch(r"foundation\.mode_freq_hz\.(\d+)", inp.field)
        if m:  # 1-based mode numbers, named as `simmount modes` names them
            assert f"({names[int(m.group(1)) - 1]})" in label
    assert output_label("rz_max_m") == ("|RZ|max, passenger-compartment displacement [µm]", 1e6)
