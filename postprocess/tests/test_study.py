"""load_study / load_flutter: on index files written here (h5py and, when present, xarray's
netCDF-4 writer), on the CSV fallback, on a directory of case files, and on a real study that
`wakesweep run` writes (skipped until the study engine is built)."""

import re
import subprocess

import h5py
import numpy as np
import pandas as pd
import pytest
from conftest import require_cli

import wakesweep as ws

NC_DIM = b"This is a netCDF dimension but not a netCDF variable.         3"


def _write_index(path, with_flutter=True):
    """A study index in the netCDF-4 layout by hand: dimension `case` without a variable,
    columns attached to it, text as variable-length strings; group `flutter` on `point`."""
    with h5py.File(path, "w", track_order=True) as f:
        dim = f.create_dataset("case", shape=(3,), dtype="f4")
        dim.make_scale(NC_DIM)
        cols = {"index": np.arange(3), "id": np.array(["c0", "c1", "c2"], dtype=object),
                "status": np.array(["completed", "diverged", "failed"], dtype=object),
                "flow.u_inf": np.array([10.0, 20.0, 30.0]),
                "peak_Hz": np.array([0.01, 0.02, np.nan])}
        for name, values in cols.items():
            dtype = h5py.string_dtype() if values.dtype == object else values.dtype
            d = f.create_dataset(name, data=values, dtype=dtype)
            d.dims[0].attach_scale(dim)
        f.attrs["study_name"] = np.bytes_("unit")
        if with_flutter:
            g = f.create_group("flutter", track_order=True)
            pdim = g.create_dataset("point", shape=(2,), dtype="f4")
            pdim.make_scale(b"This is a netCDF dimension but not a netCDF variable.         2")
            for name, values in {"section.mu": [0.05, 0.1], "flutter_speed": [25.0, 22.0],
                                 "linear_flutter_speed_pk": [24.8, 21.9]}.items():
                d = g.create_dataset(name, data=np.array(values))
                d.dims[0].attach_scale(pdim)


def test_load_study_from_index(tmp_path):
    _write_index(tmp_path / "study.h5")
    df = ws.load_study(tmp_path)
    assert list(df.columns) == ["index", "id", "status", "flow.u_inf", "peak_Hz"]  # order kept
    assert list(df["id"]) == ["c0", "c1", "c2"]
    assert list(df["status"]) == ["completed", "diverged", "failed"]
    assert df["flow.u_inf"].tolist() == [10.0, 20.0, 30.0]
    assert np.isnan(df["peak_Hz"].iloc[2])
    assert df.attrs["study_name"] == "unit"
    assert df.attrs["source"].endswith("study.h5")
    # the index file itself works too
    assert ws.load_study(tmp_path / "study.h5").equals(df)
    fl = ws.load_flutter(tmp_path)
    assert list(fl.columns) == ["section.mu", "flutter_speed", "linear_flutter_speed_pk"]
    assert fl["flutter_speed"].tolist() == [25.0, 22.0]


def test_no_flutter_group(tmp_path):
    _write_index(tmp_path / "study.h5", with_flutter=False)
    assert ws.load_flutter(tmp_path) is None
    assert ws.load_flutter(tmp_path / "nowhere") is None


def test_csv_fallback(tmp_path):
    pd.DataFrame({"index": [0, 1], "id": ["a", "b"], "status": ["completed"] * 2,
                  "flow.u_inf": [5.0, 6.0]}).to_csv(tmp_path / "summary.csv", index=False)
    df = ws.load_study(tmp_path)
    assert df["flow.u_inf"].tolist() == [5.0, 6.0]
    assert df.attrs["source"].endswith("summary.csv")
    with pytest.raises(FileNotFoundError):
        ws.load_study(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ws.StudyError):
        ws.load_study(tmp_path / "empty")


def test_netcdf4_written_by_xarray(tmp_path):
    xr = pytest.importorskip("xarray", reason="xarray not installed (optional check)")
    pytest.importorskip("netCDF4", reason="netCDF4 not installed (optional check)")
    path = tmp_path / "study.h5"
    table = xr.Dataset({"id": ("case", ["c0", "c1"]), "status": ("case", ["completed"] * 2),
                        "flow.u_inf": ("case", [10.0, 12.5]), "max_Hz": ("case", [0.1, 0.2])})
    table.to_netcdf(path, engine="netcdf4")
    xr.Dataset({"flutter_speed": ("point", [21.0]), "linear_flutter_speed_pk": ("point", [20.9]),
                "ratio": ("point", [21.0 / 20.9])}).to_netcdf(path, mode="a", group="flutter",
                                                            engine="netcdf4")
    df = ws.load_study(tmp_path)
    assert set(df.columns) == {"id", "status", "flow.u_inf", "max_Hz"}
    assert df["id"].tolist() == ["c0", "c1"] and df["max_Hz"].tolist() == [0.1, 0.2]
    fl = ws.load_flutter(tmp_path)
    assert fl["ratio"].iloc[0] == pytest.approx(21.0 / 20.9)


def test_index_rebuilt_from_case_files(aeroelastic_cases):
    root, paths = aeroelastic_cases
    df = ws.load_study(root)
    assert df.attrs["source"] == "cases"
    assert df["id"].tolist() == [p.stem for p in paths]
    assert (df["status"] == "completed").all()
    assert df["flow.u_inf"].tolist() == [10.0, 15.0, 10.0, 15.0, 10.0]
    assert ws.case_files(root, df) == [str(p) for p in paths]


