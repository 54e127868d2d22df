"""wakesweep: read and plot the outputs of the wakesweep free-wake simulator.

>>> import wakesweep as ws
>>> ds = ws.load_case("out/cases/c0001.h5")        # histories (xarray.Dataset or CaseData)
>>> ds.params["flow.u_inf"], ds.attrs["status"]
>>> snap = ws.wake_snapshot(ds, t=2.0)              # nearest stored wake snapshot
>>> df = ws.load_study("out")                       # the study index, one row per case
>>> ds = ws.open_study("out")                       # the whole study as one xarray.Dataset
>>> ws.plot_histories(ws.case_files("out")[:3], out="histories.png")

Command line: ``python3 -m wakesweep plot KIND PATHS... -o OUT.png``, ``... animate CASE.h5 -o
wake.gif``, ``... xdmf CASE.h5`` and ``... report DIR`` (installed: ``wakesweep-py``). The submodules are imported on first use (matplotlib,
pandas and xarray are slow to import), so ``import wakesweep`` itself is cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_EXPORTS = {
    "animate": ["animate_wake"],
    "dataset": ["open_study"],
    "paraview": ["write_xdmf"],
    "case": ["CaseData", "CaseFileError", "Params", "WakeSnapshot", "case_params", "load_case",
             "read_params", "wake_snapshot", "wake_times"],
    "plots": ["default_groups", "plot_bifurcation", "plot_flutter_map", "plot_histories",
              "plot_scatter", "plot_wagner", "plot_wake", "wagner_response"],
    "report": ["write_report"],
    "study": ["StudyError", "case_files", "load_bifurcation", "load_flutter", "load_study"],
    "theory": ["theodorsen", "wagner_exact", "wagner_jones"],
}
_WHERE = {name: mod for mod, names in _EXPORTS.items() for name in names}
__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    if name in _EXPORTS or name in ("cli", "labels"):  # a submodule: wakesweep.case, ...
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'wakesweep' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
