"""Small h5py helpers shared by the readers (text attributes, netCDF dimension datasets)."""

from __future__ import annotations

import numpy as np

# netCDF-4 writes a dimension without a coordinate variable as an empty dataset whose
# dimension-scale NAME starts with this text (netCDF-C nc4_create_dim_wo_var); such a
# dataset holds no data and is not a variable.
NC_DIM_ONLY = "This is a netCDF dimension but not a netCDF variable."

# Attributes that belong to the HDF5/netCDF plumbing, not to the data.
_PLUMBING_ATTRS = {"DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME", "_Netcdf4Dimid",
                   "_Netcdf4Coordinates", "_NCProperties", "_nc3_strict"}


def decode(value):
    """An attribute value as plain Python: text without trailing NULs, numbers as float/int."""
    if isinstance(value, bytes):
        return value.decode("utf-8", errors="replace").rstrip("\x00")
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "SO":
            return [decode(v) for v in value.tolist()]
        if value.size == 1:
            return value.reshape(()).item()
        return value
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, str):
        return value.rstrip("\x00")
    return value


def attrs_of(obj) -> dict:
    """The user attributes of an h5py object, decoded, in creation order."""
    out = {}
    for key in obj.attrs.keys():
        if key in _PLUMBING_ATTRS:
            continue
        try:
            out[key] = decode(obj.attrs[key])
        except (OSError, TypeError):  # an attribute type h5py cannot read: skip it
            continue
    return out


def is_dimension_only(dset) -> bool:
    """True for a netCDF dimension dataset that carries no variable (see NC_DIM_ONLY)."""
    name = dset.attrs.get("NAME")
    if name is None:
        return False
    return decode(name).startswith(NC_DIM_ONLY)


def dimension_of(dset) -> str | None:
    """Name of the (first) dimension scale attached to a 1-D dataset (a dimension scale itself,
    a netCDF coordinate variable such as ``branch``, lies on its own dimension), or None."""
    try:
        if decode(dset.attrs.get("CLASS", b"")) == "DIMENSION_SCALE":
            name = decode(dset.attrs.get("NAME", b""))
            if name.startswith(NC_DIM_ONLY) or not name:
                return dset.name.rsplit("/", 1)[-1]
            return name
        dims = dset.dims
        if len(dims) == 0 or len(dims[0]) == 0:
            return None
        scale = dims[0][0]
        name = decode(scale.attrs.get("NAME", b""))
        if name.startswith(NC_DIM_ONLY) or not name:
            return scale.name.rsplit("/", 1)[-1]
        return name
    except (OSError, RuntimeError, KeyError, ValueError):
        return None


def read_column(dset) -> np.ndarray:
    """A 1-D dataset as a numpy array; fixed- and variable-length strings become str objects."""
    data = dset[()]
    if isinstance(data, bytes):
        return np.array([decode(data)], dtype=object)
    data = np.asarray(data)
    if data.dtype.kind in "SO":
        return np.array([decode(v) if isinstance(v, (bytes, str)) else v for v in data.tolist()],
                        dtype=object)
    return data


def parameter_value(value):
    """A `parameters` attribute as Python: numbers stay float; text "null" -> None,
    "true"/"false" -> bool; any other text stays text (e.g. "aeroelastic", "[x, z, alpha]")."""
    value = decode(value)
    if isinstance(value, str):
        low = value.strip().lower()
        if low in ("null", "~", ""):
            return None
        if low == "true":
            return True
        if low == "false":
            return False
    return value


def members(grp) -> list:
    """(name, object) of a group's members in creation order when the group tracks it
    (netCDF-4 files do), else in name order."""
    names = []

    def collect(name, *_):
        names.append(name.decode() if isinstance(name, bytes) else name)

    try:
        import h5py

        grp.id.links.iterate(collect, idx_type=h5py.h5.INDEX_CRT_ORDER)
    except (RuntimeError, ValueError, KeyError, TypeError, AttributeError):
        names = list(grp.keys())
    return [(n, grp[n]) for n in names]
