"""Every plot function writes a real PNG with the expected artists (lines, points, labels)."""

import numpy as np
import pandas as pd
import pytest
from conftest import assert_png
from matplotlib.collections import PathCollection
from matplotlib.container import ErrorbarContainer

import wakesweep as ws


def test_histories_of_several_cases(aeroelastic_cases, tmp_path):
    _, paths = aeroelastic_cases
    pitch = paths[2:4]  # with pitch at 10 and 15 m/s (paper Fig. 5)
    out = tmp_path / "hist.png"
    fig = ws.plot_histories(pitch, out=out)
    assert_png(out)
    ax_hz, ax_alpha = fig.axes
    assert len(ax_hz.lines) == 2 and len(ax_alpha.lines) == 2
    # legend by the varying parameter, with its unit; axes with units
    legend = [t.get_text() for t in ax_hz.get_legend().get_texts()]
    assert legend == ["u∞ = 10 m/s", "u∞ = 15 m/s"]
    assert ax_hz.get_ylabel() == "H_z [m]"
    assert ax_alpha.get_ylabel() == "α [deg]"
    assert ax_alpha.get_xlabel() == "t [s]"
    assert "α0 = 5°" in fig._suptitle.get_text()
    # alpha is drawn in degrees, starting at alpha0 = 5 deg
    case = ws.load_case(pitch[0], backend="numpy")
    np.testing.assert_allclose(ax_alpha.lines[0].get_ydata(), np.degrees(case["alpha"]))
    assert ax_alpha.lines[0].get_ydata()[0] == pytest.approx(5.0)


def test_histories_relative_and_single_case(aeroelastic_cases, tmp_path):
    _, paths = aeroelastic_cases
    fig = ws.plot_histories(paths[4], variables="Hz", relative=True, out=tmp_path / "h.png")
    assert_png(tmp_path / "h.png")
    (ax,) = fig.axes
    assert len(ax.lines) == 1
    assert ax.lines[0].get_ydata()[0] == 0.0
    assert ax.get_ylabel() == "H_z − H_z(0) [m]"
    assert ax.get_legend() is None  # one case: the title says what it is
    assert "Ḣ_z0 = 2 m/s" in fig._suptitle.get_text()
    with pytest.raises(KeyError):
        ws.plot_histories(paths[4], variables=["nonexistent"])
    with pytest.raises(ValueError):
        ws.plot_histories([])


def test_histories_label_by_and_mixed_inputs(aeroelastic_cases):
    _, paths = aeroelastic_cases
    cases = [ws.load_case(paths[0]), paths[2]]  # a loaded case and a path
    fig = ws.plot_histories(cases, variables=["Hz"], label_by="flow.u_inf")
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    # both at 10 m/s: the labels alone are ambiguous, so the file names are added
    assert legend == ["u∞ = 10 m/s (c0000)", "u∞ = 10 m/s (c0002)"]
    fig = ws.plot_histories(paths[:3], variables=["Hz"])
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert legend[0] == "u∞ = 10 m/s, free = [x, z]"


def test_wake_snapshot_plot(sudden_start, tmp_path):
    out = tmp_path / "wake.png"
    snap = ws.wake_snapshot(sudden_start, 0.06)
    fig = ws.plot_wake(sudden_start, t=0.06, out=out)
    assert_png(out)
    ax = fig.axes[0]
    points = [c for c in ax.collections if isinstance(c, PathCollection)]
    assert len(points) == 1 and len(points[0].get_offsets()) == len(snap) == 31
    np.testing.assert_array_equal(points[0].get_array(), snap.gamma)
    # diverging colormap centred at 0
    norm = points[0].norm
    assert norm.vmin == -norm.vmax and norm.vmax > 0
    assert points[0].get_cmap().name == "RdBu_r"
    # the plate: a segment of one chord through the midchord
    plate = ax.lines[0]
    xs, zs = plate.get_xdata(), plate.get_ydata()
    assert np.hypot(xs[1] - xs[0], zs[1] - zs[0]) == pytest.approx(1.0)
    assert (np.mean(xs), np.mean(zs)) == pytest.approx((0.0, 0.0), abs=1e-12)
    assert ax.get_xlabel() == "x [m]" and ax.get_ylabel() == "z [m]"
    assert "t = 0.06 s" in ax.get_title()
    assert len(fig.axes) == 2  # the colour bar
    cbar_ax = fig.axes[1]
    assert "[m²/s]" in cbar_ax.get_xlabel() + cbar_ax.get_ylabel()


