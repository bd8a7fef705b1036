"""Result objects of the Python API (`simmount.api`): one frozen dataclass per analysis.

Each holds the analysis' arrays (SI, non-SI units in the names) and offers
``to_json()`` (exactly the dict the CLI's ``--json`` prints), ``to_xarray()`` (named
dimensions, coordinates, units in ``attrs``), ``to_dataframe()`` (pandas, optional) and
``plot()`` (through `simmount.plots`, the only matplotlib user), as python-control's
response objects do. Importing this package imports numpy only; xarray, pandas and
matplotlib are imported by the methods that need them.
"""

from .frf import FrfResult
from .modes import ModesResult
from .optimize import OptimizeResult
from .run import RunResult
from .static import StaticResult
from .study import StudyResult
from .transfer import TransferResult

__all__ = ["FrfResult", "ModesResult", "OptimizeResult", "RunResult", "StaticResult", "StudyResult", "TransferResult"]
