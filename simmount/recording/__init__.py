"""Rerun recording of a run-up: the only package that imports rerun.

One ``.rrd`` per run with an embedded default blueprint. Modules, by concern:

* `recorder` — `RunRecorder`, the stream of one run (histories as they arrive,
  then envelopes, order analysis, operating deflection shapes, events, summary);
* `series` — scalar series: entity paths, display units, colours, both timelines;
* `maps` — the rpm × frequency and rpm × order colormaps as images with axes;
* `scene` — the 3D views: transient (``world/``) and operating deflection shape (``ods/``);
* `blueprint` — the default layout; `style` — colours and units shared by all;
* `note` — `write_note_recording`, the small recording that replaces one that could not be written;
* `readback` — `read_recording`, `verify_recording`; `viewer` — open a recording in the Rerun viewer,
  and render it headless to PNG;
* `pandas_hold` — pandas held back from pyarrow while the recorder calls rerun (0.35 s of start-up).
"""

from .blueprint import blueprint
from .note import write_note_recording
from .readback import read_blueprint, read_recording, verify_recording
from .recorder import FLUSH_SAMPLES, SDK_VERSION, RunRecorder
from .scene import equivalent_box as _equivalent_box

__all__ = ["FLUSH_SAMPLES", "SDK_VERSION", "RunRecorder", "_equivalent_box", "blueprint", "read_blueprint", "read_recording",
           "verify_recording", "write_note_recording"]
