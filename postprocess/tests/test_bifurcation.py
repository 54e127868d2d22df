"""The bifurcation map of a real study (tests/engine/data/bifurcation_flat.yaml, about 2 s): group
`bifurcation` of study.h5 opened by xarray (netCDF-4 dimensions point, branch, step), equal to
bifurcation.csv and to load_bifurcation; plot_bifurcation and the report draw it."""
import importlib.util
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import wakesweep as ws
from conftest import REPO, require_cli


@pytest.fixture(scope="module")
def bifurcation_study(tmp_path_factory) -> Path:
    cli = require_cli()
    out = tmp_path_factory.mktemp("bifurcation") / "out"
    study = REPO / "tests" / "engine" / "data" / "bifurcation_flat.yaml"
    proc = subprocess.run([str(cli), "run", str(study), "-o", str(out), "-j", "2"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return out


def test_xarray_opens_the_group(bifurcation_study):
    xr = pytest.importorskip("xarray")
    engines = [e for e in ("netcdf4", "h5netcdf") if importlib.util.find_spec(
        "netCDF4" if e == "netcdf4" else "h5netcdf")]
    if not engines:
        pytest.skip("neither netCDF4 nor h5netcdf is installed")
    csv = pd.read_csv(bifurcation_study / "bifurcation.csv", float_precision="round_trip")
    for engine in engines:
        ds = xr.open_dataset(bifurcation_study / "study.h5", group="bifurcation", engine=engine)
        assert dict(ds.sizes) == {"point": 1, "branch": 2, "step": 2}
        assert ds["alpha_amplitude_deg"].dims == ("point", "branch", "step")
        assert list(ds["branch_direction"].values) == ["up", "down"]
        assert ds["alpha_amplitude_deg"].attrs["units"] == "deg"
        assert ds.attrs["parameter"] == "flow.u_inf"
        flat = ds["alpha_amplitude_deg"].values.reshape(-1)
        assert np.array_equal(flat, csv["alpha_amplitude_deg"].values)
        assert list(ds["status"].values.reshape(-1)) == list(csv["status"])
        assert ds["status"].sel(point=0, branch=1, step=0).item() == "lco"


def test_load_and_plot(bifurcation_study, tmp_path):
    df = ws.load_bifurcation(bifurcation_study)
    csv = pd.read_csv(bifurcation_study / "bifurcation.csv", float_precision="round_trip")
    assert list(df["branch"]) == list(csv["branch"]) == ["up", "up", "down", "down"]
    assert list(df["status"]) == list(csv["status"])
    assert np.array_equal(df["parameter"].to_numpy(float), csv["parameter"].to_numpy(float))
    assert np.allclose(df["linear_lco_amplitude_deg"].to_numpy(float),
                       csv["linear_lco_amplitude_deg"].to_numpy(float), equal_nan=True, rtol=0)
    assert df.attrs["parameter"] == "flow.u_inf"
    assert df.attrs["units"]["alpha_amplitude_deg"] == "deg"
    fig = ws.plot_bifurcation(bifurcation_study, out=tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 0
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("up branch" in t for t in labels) and any("down branch" in t for t in labels)
    assert any("describing function" in t for t in labels)
    assert any("linear flutter speed" in t for t in labels)
    assert ws.load_bifurcation(tmp_path) is None


def test_report_includes_the_map(bifurcation_study, tmp_path):
    from wakesweep.report import write_report
    write_report(bifurcation_study, tmp_path / "report")
    assert (tmp_path / "report" / "bifurcation.png").exists()


def test_two_points_with_as_many_branches_and_steps(tmp_path):
    """Two points, two branches, two steps: the coordinate variables ``branch`` and ``step``
    (dimension scales of the same length as ``point``) are not taken for per-point columns
    (they were, and load_bifurcation then had two ``branch`` columns and plot_bifurcation
    failed: "cannot reindex on an axis with duplicate labels")."""
    cli = require_cli()
    text = (REPO / "tests" / "engine" / "data" / "bifurcation_flat.yaml").read_text()
    study = tmp_path / "two_points.yaml"
    study.write_text(text + "sweep:\n  grid:\n    section.nonlinear.alpha.cubic: [40.0, 60.0]\n")
    out = tmp_path / "out"
    proc = subprocess.run([str(cli), "run", str(study), "-o", str(out), "-j", "2"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    df = ws.load_bifurcation(out)
    assert df.columns.is_unique
    assert len(df) == 8
    assert list(df["point"]) == [0] * 4 + [1] * 4
    assert list(df["branch"]) == ["up", "up", "down", "down"] * 2
    assert list(df["step"]) == [0, 1] * 4
    csv = pd.read_csv(out / "bifurcation.csv", float_precision="round_trip")
    assert list(df["status"]) == list(csv["status"])
    ws.plot_bifurcation(out, out=tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 0