def test_wagner_plot(sudden_start, tmp_path):
    out = tmp_path / "wagner.png"
    fig = ws.plot_wagner(sudden_start, out=out)
    assert_png(out)
    ax = fig.axes[0]
    # step-end Fn and RK-mean Fn of the case, the exact function and Jones' approximation
    assert len(ax.lines) == 4
    legend = " | ".join(t.get_text() for t in ax.get_legend().get_texts())
    assert "exact" in legend and "Jones" in legend
    assert ax.get_xlabel().startswith("s = 2Ut/l")
    assert ax.get_ylabel() == "F_n / (ρ π l U² α)"
    exact = ax.lines[2]
    assert exact.get_ydata()[0] == pytest.approx(0.5)
    fig = ws.plot_wagner([sudden_start, sudden_start], loads="Fn", jones=False)
    assert len(fig.axes[0].lines) == 3


def _flutter_frame():
    mu = np.array([0.05, 0.1, 0.03])
    lin = np.array([28.0, 24.0, 31.0])
    return pd.DataFrame({"point": [0, 1, 2], "section.mu": mu,
                         "flutter_speed": lin * 1.01, "flutter_speed_uncertainty": [0.1] * 3,
                         "flutter_frequency_hz": [3.5, 3.6, 3.4],
                         "linear_flutter_speed_pk": lin, "linear_flutter_frequency_hz_pk": [3.4] * 3,
                         "ratio": [1.01] * 3})


def test_flutter_map(tmp_path):
    out = tmp_path / "flutter.png"
    df = _flutter_frame()
    df["linear_divergence_speed"] = [40.0, 35.0, 45.0]
    fig = ws.plot_flutter_map(df, out=out)
    assert_png(out)
    ax_speed, ax_ratio, ax_freq = fig.axes
    bars = [c for c in ax_speed.containers if isinstance(c, ErrorbarContainer)]
    assert len(bars) == 1
    assert ax_freq.get_xlabel() == "μ"  # the swept key's own symbol, not a "frequency ratio"
    assert ax_speed.get_ylabel() == "onset speed [m/s]"
    assert ax_ratio.get_ylabel() == "nonlinear / linear − 1 [%]"
    assert ax_freq.get_ylabel() == "flutter frequency f_F [Hz]"
    legend = [t.get_text() for t in ax_speed.get_legend().get_texts()]
    assert legend == ["linear p-k flutter speed", "linear divergence speed",
                      "nonlinear free wake (bracket)"]
    # sorted by the parameter
    lin_line = [ln for ln in ax_speed.lines if ln.get_label().startswith("linear p-k")][0]
    np.testing.assert_array_equal(lin_line.get_xdata(), [0.03, 0.05, 0.1])
    np.testing.assert_array_equal(lin_line.get_ydata(), [31.0, 28.0, 24.0])
    div_line = [ln for ln in ax_speed.lines if ln.get_label() == "linear divergence speed"][0]
    np.testing.assert_array_equal(div_line.get_ydata(), [45.0, 40.0, 35.0])
    # the ratio panel shows the 1 % difference the speed panel cannot, with the bracket
    ratio = [c for c in ax_ratio.containers if isinstance(c, ErrorbarContainer)][0]
    np.testing.assert_allclose(ratio.lines[0].get_ydata(), [1.0, 1.0, 1.0], rtol=1e-12)
    np.testing.assert_allclose(ratio.lines[0].get_xdata(), [0.03, 0.05, 0.1])
    with pytest.raises(LookupError):
        ws.plot_flutter_map(pd.DataFrame())


