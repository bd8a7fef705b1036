"""Reading an ``.rrd`` back (tests and tools)."""

from __future__ import annotations

from .pandas_hold import holding


def read_recording(path) -> dict:
    """Read an ``.rrd`` back: ``{entity path: {component: list of arrays}, ...}`` plus
    ``"__blueprint__": bool`` (a blueprint is embedded) and per-entity index columns
    under the timeline's name (``"time"``, ``"rpm"``)."""
    from rerun.chunk import RrdReader

    reader = RrdReader(str(path))
    out: dict = {}
    for chunk in reader.stream():
        batch = chunk.to_record_batch() if hasattr(chunk, "to_record_batch") else chunk.to_arrow()
        ent = chunk.entity_path if hasattr(chunk, "entity_path") else None
        d = out.setdefault(str(ent), {})
        for name, col in zip(batch.schema.names, batch.columns, strict=True):
            d.setdefault(name, []).append(col)
    out["__blueprint__"] = len(reader.blueprints()) > 0
    return out


def read_blueprint(path) -> dict:
    """The default blueprint embedded in an ``.rrd`` (the one written last), as
    ``{blueprint entity path: {component: value}}`` — e.g.
    ``/view/<id>``: ``ViewBlueprint:class_identifier``, ``ViewBlueprint:space_origin``,
    ``ViewBlueprint:display_name``; ``/view/<id>/ViewContents``: ``ViewContents:query``;
    ``/time_panel``: ``TimePanelBlueprint:timeline``, ``TimePanelBlueprint:state``."""
    from rerun.chunk import RrdReader

    reader = RrdReader(str(path))
    best, best_time = None, None
    for store in reader.blueprints():
        ents: dict = {}
        latest = None
        for chunk in reader.stream(store=store):
            batch = chunk.to_record_batch()
            if "log_time" in batch.schema.names:
                t = int(batch.column("log_time").cast("int64").to_numpy().max())
                latest = t if latest is None else max(latest, t)
            d = ents.setdefault(str(chunk.entity_path), {})
            for name in batch.schema.names:
                if name in ("rerun.controls.RowId", "log_time", "blueprint"):
                    continue
                v = batch.column(name).to_pylist()[-1]
                d[name] = v[0] if isinstance(v, list) and len(v) == 1 else v
        if best_time is None or (latest is not None and latest > best_time):
            best, best_time = ents, latest
    return best or {}


@holding
def verify_recording(path) -> str | None:
    """Why ``path`` is not a complete, readable ``.rrd`` (None when it is): the footer and
    manifest the sink writes when finalised are there, and every store's manifest reads. The
    SDK's file sink only logs a write error (a full disk, a file-size limit) from its own
    thread; after one it writes nothing more, so the footer is missing or its chunks point
    past the end of the file — which is how a caller learns of one. (Reading the manifest
    costs ~0.02 s on a 40 MB run; decoding every chunk, as before, 0.1–0.2 s.)"""
    import warnings

    from rerun.chunk import RrdReader

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # "RRD file has no footer/manifest" is only a warning
            reader = RrdReader(str(path))
            stores = reader.recordings()
            if not stores:
                return "no recording in it"
            for st in stores + reader.blueprints():
                reader.store(store=st)
    except Exception as e:  # the reader raises RuntimeError, OSError or the promoted warning
        text = str(e).splitlines()[0] if str(e) else type(e).__name__
        if "no footer" in text:
            return "no footer: its writing stopped before it was finalised"
        return text
    return None
