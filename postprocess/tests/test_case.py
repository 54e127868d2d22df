"""load_case / wake_snapshot on files the C++ tool writes (layout: docs/case-file.md)."""

import h5py
import numpy as np
import pytest

import wakesweep as ws
from wakesweep import theory

U, DT, T_END, ALPHA_DEG, CHORD, RHO = 20.0, 2.0e-3, 0.1, 5.0, 1.0, 1.225


@pytest.fixture(params=["numpy", "xarray"])
def case(request, sudden_start):
    if request.param == "xarray":
        pytest.importorskip("xarray", reason="xarray not installed (optional)")
    return ws.load_case(sudden_start, backend=request.param)


def test_backends_agree(sudden_start):
    pytest.importorskip("xarray", reason="xarray not installed (optional)")
    import xarray as xr

    ds = ws.load_case(sudden_start, backend="xarray")
    plain = ws.load_case(sudden_start, backend="numpy")
    assert isinstance(ds, xr.Dataset)
    assert isinstance(plain, dict) and isinstance(plain, ws.CaseData)
    assert set(plain) == set(ds.data_vars) | {"time"}
    for name in plain:
        np.testing.assert_array_equal(plain[name], ds[name].values)
    assert dict(plain.params) == dict(ds.params)
    assert plain.attrs == ds.attrs
    assert ds.encoding["source"] == str(sudden_start)


def test_no_xarray_environment_gives_plain_dict(sudden_start, monkeypatch):
    monkeypatch.setenv("WAKESWEEP_NO_XARRAY", "1")
    assert type(ws.load_case(sudden_start)) is ws.CaseData


def test_histories_names_units_and_time(case):
    names = {"time", "Hx", "Hz", "alpha", "Hx_dot", "Hz_dot", "alpha_dot", "Gamma_b", "Fn", "Ft",
             "leading_edge_suction", "M", "lift", "drag", "Fn_rk", "M_rk", "n_vortices"}
    assert all(name in case for name in names)
    assert ws.case.units(case, "time") == "s"
    assert ws.case.units(case, "alpha") == "rad"
    assert ws.case.units(case, "Gamma_b") == "m2/s"
    t = ws.case.column(case, "time")
    # one row per step (history_every 1) plus the initial state: t = 0, dt, ..., t_end
    assert case.attrs["steps"] == round(T_END / DT) == len(t) - 1
    np.testing.assert_allclose(np.diff(t), DT, rtol=1e-9)
    assert t[0] == 0.0 and t[-1] == pytest.approx(T_END, rel=1e-12)
    assert case.attrs["status"] == "completed"
    assert case.attrs["message"] == ""
    assert "section:" in case.attrs["config"]


def test_parameters_with_yaml_names(case):
    p = case.params
    assert p["flow.u_inf"] == U
    assert p["motion.initial.alpha_deg"] == ALPHA_DEG
    assert p["solver.dt"] == DT
    assert p["motion.type"] == "prescribed"
    assert p["section.equilibrium.Hx"] is None  # YAML null
    assert p["section.chord"] == CHORD and p["flow.rho"] == RHO
    assert p.group("flow") == {"u_inf": U, "beta_deg": 0.0, "rho": RHO}
    assert dict(ws.read_params(ws.case.case_path(case))) == dict(p)
    with pytest.raises(TypeError):
        p["flow.u_inf"] = 1.0  # read-only


def test_prescribed_sudden_start_physics(case, sudden_start):
    col = lambda n: ws.case.column(case, n)  # noqa: E731
    # Prescribed constant angle and fixed midchord.
    np.testing.assert_allclose(col("alpha"), np.radians(ALPHA_DEG), rtol=1e-15)
    assert np.all(col("Hz") == 0.0) and np.all(col("Hx") == 0.0)
    # One vortex shed per step, the nascent one included from t = 0 (docs/case-file.md).
    np.testing.assert_array_equal(col("n_vortices"), np.arange(1, len(col("time")) + 1))
    # Lift builds up with clockwise bound circulation (Gamma = -pi l U sin(alpha), references.md
    # "Steady flat plate"), below its steady value while the starting vortex is near.
    steady = -np.pi * CHORD * U * np.sin(np.radians(ALPHA_DEG))
    gb = col("Gamma_b")
    assert np.all(gb < 0) and np.all(np.diff(gb) <= 1e-12)
    assert 0.5 < gb[-1] / steady < 1.0
    # Kelvin: Gamma_b + sum(wake gamma) = Gamma_b0 = 0 at every snapshot (model.md, to round-off).
    t = col("time")
    for j, tj in enumerate(ws.wake_times(sudden_start)):
        snap = ws.wake_snapshot(case, tj)
        assert snap.index == j
        i = int(np.argmin(np.abs(t - tj)))
        assert len(snap) == col("n_vortices")[i]
        assert abs(gb[i] + snap.gamma.sum()) <= 1e-13 * max(1.0, abs(steady))