def test_flutter_map_on_given_axes_and_grouped(tmp_path):
    from matplotlib.figure import Figure

    df = pd.concat([_flutter_frame().assign(**{"section.sigma": 0.1}),
                    _flutter_frame().assign(**{"section.sigma": 0.2})], ignore_index=True)
    fig = Figure()
    axes = fig.subplots(3, 1)
    assert ws.plot_flutter_map(df, x="section.mu", color_by="section.sigma", ax=axes) is fig
    labels = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert sum("σ = 0.1" in t for t in labels) == 2 and sum("σ = 0.2" in t for t in labels) == 2
    with pytest.raises(ValueError):
        ws.plot_flutter_map(df, ax=axes[0])  # three panels need three axes


def test_scatter(tmp_path):
    df = pd.DataFrame({"flow.u_inf": [10.0, 15.0, 20.0, 25.0],
                       "peak_Hz": [0.02, 0.03, 0.05, np.nan],
                       "alpha_steady": [0.1, 0.12, 0.14, np.nan],
                       "section.mu": [0.05, 0.05, 0.1, 0.1],
                       "status": ["completed", "completed", "diverged", "failed"]})
    df.attrs["units"] = {"alpha_steady": "rad"}
    out = tmp_path / "scatter.png"
    fig = ws.plot_scatter(df, "flow.u_inf", "peak_Hz", group_by=[], out=out)
    assert_png(out)
    ax = fig.axes[0]
    pts = [c for c in ax.collections if isinstance(c, PathCollection)]
    assert [len(p.get_offsets()) for p in pts] == [2, 1]  # completed, diverged; failed left out
    assert ax.get_xlabel() == "u∞ [m/s]" and ax.get_ylabel() == "peak Hz"
    fig = ws.plot_scatter(df, "flow.u_inf", "alpha_steady", group_by=[])
    assert fig.axes[0].get_ylabel() == "α steady [deg]"
    np.testing.assert_allclose(fig.axes[0].collections[0].get_offsets()[:, 1],
                               np.degrees([0.1, 0.12]))
    fig = ws.plot_scatter(df, "flow.u_inf", "peak_Hz", color_by="section.mu")
    assert len(fig.axes) == 2  # with a colour bar
    with pytest.raises(KeyError):
        ws.plot_scatter(df, "flow.u_inf", "nope")


def test_scatter_groups_by_the_study_factors():
    """Prescribed and aeroelastic cases, or different alpha_e, are never pooled: one series per
    combination of the other factors, each labelled by its values."""
    df = pd.DataFrame({"flow.u_inf": [10.0, 20.0] * 4,
                       "section.equilibrium.alpha_deg": [2.0, 2.0, 5.0, 5.0] * 2,
                       "motion.type": ["aeroelastic"] * 4 + ["prescribed"] * 4,
                       "Hz_steady": np.arange(8.0),
                       "status": ["completed"] * 8})
    df.attrs["swept_keys"] = "flow.u_inf,section.equilibrium.alpha_deg"
    df.attrs["units"] = {"Hz_steady": "m"}
    assert ws.default_groups(df, "flow.u_inf") == ["motion.type",
                                                   "section.equilibrium.alpha_deg"]
    assert ws.default_groups(df, "flow.u_inf", max_groups=3) == ["motion.type"]
    fig = ws.plot_scatter(df, "flow.u_inf", "Hz_steady")
    ax = fig.axes[0]
    series = [c for c in ax.collections if isinstance(c, PathCollection)]
    assert len(series) == 4 and all(len(s.get_offsets()) == 2 for s in series)
    (legend,) = [lg for sub in fig.subfigs for lg in sub.legends]  # beside the panels
    labels = [t.get_text() for t in legend.get_texts()]
    assert "motion = prescribed, α_e = 2°: completed (2)" in labels
    assert ax.get_ylabel() == "H_z steady [m]"
    # a list of explicit cases sets several keys at once: no series per case
    many = pd.DataFrame({"flow.u_inf": np.arange(12.0), "solver.dt": np.arange(12.0),
                         "Hz_steady": np.arange(12.0), "status": ["completed"] * 12})
    many.attrs["swept_keys"] = "flow.u_inf,solver.dt"
    assert ws.default_groups(many, "flow.u_inf") == []


