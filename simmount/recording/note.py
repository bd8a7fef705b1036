"""The small replacement recording written when a run's ``.rrd`` could not be written.

It carries only the summary (why the recording is missing), the ``complete = false``
property and one event, under a two-view blueprint: a few tens of kB, so that it fits
where the run's recording did not. It is encoded in memory and written with Python's
own file I/O, not by the SDK's file sink: that sink only logs a write error from its own
thread, and a sink whose writer thread stops while a flush is pending blocks
``disconnect`` (and the interpreter's exit) for good. Here a write error is an
`OSError` in the caller's thread.
"""

from __future__ import annotations

import uuid
from pathlib import Path

import rerun as rr
import rerun.blueprint as rrb

from .pandas_hold import holding
from .recorder import SDK_VERSION


@holding
def write_note_recording(path, name: str, summary_md: str) -> None:
    """Write ``path`` (replaced if it exists) as a minimal recording that says why.

    Parameters
    ----------
    path : Path
        The ``.rrd`` to write.
    name : str
        Scenario name (the ``scenario`` property).
    summary_md : str
        Markdown of the summary view.

    Raises
    ------
    OSError
        The file could not be written (the caller removes what is left of it).
    """
    rec = rr.RecordingStream("simmount", recording_id=str(uuid.uuid4()))
    mem = rec.memory_recording()
    rr.send_blueprint(
        rrb.Blueprint(
            rrb.Vertical(rrb.TextDocumentView(origin="summary", name="summary"),
                         rrb.TextLogView(origin="events", name="events"), row_shares=[3, 1]),
            collapse_panels=True,
        ),
        make_active=True,
        make_default=True,
        recording=rec,
    )
    rec.log("summary", rr.TextDocument(summary_md, media_type=rr.MediaType.MARKDOWN), static=True)
    rec.log("events", rr.TextLog("run INCOMPLETE", level="ERROR"), static=True)
    rec.send_property("simmount", rr.AnyValues(scenario=name, rerun_sdk=SDK_VERSION, complete=False))
    rec.flush()
    data = mem.drain_as_bytes()
    rr.disconnect(recording=rec)
    with open(Path(path), "wb") as f:
        f.write(data)
        f.flush()
