"""Reading one case file (`cases/<id>.h5`, layout in docs/case-file.md).

The file is read with h5py in every mode, so the values are the same whether or not xarray is
installed; with xarray the histories come back as an ``xarray.Dataset`` on the coordinate
``time``, without it as a :class:`CaseData` (a ``dict`` of numpy arrays with the same names).
Both carry

- ``.attrs``: the root attributes (``status``, ``message``, ``steps``, ``config``, and the extras
  such as ``case_id``, ``case_hash``, ``linear.flutter_speed_p`` [m/s] ...), text decoded;
- ``.params``: the ``parameters`` group, a read-only mapping keyed by the dotted YAML keys
  (``params["section.sigma"]``); numbers are floats, text ``null`` is ``None``, ``true``/``false``
  are bools, other text stays text.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

import h5py
import numpy as np

from . import _h5

PathLike = Union[str, "os.PathLike[str]"]
# A case file path, or what load_case returned for one.
CaseLike = Union[PathLike, Any]

_XR_STATE: dict[str, Any] = {}


def _xarray() -> Any:
    """The xarray module (imported on first use, it is slow to import) or None; registers the
    ``Dataset.params`` accessor the first time."""
    if "module" not in _XR_STATE:
        try:
            import xarray
        except ImportError:
            xarray = None
        if xarray is not None:
            _register_accessor(xarray)
        _XR_STATE["module"] = xarray
    return _XR_STATE["module"]


class CaseFileError(ValueError):
    """The file is not a readable wakesweep case file."""


def _xarray_enabled(backend: str) -> bool:
    if backend == "numpy":
        return False
    if backend == "xarray":
        if _xarray() is None:
            raise ImportError("backend='xarray' requested but xarray is not importable")
        return True
    if backend != "auto":
        raise ValueError(f"backend must be 'auto', 'xarray' or 'numpy', not {backend!r}")
    if os.environ.get("WAKESWEEP_NO_XARRAY", "") not in ("", "0"):
        return False
    return _xarray() is not None


class Params(Mapping):
    """Read-only mapping of the case parameters (dotted YAML keys -> values)."""

    def __init__(self, values: dict[str, Any]) -> None:
        self._values = dict(values)

    def __getitem__(self, key: str) -> Any:
        return self._values[key]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        return f"Params({self._values!r})"

    def group(self, prefix: str) -> dict[str, Any]:
        """The parameters under ``prefix.`` with the prefix removed, e.g. group("flow")."""
        p = prefix.rstrip(".") + "."
        return {k[len(p):]: v for k, v in self._values.items() if k.startswith(p)}


class CaseData(dict):
    """Histories of one case without xarray: ``name -> numpy array`` (``time`` included).

    ``attrs`` are the root attributes, ``params`` the parameters, ``var_attrs[name]`` the
    ``units``/``long_name`` of each variable, ``path`` the file it came from.
    """

    def __init__(self, data: dict[str, np.ndarray], attrs: dict[str, Any], params: Params,
                 var_attrs: dict[str, dict[str, Any]], path: str) -> None:
        super().__init__(data)
        self.attrs = attrs
        self.params = params
        self.var_attrs = var_attrs
        self.path = path

    @property
    def sizes(self) -> dict[str, int]:
        return {"time": len(self["time"]) if "time" in self else 0}

    def __repr__(self) -> str:
        names = ", ".join(k for k in self if k != "time")
        return (f"<CaseData {self.path} status={self.attrs.get('status')!r} "
                f"time={self.sizes['time']} vars=[{names}]>")


def read_params(path: PathLike) -> Params:
    """The ``parameters`` group of a case file as a :class:`Params` mapping."""
    with _open(path) as f:
        return _params_of(f)


def _params_of(f) -> Params:
    if "parameters" not in f:
        return Params({})
    grp = f["parameters"]
    return Params({k: _h5.parameter_value(grp.attrs[k]) for k in grp.attrs.keys()})


def _open(path: PathLike) -> h5py.File:
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"no such case file: {path}")
    try:
        return h5py.File(path, "r")
    except OSError as err:
        raise CaseFileError(f"{path}: not a readable HDF5 file ({err})") from err


def _read_histories(f: h5py.File, path: PathLike) -> Any:
    """(columns, variable attributes) of the variables on dimension `time` of the root."""
    if "status" not in f.attrs:
        raise CaseFileError(f"{path}: no 'status' attribute; not a wakesweep case file")
    data, var_attrs = {}, {}
    for name, obj in _h5.members(f):
        if not isinstance(obj, h5py.Dataset) or obj.ndim != 1 or _h5.is_dimension_only(obj):
            continue
        dim = _h5.dimension_of(obj)
        if dim not in (None, "time"):
            continue
        data[name] = _h5.read_column(obj)
        var_attrs[name] = _h5.attrs_of(obj)
    if "time" not in data:
        raise CaseFileError(f"{path}: no 'time' variable")
    return data, var_attrs


def load_case(path: PathLike, backend: str = "auto") -> Any:
    """The time histories of one case file.

    Returns an ``xarray.Dataset`` (coordinate ``time`` [s]; variables ``Hx``, ``Hz`` [m],
    ``alpha`` [rad], ``Gamma_b`` [m2/s], ``Fn`` [N/m], ``M`` [N], ``n_vortices`` ... with their
    ``units``/``long_name``) when xarray is importable, else a :class:`CaseData` with the same
    names. ``backend``: ``"auto"`` (xarray if present, unless the environment variable
    ``WAKESWEEP_NO_XARRAY=1``), ``"xarray"`` or ``"numpy"``. On a Dataset the parameters are
    ``ds.params`` (an accessor this package registers) and the file is ``ds.encoding["source"]``.
    """
    path = Path(path)
    with _open(path) as f:
        data, var_attrs = _read_histories(f, path)
        attrs = _h5.attrs_of(f)
        params = _params_of(f)
    if not _xarray_enabled(backend):
        return CaseData(data, attrs, params, var_attrs, str(path))
    time = data.pop("time")
    ds = _xarray().Dataset(
        {name: ("time", values, var_attrs.get(name, {})) for name, values in data.items()},
        coords={"time": ("time", time, var_attrs.get("time", {}))},
        attrs=attrs,
    )
    ds.encoding["source"] = str(path)
    ds.encoding["wakesweep_parameters"] = params
    return ds


def _register_accessor(xarray: Any) -> None:
    import warnings

    class _ParamsAccessor(Params):
        """``ds.params``: the parameters of the case a Dataset was loaded from (kept in
        ``ds.encoding``, which xarray drops on most operations; then re-read from
        ``encoding["source"]`` when that is still there, else empty)."""

        def __init__(self, ds):
            params = ds.encoding.get("wakesweep_parameters")
            if params is None:
                source = ds.encoding.get("source")
                params = read_params(source) if source and Path(source).exists() else {}
            super().__init__(dict(params))

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a second registration only warns
        xarray.register_dataset_accessor("params")(_ParamsAccessor)


def case_path(case_or_path: CaseLike) -> str:
    """The file behind a loaded case (CaseData or Dataset) or a path itself."""
    if isinstance(case_or_path, (str, os.PathLike)):
        return str(case_or_path)
    path = getattr(case_or_path, "path", None)
    if path is None and hasattr(case_or_path, "encoding"):
        path = case_or_path.encoding.get("source")
    if path is None:
        raise ValueError("this case object does not know its file; pass the path instead")
    return str(path)


def case_params(case_or_path: CaseLike) -> Params:
    """The parameters of a loaded case or of a case file."""
    if isinstance(case_or_path, (str, os.PathLike)):
        return read_params(case_or_path)
    return Params(dict(case_or_path.params))


def column(case: Any, name: str) -> np.ndarray:
    """One history of a loaded case as a numpy array (works for Dataset and CaseData)."""
    return np.asarray(case[name])


def units(case: Any, name: str) -> str:
    """The ``units`` attribute of a history variable ('' when absent)."""
    if isinstance(case, CaseData):
        return str(case.var_attrs.get(name, {}).get("units", ""))
    return str(case[name].attrs.get("units", ""))


@dataclass
class WakeSnapshot:
    """One wake snapshot and the plate state at that time.

    ``x``, ``z`` [m] and ``gamma`` [m2/s, counter-clockwise positive] of every wake vortex;
    ``time`` [s]; ``index`` of the snapshot in the file; ``Hx``, ``Hz`` [m] and ``alpha`` [rad]
    the midchord and angle of the stored history row nearest ``time``; ``chord`` [m].
    Unpacks as ``x, z, gamma, time = snapshot``.
    """

    time: float
    x: np.ndarray
    z: np.ndarray
    gamma: np.ndarray
    index: int
    n_snapshots: int
    Hx: float = 0.0
    Hz: float = 0.0
    alpha: float = 0.0
    chord: float = 1.0
    path: str = ""
    times: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)

    def __iter__(self) -> Iterator[Any]:
        return iter((self.x, self.z, self.gamma, self.time))

    def __len__(self) -> int:
        return len(self.x)

    def plate(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """((x_LE, z_LE), (x_TE, z_TE)) [m]: edges H -/+ (l/2) e^{-i alpha} (paper Eqs. 11-14,
        alpha nose up positive, so the leading edge rises for alpha > 0)."""
        dx = 0.5 * self.chord * np.cos(self.alpha)
        dz = -0.5 * self.chord * np.sin(self.alpha)
        return (self.Hx - dx, self.Hz - dz), (self.Hx + dx, self.Hz + dz)


def wake_times(case_or_path: CaseLike) -> np.ndarray:
    """The times [s] of the stored wake snapshots."""
    with _open(case_path(case_or_path)) as f:
        if "wake" not in f or "time" not in f["wake"]:
            return np.zeros(0)
        return np.asarray(f["wake/time"][()], dtype=float)


def wake_snapshot(case_or_path: CaseLike, t: float | None = None) -> WakeSnapshot:
    """The wake snapshot whose time is nearest ``t`` [s] (the last one when ``t`` is None).

    Reads the CF contiguous ragged array of group ``wake``: snapshot ``j`` is the run
    ``[offset_j, offset_j + count_j)`` of ``x``, ``z``, ``gamma`` with
    ``offset = cumsum(count) - count``. On a tie the earlier snapshot wins.
    """
    path = case_path(case_or_path)
    with _open(path) as f:
        if "wake" not in f or "count" not in f["wake"]:
            raise LookupError(f"{path}: no wake snapshots (group 'wake' missing)")
        grp = f["wake"]
        times = np.asarray(grp["time"][()], dtype=float)
        count = np.asarray(grp["count"][()], dtype=np.int64)
        if len(count) == 0:
            raise LookupError(f"{path}: the wake group holds no snapshot")
        j = len(count) - 1 if t is None else int(np.argmin(np.abs(times - float(t))))
        offsets = np.concatenate([[0], np.cumsum(count)])
        run = slice(int(offsets[j]), int(offsets[j + 1]))
        x, z, gamma = (np.asarray(grp[v][run], dtype=float) for v in ("x", "z", "gamma"))
        params = _params_of(f)
        if isinstance(case_or_path, (str, os.PathLike)):
            hist = {k: np.asarray(f[k][()], dtype=float) for k in ("time", "Hx", "Hz", "alpha")
                    if k in f}
        else:
            hist = {k: column(case_or_path, k) for k in ("time", "Hx", "Hz", "alpha")}
    state = {"Hx": 0.0, "Hz": 0.0, "alpha": 0.0}
    if len(hist.get("time", ())) > 0:
        i = int(np.argmin(np.abs(hist["time"] - times[j])))
        state = {k: float(hist[k][i]) for k in state if k in hist}
    chord = params.get("section.chord")
    return WakeSnapshot(time=float(times[j]), x=x, z=z, gamma=gamma, index=j,
                        n_snapshots=len(count), chord=float(chord) if chord else 1.0,
                        path=path, times=times, **state)