def test_every_plot_takes_ax_and_reuse_adds_no_colour_bar(sudden_start, aeroelastic_cases):
    from matplotlib.figure import Figure

    _, paths = aeroelastic_cases
    fig = Figure()
    ax = fig.add_subplot()
    for _ in range(3):
        assert ws.plot_wake(sudden_start, ax=ax) is fig
    assert len(fig.axes) == 2  # the plot and one colour bar, not three
    assert ws.plot_wake(sudden_start, ax=ax, color_by="age") is fig
    assert len(fig.axes) == 2
    fig = Figure()
    ax = fig.add_subplot()
    assert ws.plot_histories(paths[:3], variables="Hz", ax=ax, color_by="flow.u_inf") is fig
    assert ws.plot_histories(paths[:3], variables="Hz", ax=ax, color_by="flow.u_inf") is fig
    assert len(fig.axes) == 2
    colors = {tuple(ln.get_color()) for ln in ax.lines}
    assert len(colors) == len({ws.case_params(p)["flow.u_inf"] for p in paths[:3]})
    fig = Figure()
    axes = fig.subplots(2, 1)
    assert ws.plot_histories(paths[:2], variables=("Hz", "alpha"), ax=axes) is fig
    fig = Figure()
    ax = fig.add_subplot()
    assert ws.plot_wagner([sudden_start], ax=ax, color_by="flow.u_inf") is fig
    df = pd.DataFrame({"flow.u_inf": [1.0, 2.0], "y": [3.0, 4.0], "status": ["completed"] * 2})
    fig = Figure()
    ax = fig.add_subplot()
    for _ in range(2):
        assert ws.plot_scatter(df, "flow.u_inf", "y", color_by="flow.u_inf", ax=ax) is fig
    assert len(fig.axes) == 2
    with pytest.raises(ValueError):
        ws.plot_wake(sudden_start, color_by="nope")


def test_legend_keys():
    from wakesweep.plots import legend_keys

    base = {"section.equilibrium.alpha_deg": 5.0, "flow.u_inf": 10.0,
            "motion.initial.alpha_deg": 5.0, "solver.wake": "free", "output.wake_every": 100.0}
    other = dict(base, **{"section.equilibrium.alpha_deg": 10.0, "motion.initial.alpha_deg": 10.0,
                          "solver.wake": "flat", "output.wake_every": 50.0})
    # alpha_e equals alpha0 in both cases: only alpha0 (a headline key, listed first) stays;
    # the wake model differs and is kept; output settings never label a line
    assert legend_keys([base, other]) == ["motion.initial.alpha_deg", "solver.wake"]
    assert legend_keys([base]) == []


def test_varying_keys_leave_out_output_and_kernel_settings():
    """Settings that do not change the physics never make a legend: output cadence, kernel
    threads, kernel choice and the FMM tolerance."""
    from wakesweep.plots import varying_keys

    a = {"flow.u_inf": 10.0, "output.wake_every": 100, "solver.threads": 1,
         "solver.kernel": "direct", "solver.fmm_tolerance": 1e-10}
    b = {"flow.u_inf": 15.0, "output.wake_every": 50, "solver.threads": 2,
         "solver.kernel": "fmm", "solver.fmm_tolerance": 1e-8}
    assert varying_keys([a, b]) == ["flow.u_inf"]