def test_wagner_load_within_measured_tolerance(sudden_start):
    # Normal force of the sudden start against Wagner's exact function (references.md) for
    # s in [1, 4], normalised by the nonlinear steady force rho pi l U^2 sin(a) cos(a): the RK
    # step mean Fn_rk is within 0.6 % at dt = 2e-3 (measured); 1.5 % allowed.
    s, ratio = ws.wagner_response(sudden_start, "Fn_rk")
    a = np.radians(ALPHA_DEG)
    ratio = ratio * a / (np.sin(a) * np.cos(a))
    sel = (s >= 1.0) & (s <= 4.0)
    assert sel.sum() > 30
    np.testing.assert_allclose(ratio[sel], theory.wagner_exact(s[sel]), rtol=0.015)
    # s is distance in semichords: 2 U t / l
    assert s[-1] == pytest.approx(2 * U * T_END / CHORD)


def test_wake_snapshot_selection(sudden_start, case):
    times = ws.wake_times(sudden_start)
    np.testing.assert_allclose(times, np.arange(6) * 10 * DT, atol=1e-12)
    last = ws.wake_snapshot(sudden_start)
    assert last.index == 5 and last.n_snapshots == 6 and last.time == pytest.approx(T_END)
    assert ws.wake_snapshot(sudden_start, 0.031).time == pytest.approx(0.04)
    assert ws.wake_snapshot(sudden_start, 0.029).time == pytest.approx(0.02)
    assert ws.wake_snapshot(sudden_start, 99.0).index == 5
    assert ws.wake_snapshot(sudden_start, -1.0).index == 0
    # count 10 j + 1 and the run of the ragged array: compare with a direct h5py read
    with h5py.File(sudden_start, "r") as f:
        count = f["wake/count"][:]
        x_all = f["wake/x"][:]
    assert list(count) == [10 * j + 1 for j in range(6)]
    snap = ws.wake_snapshot(case, 0.06)
    off = int(np.sum(count[:3]))
    np.testing.assert_array_equal(snap.x, x_all[off:off + count[3]])
    x, z, gamma, t = snap  # unpacks as (x, z, gamma, time)
    assert t == snap.time and len(x) == len(z) == len(gamma) == 31
    # the same from a path and from a loaded case
    np.testing.assert_array_equal(ws.wake_snapshot(sudden_start, 0.06).gamma, gamma)


def test_wake_snapshot_physics(sudden_start):
    snap = ws.wake_snapshot(sudden_start)
    # Kelvin: the wake carries the opposite of the bound circulation; the starting vortex
    # (the first shed, counter-clockwise) is the strongest.
    assert snap.gamma.sum() > 0
    assert np.argmax(snap.gamma) == 0
    # Vortices travel downstream at about U: the starting vortex sits roughly U t behind the
    # trailing edge (x_TE = l/2 cos(alpha)); the bound vortex slows it a little.
    x_te = 0.5 * CHORD * np.cos(np.radians(ALPHA_DEG))
    assert x_te + 0.8 * U * snap.time < snap.x[0] < x_te + 1.05 * U * snap.time
    assert np.all(snap.x > x_te - 1e-9)
    # The plate: midchord at 0, alpha 5 deg nose up, so the leading edge is up and upstream.
    (xl, zl), (xt, zt) = snap.plate()
    assert snap.alpha == pytest.approx(np.radians(ALPHA_DEG))
    assert (xl, zl) == pytest.approx((-x_te, 0.5 * np.sin(np.radians(ALPHA_DEG))))
    assert (xt, zt) == pytest.approx((x_te, -0.5 * np.sin(np.radians(ALPHA_DEG))))


