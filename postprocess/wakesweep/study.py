"""Reading a study directory written by ``wakesweep run STUDY.yaml -o DIR``.

Layout (issue 4/5 and docs/study-file.md): ``DIR/study.resolved.yaml`` (the resolved study),
``DIR/cases/<id>.h5`` (one case file each, docs/case-file.md), the index ``DIR/study.h5`` (one
row per case on dimension ``case``; optional group ``flutter`` with one row per boundary point
on dimension ``point``) and the same index as ``DIR/summary.csv``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Union

import h5py
import numpy as np
import pandas as pd

from . import _h5


PathLike = Union[str, "os.PathLike[str]"]


class StudyError(LookupError):
    """The directory holds no study index that can be read."""


def _study_dir(path: PathLike) -> Path:
    path = Path(path)
    if path.is_file() and path.suffix in (".h5", ".nc", ".csv"):
        return path.parent
    return path


def _column_meta(obj, name, units, long_names):
    """Record a dataset's units and long_name attributes (where it has them) under `name`."""
    attrs = _h5.attrs_of(obj)
    if "units" in attrs:
        units[name] = str(attrs["units"])
    if "long_name" in attrs:
        long_names[name] = str(attrs["long_name"])


def _group_frame(grp, dim: str) -> pd.DataFrame:
    """The 1-D variables of an h5py group that lie on dimension ``dim``, as columns in
    creation order (variables of another dimension and netCDF dimension datasets skipped)."""
    columns, units, long_names, length = {}, {}, {}, None
    for name, obj in _h5.members(grp):
        if not isinstance(obj, h5py.Dataset) or obj.ndim != 1 or _h5.is_dimension_only(obj):
            continue
        d = _h5.dimension_of(obj)
        if d is not None and d != dim:
            continue
        values = _h5.read_column(obj)
        if length is None:
            length = len(values)
        elif len(values) != length:
            continue  # not on this dimension after all
        columns[name] = values
        _column_meta(obj, name, units, long_names)
    df = pd.DataFrame(columns)
    df.attrs.update(_h5.attrs_of(grp))
    df.attrs["units"] = units
    df.attrs["long_name"] = long_names
    return df


def _frame_from_cases(directory: Path) -> pd.DataFrame:
    """An index rebuilt from DIR/cases/*.h5 when neither study.h5 nor summary.csv exists:
    id (file stem), status, message, steps, the `linear.*` attributes, the `metrics.<name>`
    attributes (as columns `<name>`) and every case parameter."""
    from .case import read_params

    rows = []
    for path in sorted((directory / "cases").glob("*.h5")):
        try:
            with h5py.File(path, "r") as f:
                attrs = _h5.attrs_of(f)
            params = dict(read_params(path))
        except OSError:
            continue
        row = {"id": path.stem, "status": attrs.get("status", ""),
               "message": attrs.get("message", ""), "steps": attrs.get("steps", 0)}
        row.update({k: v for k, v in attrs.items() if k.startswith("linear.")})
        # per-case metrics, named as in the index (root attributes `metrics.<name>`)
        row.update({k[len("metrics."):]: v for k, v in attrs.items()
                    if k.startswith("metrics.")})
        row.update(params)
        rows.append(row)
    if not rows:
        raise StudyError(f"{directory}: no study.h5, summary.csv or cases/*.h5")
    df = pd.DataFrame(rows)
    df.insert(0, "index", np.arange(len(df)))
    df.attrs["source"] = "cases"
    return df


def _underscored(df: pd.DataFrame) -> pd.DataFrame:
    """Dots of column names (and of the keys of attrs units/long_name) made underscores."""
    out = df.rename(columns=lambda c: str(c).replace(".", "_"))
    out.attrs = dict(df.attrs)
    for key in ("units", "long_name"):
        if isinstance(out.attrs.get(key), dict):
            out.attrs[key] = {k.replace(".", "_"): v for k, v in out.attrs[key].items()}
    return out


def load_study(directory: PathLike, underscore: bool = False) -> pd.DataFrame:
    """The study index as a DataFrame, one row per case (dimension ``case`` of DIR/study.h5).

    Falls back to DIR/summary.csv, then to an index rebuilt from DIR/cases/*.h5. Text columns
    are Python str; ``df.attrs`` holds the index's root attributes, ``units`` and
    ``long_name`` (column -> text, from the variables' attributes) and ``source`` (the file
    read). ``directory`` may also be the study.h5 or summary.csv itself.

    ``underscore=True`` renames the dotted parameter columns (``flow.u_inf`` -> ``flow_u_inf``)
    for ``DataFrame.query`` and attribute access (otherwise quote them:
    ``df.query("`flow.u_inf` > 10")``).
    """
    df = _load_study(directory)
    return _underscored(df) if underscore else df