def _has_run_command(cli) -> bool:
    """True when the tool lists a `run` subcommand in its help."""
    proc = subprocess.run([str(cli), "--help"], capture_output=True, text=True, timeout=30)
    return re.search(r"^\s+run\s", proc.stdout, re.MULTILINE) is not None


STUDY = """\
study: {name: pytest_study, seed: 1}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 2.0e-3, t_end: 0.2}
  motion:
    type: aeroelastic
    initial: {alpha_deg: 5.0}
  output: {history_every: 1, wake_every: 50}
sweep:
  grid:
    flow.u_inf: [10.0, 15.0]
"""


def test_real_study_directory(tmp_path):
    cli = require_cli()
    if not _has_run_command(cli):
        pytest.skip("study engine not built yet")
    (tmp_path / "study.yaml").write_text(STUDY)
    out = tmp_path / "out"
    proc = subprocess.run([str(cli), "run", str(tmp_path / "study.yaml"), "-o", str(out),
                           "-j", "2"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    df = ws.load_study(out)
    assert len(df) == 2
    assert df.attrs["source"].endswith("study.h5")
    assert df.attrs["swept_keys"] == "flow.u_inf"
    assert (df["status"] == "completed").all()
    assert sorted(df["flow.u_inf"].tolist()) == [10.0, 15.0]
    assert df.attrs["units"]["Hz_final"] == "m" and df.attrs["units"]["alpha_final"] == "rad"
    files = ws.case_files(out, df)
    assert len(files) == 2
    # each row describes its own case file: parameters, final values, linear theory
    for (_, row), path in zip(df.iterrows(), files):
        case = ws.load_case(path, backend="numpy")
        assert case.params["flow.u_inf"] == row["flow.u_inf"]
        assert case.attrs["steps"] == row["steps"] == 100
        assert row["Hz_final"] == pytest.approx(case["Hz"][-1], rel=1e-12)
        assert row["alpha_final"] == pytest.approx(case["alpha"][-1], rel=1e-12)
        if "linear.flutter_speed_p" in case.attrs:
            assert row["linear_flutter_speed_p"] == pytest.approx(
                case.attrs["linear.flutter_speed_p"])
    # the CSV holds the same table
    csv = pd.read_csv(out / "summary.csv")
    assert csv["id"].tolist() == df["id"].tolist()
    np.testing.assert_allclose(csv["Hz_final"], df["Hz_final"], rtol=1e-12)
    # and the report draws it: histories, a wake, the metrics against u_inf
    figs = ws.write_report(out, log=lambda *_: None)
    names = sorted(p.name for p in figs)
    assert "scatter_flow.u_inf.png" in names
    assert any(n.startswith("histories_") for n in names)
    assert any(n.startswith("wake_") for n in names)


def test_swept_columns_of_a_list_sweep():
    from wakesweep.report import swept_columns

    df = pd.DataFrame({"flow.u_inf": [10.0, 20.0, 30.0, 10.0, 10.0],
                       "motion.initial.Hx_dot": [0.0, 0.0, 0.0, 0.0, 2.0],  # one list entry
                       "section.mu": [0.05, 0.1, 0.05, 0.1, 0.05],           # 3 vs 2: no axis
                       "motion.free": ["[x, z]"] * 5, "Hz_steady": [1.0, 2, 3, 4, 5]})
    assert swept_columns(df) == ["flow.u_inf"]
    grid = pd.DataFrame({"section.mu": [0.05, 0.05, 0.1, 0.1], "flow.u_inf": [1.0, 2, 1, 2]})
    grid.attrs["swept_keys"] = "section.mu,flow.u_inf"
    assert swept_columns(grid) == ["section.mu", "flow.u_inf"]




def test_flutter_study_from_the_cpp_tool(ws_cli, tmp_path):
    """A flutter search run by `wakesweep run` (flat wake, about a second): load_flutter reads
    its group on dimension `point`, the evaluations are the index's rows, the map is drawn."""
    import subprocess

    from conftest import REPO, assert_png

    study = REPO / "tests" / "engine" / "data" / "flutter_flat.yaml"
    out = tmp_path / "out"
    proc = subprocess.run([str(ws_cli), "run", str(study), "-o", str(out),
                           "-j", "2"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    fl = ws.load_flutter(out)
    assert list(fl["section.mu"]) == [0.05, 0.04]
    assert list(fl["status"]) == ["found", "found"]
    assert list(fl["kind"]) == ["flutter", "flutter"]
    assert fl.attrs["units"]["flutter_speed"] == "m/s"
    ratio = fl["flutter_speed"] / fl["linear_flutter_speed_pk"]
    assert ((ratio - 1.0).abs() < 0.05).all()
    assert (fl["flutter_speed_low"] <= fl["flutter_speed"]).all()
    assert (fl["flutter_speed"] <= fl["flutter_speed_high"]).all()
    from wakesweep.plots import flutter_parameter_columns
    assert flutter_parameter_columns(fl) == ["section.mu"]
    df = ws.load_study(out)
    assert len(df) == int(fl["n_evaluations"].sum())
    assert "flow.u_inf" in df.columns and "response_decay_rate" in df.columns
    fig_path = tmp_path / "map.png"
    ws.plot_flutter_map(out, out=fig_path)
    assert_png(fig_path)
