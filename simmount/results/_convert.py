"""What every result's conversions share: the lazy pandas/xarray imports and the figures
drawn or written (``plot(path=None)``)."""

from __future__ import annotations

import contextlib
import sys
from pathlib import Path


def pandas():
    """pandas, or an ImportError saying how to get it (``to_dataframe`` is optional)."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("to_dataframe() needs pandas, which is not installed: "
                          "pip install 'simmount[dataframe]' (or pip install pandas)") from e
    # a recording held pandas back from pyarrow (simmount.recording.pandas_hold): let it look again
    lib = sys.modules.get("pyarrow.lib")
    if lib is not None:
        with contextlib.suppress(Exception):
            _ = lib._pandas_api.pd
    return pd


def xarray():
    import xarray as xr

    return xr


def figures(draws, path=None) -> list:
    """Draw each figure of ``draws`` (``[(name parts, draw(path))]``).

    ``path`` None: the matplotlib Figures, nothing written. A directory: each figure as a
    new PNG in it, named from the parts as the CLI names them (never overwriting), and the
    written paths are returned instead.
    """
    if path is None:
        return [draw(None) for _, draw in draws]
    from ..io.paths import check_output_dir, new_written_output

    directory = Path(path)
    if not directory.is_dir():  # an existing directory is not probed again: a write error there is an OutputError
        check_output_dir(directory)
    return [new_written_output(directory, parts, ".png", draw) for parts, draw in draws]


def units(**kw) -> dict:
    return {"units": kw.pop("units"), **kw}
