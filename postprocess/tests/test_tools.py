"""The study as one xarray.Dataset, the wake animation, the ParaView (XDMF) sidecars, the HTML
report, the typing of the public API, and the ways to start the package (root shim, console
script). Inputs come from the C++ tool (a real `wakesweep run`)."""

from __future__ import annotations

import inspect
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path

import h5py
import numpy as np
import pytest
from conftest import POSTPROCESS, REPO, require_cli

import wakesweep as ws

# Four aeroelastic cases of the paper's section; u = 40 m/s is beyond its divergence speed
# (24.8 m/s) and stops early at the 8 deg bound, so the histories have different lengths.
STUDY = """\
study: {name: tools_study, seed: 3}
base:
  solver: {dt: 4.0e-3, t_end: 0.2, divergence: {max_alpha_deg: 8.0}}
  motion: {type: aeroelastic, initial: {alpha_deg: 5.0}}
  output: {history_every: 1, wake_every: 10}
sweep:
  grid:
    flow.u_inf: [10.0, 40.0]
    section.mu: [0.05, 0.1]
"""


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory) -> Path:
    cli = require_cli()
    root = tmp_path_factory.mktemp("tools")
    (root / "study.yaml").write_text(STUDY)
    out = root / "out"
    proc = subprocess.run([str(cli), "run", str(root / "study.yaml"), "-o", str(out), "-j", "2"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out


def test_open_study_one_dataset(study_dir):
    xr = pytest.importorskip("xarray")
    ds = ws.open_study(study_dir)
    assert isinstance(ds, xr.Dataset)
    df = ws.load_study(study_dir)
    assert ds.sizes["case"] == 4
    assert list(ds["case"].values) == df["id"].tolist()
    # every swept parameter is a coordinate on `case`, with units
    for key, unit in (("flow.u_inf", "m/s"), ("section.mu", "1")):
        assert key in ds.coords and ds[key].dims == ("case",)
        assert ds[key].attrs["units"] == unit
        np.testing.assert_array_equal(ds[key].values, df[key].to_numpy())
    assert ds["Hz_final"].attrs["units"] == "m"
    # the cases share one time axis; the diverged ones are padded with NaN after their end
    assert ds.attrs["time_layout"] == "shared"
    assert ds["Hz"].dims == ("case", "time") and ds["time"].attrs["units"] == "s"
    fast = ds.sel(case=ds["flow.u_inf"] == 40.0)
    assert (fast["status"] == "diverged").all()
    for cid in ds["case"].values:
        case = ws.load_case(study_dir / "cases" / f"{cid}.h5", backend="numpy")
        n = len(case["time"])
        row = ds.sel(case=cid)
        assert int(row["n_rows"]) == n
        np.testing.assert_array_equal(row["Hz"].values[:n], case["Hz"])
        assert np.isnan(row["Hz"].values[n:]).all()
        assert float(row["Hz_final"]) == pytest.approx(case["Hz"][-1], rel=1e-12)
    assert int(ds["n_rows"].min()) < ds.sizes["time"]  # some case did stop early
    # underscore aliases for attribute access and DataFrame.query
    du = ws.open_study(study_dir, histories=False, underscore=True)
    assert "time" not in du.dims
    np.testing.assert_array_equal(du.flow_u_inf.values, ds["flow.u_inf"].values)
    assert len(du.to_dataframe().query("flow_u_inf > 20")) == 2
    df_u = ws.load_study(study_dir, underscore=True)
    assert len(df_u.query("flow_u_inf > 20")) == 2 and df_u.attrs["swept_keys"]
    assert len(df.query("`flow.u_inf` > 20")) == 2  # or backticks, as documented


def test_open_study_without_a_shared_time_axis(study_dir, tmp_path):
    pytest.importorskip("xarray")
    # a copy of the study with one case file rewritten at another step: no common time axis
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(study_dir, copy)
    victim = sorted((copy / "cases").glob("*.h5"))[0]
    with h5py.File(victim, "a") as f:
        t = f["time"][...]
        f["time"][...] = t * 1.5
    ds = ws.open_study(copy)
    assert ds.attrs["time_layout"] == "per_case"
    assert ds["Hz"].dims == ("case", "step") and ds["time"].dims == ("case", "step")
    row = ds.sel(case=victim.stem)
    n = int(row["n_rows"])
    np.testing.assert_allclose(row["time"].values[:n], t * 1.5)


def test_animation_gif(study_dir, tmp_path):
    from PIL import Image

    case = sorted((study_dir / "cases").glob("*.h5"))[0]
    out = tmp_path / "wake.gif"
    from wakesweep import cli

    assert cli.main(["animate", str(case), "-o", str(out), "--fps", "5"]) == 0
    with Image.open(out) as im:
        assert im.format == "GIF"
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB"), dtype=float))
    n_snapshots = len(ws.wake_times(case))
    assert len(frames) == n_snapshots
    assert all(f.shape == frames[0].shape for f in frames)  # fixed size
    # frames differ (the wake grows, the time stamp changes)
    assert np.abs(frames[-1] - frames[1]).mean() > 0.1
    # an .mp4 needs ffmpeg; without it the command says so (exit 1), with it it works
    mp4 = tmp_path / "wake.mp4"
    code = cli.main(["animate", str(case), "-o", str(mp4), "--max-frames", "5"])
    import shutil

    if shutil.which("ffmpeg") is None:
        assert code == 1 and not mp4.exists()
    else:
        assert code == 0 and mp4.stat().st_size > 1000
    assert cli.main(["animate", str(case), "-o", str(tmp_path / "wake.avi")]) == 1


def _resolve(item: ET.Element, base: Path) -> np.ndarray:
    """A small XDMF interpreter for the items write_xdmf uses: HDF, XML, HyperSlab, JOIN."""
    kind = item.get("ItemType", "Uniform")
    if kind == "HyperSlab":
        sel, src = list(item)
        start, stride, count = (int(v) for v in sel.text.split())
        data = _resolve(src, base)
        assert len(data) == int(src.get("Dimensions"))
        return data[start:start + stride * count:stride]
    if kind == "Function":
        assert item.get("Function") == "JOIN($0, $1)"
        parts = [_resolve(c, base) for c in item]
        out = np.column_stack(parts)
        assert out.shape == tuple(int(d) for d in item.get("Dimensions").split())
        return out
    if item.get("Format") == "HDF":
        file, dataset = item.text.strip().split(":")
        with h5py.File(base / file, "r") as f:
            return np.asarray(f[dataset][()])
    assert item.get("Format") == "XML"
    return np.array(item.text.split(), dtype=float)


def test_xdmf_sidecar(study_dir, tmp_path):
    from wakesweep import cli

    case = sorted((study_dir / "cases").glob("*.h5"))[0]
    assert cli.main(["xdmf", str(case), "-o", str(tmp_path / "pv")]) == 0
    xmf = tmp_path / "pv" / (case.stem + ".xmf")
    root = ET.parse(xmf).getroot()
    assert root.tag == "Xdmf" and root.get("Version") == "3.0"
    (domain,) = list(root)
    (series,) = list(domain)
    assert series.get("CollectionType") == "Temporal"
    times = ws.wake_times(case)
    steps = list(series)
    with h5py.File(case, "r") as f:
        count = f["wake/count"][()]
    assert len(steps) == int((count > 0).sum())  # empty snapshots left out
    for step in steps:
        assert step.get("CollectionType") == "Spatial"
        t = float(step.find("Time").get("Value"))
        snap = ws.wake_snapshot(case, t)
        assert snap.time == t and t in times
        wake = step.find("Grid[@Name='vortices']")
        topo = wake.find("Topology")
        assert topo.get("TopologyType") == "Polyvertex"
        assert int(topo.get("NumberOfElements")) == len(snap.x)
        geom = wake.find("Geometry")
        assert geom.get("GeometryType") == "XY"
        xy = _resolve(geom.find("DataItem"), xmf.parent)
        np.testing.assert_array_equal(xy[:, 0], snap.x)
        np.testing.assert_array_equal(xy[:, 1], snap.z)
        attr = wake.find("Attribute")
        assert attr.get("Name") == "gamma" and attr.get("Center") == "Node"
        np.testing.assert_array_equal(_resolve(attr.find("DataItem"), xmf.parent), snap.gamma)
        plate = _resolve(step.find("Grid[@Name='plate']/Geometry/DataItem"), xmf.parent)
        (xl, zl), (xt, zt) = snap.plate()
        np.testing.assert_allclose(plate, [xl, zl, xt, zt], rtol=1e-12, atol=1e-15)
    # default: beside the case file
    assert ws.write_xdmf(case) == case.with_suffix(".xmf")
    case.with_suffix(".xmf").unlink()


class _Page(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.images: list[str] = []
        self.links: list[str] = []
        self.tables: list[list[list[str]]] = []
        self.headings: list[str] = []
        self._cell: list[str] | None = None
        self._tag: str | None = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.images.append(a["src"])
        elif tag == "a":
            self.links.append(a["href"])
        elif tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag in ("h1", "h2"):
            self._tag = tag
            self.headings.append("")

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell).strip())
            self._cell = None
        elif tag in ("h1", "h2"):
            self._tag = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        if self._tag is not None:
            self.headings[-1] += data


def test_html_report(study_dir, tmp_path):
    import shutil

    out = tmp_path / "study"
    shutil.copytree(study_dir, out)
    written = ws.write_report(out, log=lambda *_: None)
    figdir = out / "figures"
    page = _Page()
    page.feed((figdir / "index.html").read_text(encoding="utf-8"))
    assert page.headings[0] == "wakesweep study tools_study"
    assert {"Statuses", "Figures", "Summary", "ParaView"} <= set(page.headings)
    # every figure is shown, by a relative link that resolves
    assert sorted(page.images) == sorted(p.name for p in written)
    assert any(n.endswith(".gif") for n in page.images)
    for link in page.images + page.links:
        assert not os.path.isabs(link) and (figdir / link).exists(), link
    # the statuses, and the summary table with a row per case of the index
    statuses = {r[0]: int(r[1]) for r in page.tables[0][1:]}
    df = ws.load_study(out)
    assert statuses == {**df["status"].value_counts().to_dict(), "total": 4}
    summary = page.tables[-1]
    assert len(summary) == 1 + len(df)
    assert summary[0][:3] == ["index", "id", "status"]
    assert [r[1] for r in summary[1:]] == df["id"].tolist()
    # a sidecar per case file with snapshots
    assert len([link for link in page.links if link.endswith(".xmf")]) == 4


def test_html_report_has_the_flutter_table(aeroelastic_cases, tmp_path):
    from conftest import write_index

    root, paths = aeroelastic_cases
    study = tmp_path / "study"
    (study / "cases").mkdir(parents=True)
    for p in paths[2:4]:
        (study / "cases" / p.name).write_bytes(p.read_bytes())
    write_index(study / "study.h5",
                {"index": [0, 1], "id": ["c0002", "c0003"], "status": ["completed"] * 2,
                 "flow.u_inf": [10.0, 15.0], "Hz_steady": [0.0167, 0.045]},
                units={"flow.u_inf": "m/s", "Hz_steady": "m"},
                flutter={"section.mu": [0.05, 0.1], "flutter_speed": [25.0, 22.0],
                         "linear_flutter_speed_pk": [24.8, 21.9], "ratio": [1.008, 1.005]},
                flutter_units={"flutter_speed": "m/s"})
    ws.write_report(study, log=lambda *_: None, animation=False, xdmf=False)
    page = _Page()
    page.feed((study / "figures" / "index.html").read_text(encoding="utf-8"))
    assert "Flutter boundary" in page.headings and "flutter_map.png" in page.images
    flutter = page.tables[1]
    assert flutter[0][1] == "flutter_speed[m/s]"
    assert [r[1] for r in flutter[1:]] == ["25", "22"]


def test_public_api_is_fully_annotated():
    assert (POSTPROCESS / "wakesweep" / "py.typed").exists()
    missing = []
    for name in ws.__all__:
        obj = getattr(ws, name)
        funcs = [obj] if inspect.isfunction(obj) else [
            m for m in vars(obj).values() if inspect.isfunction(m)
            and not m.__name__.startswith("_")] if inspect.isclass(obj) else []
        for fn in funcs:
            sig = inspect.signature(fn)
            for p in sig.parameters.values():
                if p.name not in ("self", "cls") and p.annotation is inspect.Parameter.empty:
                    missing.append(f"{name}.{fn.__name__}({p.name})")
            if sig.return_annotation is inspect.Signature.empty:
                missing.append(f"{name}.{fn.__name__} -> ?")
    assert not missing, missing


def test_started_from_the_repository_root_and_as_console_script():
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run([sys.executable, "-m", "wakesweep", "--help"], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "animate" in proc.stdout and "xdmf" in proc.stdout
    import tomllib

    project = tomllib.loads((POSTPROCESS / "pyproject.toml").read_text())
    assert project["project"]["scripts"] == {"wakesweep-py": "wakesweep.cli:console_main"}
    from wakesweep import cli

    assert callable(cli.console_main)
