"""An XDMF sidecar for a case file, so that ParaView (or VisIt) opens its wake snapshots.

``write_xdmf("cases/<id>.h5")`` writes ``cases/<id>.xmf`` (XDMF 3), which reads the case file
itself (no data copied): a temporal collection with one grid per stored snapshot that has
vortices, each a set of points (``Polyvertex`` topology) at ``(x, z)`` (``XY`` geometry: the
flow plane is ParaView's x–y plane, ParaView's y is the case's z, up) carrying the point data
``gamma`` [m²/s, counter-clockwise positive], and the snapshot's ``time`` as the grid's time.
Each grid's vortices are the run ``[offset, offset + count)`` of ``wake/x``, ``wake/z``,
``wake/gamma`` (the CF contiguous ragged array, ``offset = cumsum(count) - count``), read through
XDMF hyperslabs; ``JOIN`` interleaves x and z into the points. The plate is a second grid per
time (a two-point ``Polyline`` from the histories, written inline).
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

from .case import CaseFileError


def _hdf_item(parent: ET.Element, h5_name: str, dataset: str, total: int, offset: int,
              count: int) -> ET.Element:
    slab = ET.SubElement(parent, "DataItem", ItemType="HyperSlab", Dimensions=str(count),
                         Type="HyperSlab")
    ET.SubElement(slab, "DataItem", Dimensions="3 1", Format="XML",
                  NumberType="Int").text = f"{offset} 1 {count}"
    ET.SubElement(slab, "DataItem", Dimensions=str(total), Format="HDF", NumberType="Float",
                  Precision="8").text = f"{h5_name}:{dataset}"
    return slab


def write_xdmf(case_path: str | os.PathLike[str],
               out: str | os.PathLike[str] | None = None) -> Path:
    """Write the XDMF sidecar of a case file (default ``CASE.xmf`` beside ``CASE.h5``); the
    data file is referred to by its path relative to the sidecar. Returns the sidecar's path.
    Raises :class:`CaseFileError` when the file has no wake group, ``LookupError`` when it has no
    snapshot with vortices."""
    case_path = Path(case_path)
    out = Path(out) if out is not None else case_path.with_suffix(".xmf")
    try:
        f = h5py.File(case_path, "r")
    except OSError as err:
        raise CaseFileError(f"{case_path}: not an HDF5 case file ({err})") from err
    with f:
        if "wake" not in f or "count" not in f["wake"]:
            raise CaseFileError(f"{case_path}: no group 'wake' (no wake snapshots)")
        times = np.asarray(f["wake/time"][()], dtype=float)
        count = np.asarray(f["wake/count"][()], dtype=np.int64)
        total = int(f["wake/x"].shape[0])
        hist = {k: np.asarray(f[k][()], dtype=float) for k in ("time", "Hx", "Hz", "alpha")
                if k in f}
        chord = float(f["parameters"].attrs.get("section.chord", 1.0)) if "parameters" in f \
            else 1.0
    offsets = np.cumsum(count) - count
    rel = os.path.relpath(case_path.resolve(), out.resolve().parent)

    root = ET.Element("Xdmf", Version="3.0")
    domain = ET.SubElement(root, "Domain")
    series = ET.SubElement(domain, "Grid", Name="wake", GridType="Collection",
                           CollectionType="Temporal")
    written = 0
    for j, (t, n, off) in enumerate(zip(times, count, offsets)):
        if n <= 0:
            continue  # ParaView cannot show an empty grid (the first snapshot may be one)
        step = ET.SubElement(series, "Grid", Name=f"t{j}", GridType="Collection",
                             CollectionType="Spatial")
        ET.SubElement(step, "Time", Value=repr(float(t)))
        wake = ET.SubElement(step, "Grid", Name="vortices", GridType="Uniform")
        ET.SubElement(wake, "Topology", TopologyType="Polyvertex", NumberOfElements=str(n),
                      NodesPerElement="1")
        geometry = ET.SubElement(wake, "Geometry", GeometryType="XY")
        join = ET.SubElement(geometry, "DataItem", ItemType="Function",
                             Function="JOIN($0, $1)", Dimensions=f"{n} 2")
        _hdf_item(join, rel, "/wake/x", total, int(off), int(n))
        _hdf_item(join, rel, "/wake/z", total, int(off), int(n))
        gamma = ET.SubElement(wake, "Attribute", Name="gamma", AttributeType="Scalar",
                              Center="Node")
        _hdf_item(gamma, rel, "/wake/gamma", total, int(off), int(n))
        if len(hist.get("time", ())):
            i = int(np.argmin(np.abs(hist["time"] - t)))
            hx, hz, a = (float(hist[k][i]) for k in ("Hx", "Hz", "alpha"))
            dx, dz = 0.5 * chord * np.cos(a), -0.5 * chord * np.sin(a)
            plate = ET.SubElement(step, "Grid", Name="plate", GridType="Uniform")
            ET.SubElement(plate, "Topology", TopologyType="Polyline", NumberOfElements="1",
                          NodesPerElement="2")
            pg = ET.SubElement(plate, "Geometry", GeometryType="XY")
            ET.SubElement(pg, "DataItem", Dimensions="2 2", Format="XML",
                          NumberType="Float", Precision="8").text = (
                f"{hx - dx!r} {hz - dz!r} {hx + dx!r} {hz + dz!r}")
        written += 1
    if written == 0:
        raise LookupError(f"{case_path}: no wake snapshot with vortices")
    ET.indent(root)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = '<?xml version="1.0" ?>\n<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>\n' + \
        ET.tostring(root, encoding="unicode") + "\n"
    part = out.with_name(out.name + ".part")
    part.write_text(text)
    part.replace(out)
    return out