def test_aeroelastic_case_attributes(aeroelastic_cases):
    _, paths = aeroelastic_cases
    plain = ws.load_case(paths[2], backend="numpy")
    assert plain.params["motion.type"] == "aeroelastic"
    assert plain.params["motion.free"] == "[x, z, alpha]"
    # Released from elastic equilibrium at 5 deg: the flow lifts the section and twists it
    # nose up (paper Sec. V.B: H_z,ss = 0.0167 m, alpha_ss = 5.96 deg at 10 m/s).
    assert 0.005 < plain["Hz"].max() < 0.04
    assert np.degrees(plain["alpha"]).max() > 5.5
    for key, value in plain.attrs.items():  # extras such as linear.flutter_speed_p, when written
        if key.startswith("linear.lco_"):  # describing-function cycle: NaN on linear springs
            assert isinstance(value, float) and np.isnan(value)
        elif key.startswith("linear."):
            assert isinstance(value, float) and value > 0


def test_bad_files(tmp_path):
    with pytest.raises(FileNotFoundError):
        ws.load_case(tmp_path / "missing.h5")
    junk = tmp_path / "junk.h5"
    junk.write_text("not hdf5")
    with pytest.raises(ws.CaseFileError):
        ws.load_case(junk)
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["time"] = np.zeros(3)
    with pytest.raises(ws.CaseFileError, match="status"):
        ws.load_case(other)
    with pytest.raises(LookupError, match="wake"):
        ws.wake_snapshot(other)
    with pytest.raises(ValueError):
        ws.load_case(other, backend="pandas")


def test_empty_failed_case_file(tmp_path):
    # A case that failed before its first step has zero-length dimensions (docs/case-file.md).
    path = tmp_path / "failed.h5"
    with h5py.File(path, "w") as f:
        f.attrs["status"] = np.bytes_("failed")
        f.attrs["message"] = np.bytes_("bad things\x00")
        f.create_dataset("time", shape=(0,), maxshape=(None,), dtype="f8")
        f.create_dataset("Hz", shape=(0,), maxshape=(None,), dtype="f8")
        w = f.create_group("wake")
        w.create_dataset("count", shape=(0,), maxshape=(None,), dtype="i8")
        w.create_dataset("time", shape=(0,), maxshape=(None,), dtype="f8")
        f.create_group("parameters").attrs["flow.u_inf"] = 12.0
    case = ws.load_case(path, backend="numpy")
    assert case.attrs == {"status": "failed", "message": "bad things"}
    assert len(case["time"]) == 0 and case.params["flow.u_inf"] == 12.0
    with pytest.raises(LookupError, match="no snapshot"):
        ws.wake_snapshot(path)


def test_works_without_xarray(sudden_start, monkeypatch, tmp_path):
    # As if xarray were not installed: `import xarray` raises ImportError.
    import sys

    from wakesweep import case as case_mod

    monkeypatch.setitem(sys.modules, "xarray", None)
    monkeypatch.setattr(case_mod, "_XR_STATE", {})
    loaded = ws.load_case(sudden_start)
    assert type(loaded) is ws.CaseData
    with pytest.raises(ImportError):
        ws.load_case(sudden_start, backend="xarray")
    ws.plot_histories(loaded, out=tmp_path / "h.png")
    ws.plot_wake(loaded, out=tmp_path / "w.png")
    assert (tmp_path / "h.png").stat().st_size > 0 and (tmp_path / "w.png").stat().st_size > 0


def test_kelvin_with_initial_circulation(tmp_path):
    # Paper Sec. V.C / configs/fig7_impulse_z.yaml, shortened: released from the steady state
    # with the steady bound circulation Gamma_b0 = -pi l u sin(alpha) and a vertical impulse.
    # Kelvin (model.md): Gamma_b + sum of the wake circulations = Gamma_b0 at every snapshot.
    from conftest import run_case

    path = run_case("""\
section: {equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}}
flow: {u_inf: 10.0}
motion:
  type: aeroelastic
  initial: {Hz: 0.0167, alpha_deg: 5.96, Hz_dot: 2.0, Gamma_b: -3.2620}
solver: {dt: 2.0e-3, t_end: 0.2}
output: {history_every: 1, wake_every: 20}
""", tmp_path / "impulse.h5")
    case = ws.load_case(path, backend="numpy")
    gb0 = case.params["motion.initial.Gamma_b"]
    assert gb0 == -3.262
    times = ws.wake_times(path)
    assert len(times) == 6
    for t in times:
        snap = ws.wake_snapshot(case, t)
        i = int(np.argmin(np.abs(case["time"] - t)))
        assert case["Gamma_b"][i] + snap.gamma.sum() == pytest.approx(gb0, abs=1e-12)
    # the impulse: the plate starts moving up at 2 m/s from 0.0167 m
    assert case["Hz"][0] == pytest.approx(0.0167) and case["Hz_dot"][0] == pytest.approx(2.0)
    assert case["Hz"].max() > 0.0167 + 0.01
