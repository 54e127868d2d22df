"""plot_gust_envelope and gust_peaks on synthetic gust cases (no C++ tool needed): the peaks
read from the histories and the linear.gust_* attributes, one line pair per amplitude, the gust
keys in the legend, cases without a gust left out."""

import numpy as np
import pytest

from wakesweep import plots
from wakesweep.case import CaseData, Params


def _case(length, amplitude, peak_fn, peak_hz, gust="one_minus_cosine"):
    t = np.linspace(0.0, 1.0, 101)
    shape = np.sin(np.pi * t) ** 2
    params = Params({"section.chord": 1.0, "section.equilibrium.Hz": 0.0, "solver.wake": "free",
                     "gust.type": gust, "gust.amplitude": amplitude, "gust.length": length,
                     "flow.u_inf": 10.0})
    attrs = {"status": "completed", "linear.gust_peak_lift": 1.01 * peak_fn,
             "linear.gust_peak_Hz": 0.99 * peak_hz}
    data = {"time": t, "Fn": -peak_fn * shape, "Hz": peak_hz * shape}
    return CaseData(data, attrs, params, {}, f"case_{length}_{amplitude}.h5")


def test_gust_peaks_reads_histories_and_linear_reference():
    p = plots.gust_peaks(_case(5.0, 0.1, 2.5, 0.0017))
    assert p["length"] == 5.0
    assert p["Fn"] == pytest.approx(2.5)
    assert p["Hz"] == pytest.approx(0.0017)
    assert p["linear_Fn"] == pytest.approx(2.525)
    assert p["linear_Hz"] == pytest.approx(0.99 * 0.0017)


def test_plot_gust_envelope_groups_by_amplitude_with_gust_legend(tmp_path):
    cases = [_case(L, a, 2.0 * a * np.log(L), 0.01 * a) for a in (0.1, 1.0)
             for L in (2.0, 10.0, 100.0)]
    cases.append(_case(5.0, 0.1, 1.0, 0.001, gust="none"))  # left out
    out = tmp_path / "gust.png"
    fig = plots.plot_gust_envelope(cases, out=out)
    assert out.exists()
    ax_fn, ax_hz = fig.axes[:2]
    assert len(ax_fn.lines) == 4  # two amplitudes x (simulation, linear)
    texts = [t.get_text() for t in ax_fn.get_legend().get_texts()]
    assert any("w0" in t and "linear" in t for t in texts)
    x, y = ax_fn.lines[0].get_data()
    assert list(x) == [2.0, 10.0, 100.0]
    assert y[-1] == pytest.approx(0.2 * np.log(100.0))
    assert ax_hz.get_xscale() == "log"


def test_plot_gust_envelope_without_gusts_raises():
    with pytest.raises(ValueError):
        plots.plot_gust_envelope([_case(5.0, 0.1, 1.0, 0.001, gust="none")])