def _load_study(directory: PathLike) -> pd.DataFrame:
    """The index of DIR, as read (see load_study)."""
    given = Path(directory)
    d = _study_dir(given)
    index = d / "study.h5"
    if given.suffix == ".csv":
        index = d / "__none__"
    if index.exists():
        try:
            with h5py.File(index, "r") as f:
                df = _group_frame(f, "case")
            df.attrs["source"] = str(index)
            df.attrs["directory"] = str(d)
            return df
        except OSError:
            pass  # a damaged index: the CSV below or the case files tell the same
    csv = d / "summary.csv"
    if csv.exists():
        df = pd.read_csv(csv)
        df.attrs["source"] = str(csv)
        df.attrs["directory"] = str(d)
        return df
    if not d.is_dir():
        raise FileNotFoundError(f"no such study directory: {d}")
    df = _frame_from_cases(d)
    df.attrs["directory"] = str(d)
    return df


def load_flutter(directory: PathLike) -> pd.DataFrame | None:
    """The flutter boundary of a study (group ``flutter`` of DIR/study.h5, one row per point
    on dimension ``point``): the other swept parameters, ``flutter_speed`` [m/s] and
    ``flutter_frequency_hz`` [Hz] from the nonlinear runs with their bracket uncertainty,
    ``linear_flutter_speed_pk``, ``linear_flutter_frequency_hz_pk`` (p-k) and ``ratio``.
    None when the study has no flutter block."""
    index = _study_dir(directory) / "study.h5"
    if not index.exists():
        return None
    with h5py.File(index, "r") as f:
        if "flutter" not in f:
            return None
        df = _group_frame(f["flutter"], "point")
    df.attrs["source"] = f"{index}:/flutter"
    return df


def load_bifurcation(directory: PathLike) -> pd.DataFrame | None:
    """The bifurcation map of a study (group ``bifurcation`` of DIR/study.h5, dimensions
    ``point``, ``branch``, ``step``) as a long table, one row per point, branch and step
    (point-major): ``point``, the point's swept parameters and linear speeds
    (``linear_flutter_speed_p`` ...), ``branch`` (``up`` or ``down``), ``step``, then
    ``parameter`` (the value of the continuation parameter, named in ``df.attrs["parameter"]``),
    ``status``, ``case_id``, ``alpha_amplitude_deg``, ``alpha_mean_deg``, ``Hz_amplitude``,
    ``Hz_mean``, ``frequency_hz``, ... and the describing function's
    ``linear_lco_amplitude_deg``, ``linear_lco_frequency_hz`` (docs/study-file.md,
    "Bifurcation maps"). None when the study has no bifurcation block."""
    index = _study_dir(directory) / "study.h5"
    if not index.exists():
        return None
    with h5py.File(index, "r") as f:
        if "bifurcation" not in f:
            return None
        grp = f["bifurcation"]
        points = _group_frame(grp, "point")
        directions = [str(v) for v in _h5.read_column(grp["branch_direction"])]
        columns, units, long_names = {}, dict(points.attrs.get("units", {})), {}
        shape = None
        for name, obj in _h5.members(grp):
            if not isinstance(obj, h5py.Dataset) or obj.ndim != 3:
                continue
            data = np.asarray(obj[()])
            shape = data.shape
            flat = data.reshape(-1)
            if flat.dtype.kind in "SO":
                flat = np.array([_h5.decode(v) for v in flat.tolist()], dtype=object)
            columns[name] = flat
            _column_meta(obj, name, units, long_names)
        attrs = _h5.attrs_of(grp)
    n_p, n_b, n_s = shape if shape is not None else (len(points), len(directions), 0)
    rows = pd.DataFrame({
        "branch": np.tile(np.repeat(np.array(directions, dtype=object), n_s), n_p),
        "step": np.tile(np.arange(n_s), n_p * n_b),
    })
    per_point = points.loc[np.repeat(np.arange(n_p), n_b * n_s)].reset_index(drop=True)
    df = pd.concat([per_point, rows, pd.DataFrame(columns)], axis=1)
    df.attrs.update(attrs)
    df.attrs["units"] = units
    df.attrs["long_name"] = long_names
    df.attrs["source"] = f"{index}:/bifurcation"
    return df


def case_files(directory: PathLike, df: pd.DataFrame | None = None) -> list[str]:
    """Paths of the case files of a study, in index order (DIR/cases/<id>.h5; rows whose file
    is missing are left out)."""
    d = _study_dir(directory)
    if df is None:
        df = load_study(d)
    id_col = next((c for c in ("id", "case_id") if c in df.columns), None)
    if id_col is None:
        return sorted(str(p) for p in (d / "cases").glob("*.h5"))
    paths = [d / "cases" / f"{cid}.h5" for cid in df[id_col].astype(str)]
    return [str(p) for p in paths if p.exists()]
