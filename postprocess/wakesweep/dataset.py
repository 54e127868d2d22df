"""A whole study as one ``xarray.Dataset`` (:func:`open_study`), without dask.

Layout of the result:

- dimension ``case`` (one per row of the index, in index order), with coordinate ``case`` =
  the case id (the file stem of ``DIR/cases/<id>.h5``);
- every swept parameter as a coordinate on ``case`` (``flow.u_inf``, ``section.mu`` …), with
  ``units`` (and ``long_name``); the other per-case columns of the index (``status``,
  ``message``, metrics, ``linear_*``) as data variables on ``case``, with their units;
- the time histories of the case files (``Hx``, ``Hz``, ``alpha``, ``Fn`` … ``n_vortices``) as
  ``(case, time)`` variables. Cases stopped early (diverged, failed, interrupted) are shorter:
  when every case's time axis is the start of one common axis (the same ``dt`` and
  ``output.history_every``), the shorter ones are padded with NaN after their last row
  (``n_vortices`` too, as float). Otherwise (different steps) there is no shared ``time``: the
  variables are on ``(case, step)`` and ``time`` itself is a ``(case, step)`` variable, NaN
  after each case's end. ``ds.attrs["time_layout"]`` says which (``"shared"``/``"per_case"``);
  ``ds["n_rows"]`` holds each case's own number of rows.

Names keep the dotted YAML keys, so select with ``ds["flow.u_inf"]`` or
``ds.sel(case=ds["flow.u_inf"] > 10)``; ``underscore=True`` renames ``.`` to ``_``
(``ds.flow_u_inf``) for attribute access and ``DataFrame.query``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import h5py
import numpy as np

from . import _h5, labels

if TYPE_CHECKING:
    import xarray

# Index columns that describe the case, not a result (kept as coordinates on `case`).
_COORD_COLUMNS = ("index", "status")


def _param_units(key: str) -> str:
    unit = labels.param_symbol_unit(key)[1]
    return {"deg": "degree", "": "1"}.get(unit, unit).replace("³", "3").replace("²", "2")


def _histories(path: str, variables: Sequence[str] | None) -> tuple[dict[str, np.ndarray],
                                                                    dict[str, dict[str, Any]]]:
    values: dict[str, np.ndarray] = {}
    attrs: dict[str, dict[str, Any]] = {}
    with h5py.File(path, "r") as f:
        for name, obj in _h5.members(f):
            if not isinstance(obj, h5py.Dataset) or obj.ndim != 1 or _h5.is_dimension_only(obj):
                continue
            if _h5.dimension_of(obj) not in (None, "time"):
                continue
            if variables is not None and name != "time" and name not in variables:
                continue
            values[name] = np.asarray(obj[...])
            attrs[name] = {k: v for k, v in _h5.attrs_of(obj).items()
                           if k in ("units", "long_name")}
    return values, attrs


def _rename(names: Sequence[str], underscore: bool) -> dict[str, str]:
    return {n: n.replace(".", "_") for n in names if underscore and "." in n}


def open_study(directory: str | os.PathLike[str], histories: bool = True,
               variables: Sequence[str] | None = None,
               underscore: bool = False) -> "xarray.Dataset":
    """The study in DIR as one ``xarray.Dataset`` on dimension ``case`` (see the module
    docstring for the layout). ``histories=False`` reads the index only (fast for thousands of
    cases); ``variables`` limits the histories read (e.g. ``["Hz", "alpha"]``);
    ``underscore=True`` renames dotted names to underscores. Cases whose file is missing or
    unreadable get NaN histories (their ``n_rows`` is 0)."""
    import xarray as xr

    from .study import load_study

    d = Path(directory)
    df = load_study(d)
    d = Path(df.attrs.get("directory", d))
    ids = [str(v) for v in (df["id"] if "id" in df.columns else range(len(df)))]
    declared = df.attrs.get("swept_keys", "")
    swept = [k for k in (declared.split(",") if isinstance(declared, str) else [])
             if k and k in df.columns]
    if not swept:
        swept = [str(c) for c in df.columns if "." in str(c)]
    units = dict(df.attrs.get("units", {}))
    long_names = dict(df.attrs.get("long_name", {}))

    coords: dict[str, Any] = {"case": ("case", np.array(ids, dtype=object),
                                       {"long_name": "case id (DIR/cases/<id>.h5)"})}
    data: dict[str, Any] = {}
    for col in df.columns:
        name = str(col)
        if name == "id":
            continue
        values = df[col].to_numpy()
        if values.dtype.kind == "O":
            values = values.astype(str).astype(object)
        attrs: dict[str, Any] = {}
        if name in swept:
            attrs["units"] = _param_units(name)
            attrs["long_name"] = f"swept parameter {name}"
            coords[name] = ("case", values, attrs)
            continue
        if name in units:
            attrs["units"] = units[name]
        if name in long_names:
            attrs["long_name"] = long_names[name]
        if name in _COORD_COLUMNS:
            coords[name] = ("case", values, attrs)
        else:
            data[name] = ("case", values, attrs)

    layout = "none"
    if histories and len(ids):
        per_case: list[dict[str, np.ndarray]] = []
        var_attrs: dict[str, dict[str, Any]] = {}
        for cid in ids:
            path = d / "cases" / f"{cid}.h5"
            try:
                values, attrs = _histories(str(path), variables)
            except OSError:
                values, attrs = {}, {}
            per_case.append(values)
            for k, v in attrs.items():
                var_attrs.setdefault(k, v)
        names = [n for n in var_attrs if n != "time"]
        times = [c.get("time", np.zeros(0)) for c in per_case]
        longest = max(times, key=len)
        shared = all(np.array_equal(t, longest[:len(t)]) for t in times)
        n = len(longest)
        rows = np.array([len(t) for t in times], dtype=np.int64)
        for name in names:
            table = np.full((len(ids), n), np.nan)
            for i, c in enumerate(per_case):
                v = c.get(name)
                if v is not None:
                    table[i, :len(v)] = v
            dims = ("case", "time") if shared else ("case", "step")
            data[name] = (dims, table, var_attrs.get(name, {}))
        data["n_rows"] = ("case", rows, {"long_name": "rows of the case's own histories",
                                         "units": "1"})
        if shared:
            layout = "shared"
            coords["time"] = ("time", longest, var_attrs.get("time", {"units": "s"}))
        else:
            layout = "per_case"
            table = np.full((len(ids), n), np.nan)
            for i, t in enumerate(times):
                table[i, :len(t)] = t
            data["time"] = (("case", "step"), table, var_attrs.get("time", {"units": "s"}))

    ds = xr.Dataset(data_vars=data, coords=coords)
    ds.attrs.update({k: v for k, v in df.attrs.items()
                     if isinstance(v, (str, int, float, np.integer, np.floating))})
    ds.attrs["time_layout"] = layout
    ds.attrs["directory"] = str(d)
    rename = _rename(list(ds.variables), underscore)
    return ds.rename(rename) if rename else ds
