"""wakesweep: read and plot the outputs of the wakesweep free-wake simulator.

>>> import wakesweep as ws
>>> ds = ws.load_case("out/cases/c0001.h5")        # histories (xarray.Dataset or CaseData)
>>> ds.params["flow.u_inf"], ds.attrs["status"]
>>> snap = ws.wake_snapshot(ds, t=2.0)              # nearest stored wake snapshot
>>> df = ws.load_study("out")                       # the study index, one row per case
>>> ws.plot_histories(ws.case_files("out")[:3], out="histories.png")

Command line: ``python3 -m wakesweep plot KIND PATHS... -o OUT.png`` and
``python3 -m wakesweep report DIR``.
"""

from .case import (CaseData, CaseFileError, Params, WakeSnapshot, case_params, load_case,
                   read_params, wake_snapshot, wake_times)
from .plots import (plot_flutter_map, plot_histories, plot_scatter, plot_wagner, plot_wake,
                    wagner_response)
from .report import write_report
from .study import StudyError, case_files, load_flutter, load_study
from .theory import theodorsen, wagner_exact, wagner_jones

__version__ = "0.1.0"

__all__ = [
    "CaseData", "CaseFileError", "Params", "StudyError", "WakeSnapshot", "case_files",
    "case_params", "load_case", "load_flutter", "load_study", "plot_flutter_map",
    "plot_histories", "plot_scatter", "plot_wagner", "plot_wake", "read_params", "theodorsen",
    "wagner_exact", "wagner_jones", "wagner_response", "wake_snapshot", "wake_times",
    "write_report",
]
