"""`python3 -m wakesweep plot ...` / `report DIR`: files written and exit codes
(0 success, 1 unreadable input, 2 bad command line; wakesweep/cli.py)."""

import pytest
from conftest import assert_png, python_module

from wakesweep import cli


def test_module_entry_point(sudden_start, aeroelastic_cases, tmp_path):
    # Through the real `python3 -m wakesweep` (each call starts an interpreter and imports
    # matplotlib, so only three calls; the other cases run cli.main in-process below).
    out = tmp_path / "wagner.png"
    proc = python_module("plot", "wagner", sudden_start, "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert_png(out)
    assert f"wrote {out}" in proc.stdout
    proc = python_module("plot", "nonsense", sudden_start, "-o", tmp_path / "x.png")
    assert proc.returncode == 2 and "invalid choice" in proc.stderr
    assert not (tmp_path / "x.png").exists()
    root, _ = aeroelastic_cases
    proc = python_module("report", root, "-o", tmp_path / "figs", "-q")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == ""  # -q
    assert (tmp_path / "figs" / "index.md").exists()


def test_missing_file_exit_code(tmp_path, capsys):
    assert cli.main(["plot", "histories", str(tmp_path / "missing.h5"), "-o",
                     str(tmp_path / "x.png")]) == 1
    err = capsys.readouterr().err
    assert "wakesweep: error: no such case file" in err and "Traceback" not in err
    assert not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("kind,extra", [
    ("histories", ["--vars", "Hz", "--relative"]),
    ("wake", ["--time", "0.05"]),
    ("wagner", ["--loads", "Fn_rk"]),
])
def test_plot_kinds_on_a_case(kind, extra, sudden_start, tmp_path, capsys):
    out = tmp_path / f"{kind}.png"
    assert cli.main(["plot", kind, str(sudden_start), "-o", str(out), *extra]) == 0
    assert_png(out)


def test_plot_histories_of_a_study_directory(aeroelastic_cases, tmp_path, capsys):
    root, paths = aeroelastic_cases
    out = tmp_path / "all.png"
    assert cli.main(["plot", "histories", str(root), "-o", str(out), "--label-by",
                     "flow.u_inf", "--label-by", "motion.free"]) == 0
    assert_png(out)
    # a directory with more cases than --max-cases: an even pick, said on stderr
    assert cli.main(["plot", "histories", str(root), "-o", str(out), "--max-cases", "3"]) == 0
    assert "5 cases, plotting 3" in capsys.readouterr().err


def test_plot_errors(sudden_start, aeroelastic_cases, tmp_path, capsys):
    root, _ = aeroelastic_cases
    out = str(tmp_path / "e.png")
    # no flutter group in a directory of plain case files -> 1
    assert cli.main(["plot", "flutter", str(root), "-o", out]) == 1
    assert "no flutter" in capsys.readouterr().err
    # an unknown column -> 1
    assert cli.main(["plot", "scatter", str(root), "--x", "flow.u_inf", "--y", "nope",
                     "-o", out]) == 1
    # missing --y, or two files for one wake -> 2
    assert cli.main(["plot", "scatter", str(root), "--x", "flow.u_inf", "-o", out]) == 2
    assert cli.main(["plot", "wake", str(sudden_start), str(sudden_start), "-o", out]) == 2
    # argparse: missing -o -> SystemExit(2)
    with pytest.raises(SystemExit) as exc:
        cli.main(["plot", "wake", str(sudden_start)])
    assert exc.value.code == 2
    # not an HDF5 file -> 1
    junk = tmp_path / "junk.h5"
    junk.write_text("x")
    assert cli.main(["plot", "wake", str(junk), "-o", out]) == 1
    assert not (tmp_path / "e.png").exists()


def test_scatter_of_a_case_directory(aeroelastic_cases, tmp_path):
    root, _ = aeroelastic_cases
    out = tmp_path / "s.png"
    assert cli.main(["plot", "scatter", str(root), "--x", "flow.u_inf", "--y", "steps",
                     "-o", str(out)]) == 0
    assert_png(out)
    assert cli.main(["plot", "scatter", str(root), "--x", "flow.u_inf", "--y",
                     "steps,motion.initial.alpha_deg", "-o", str(out)]) == 0


def test_report_writes_the_standard_figures(aeroelastic_cases, sudden_start, tmp_path, capsys):
    root, _ = aeroelastic_cases
    # add a sudden start so the Wagner figure applies
    study = tmp_path / "study"
    (study / "cases").mkdir(parents=True)
    for p in list((root / "cases").glob("*.h5")) + [sudden_start]:
        (study / "cases" / p.name).write_bytes(p.read_bytes())
    assert cli.main(["report", str(study)]) == 0
    figs = sorted(p.name for p in (study / "figures").glob("*.png"))
    # Fig. 3; Fig. 4 (no pitch), Fig. 5 (pitch), Fig. 7 (impulse); one wake per scenario
    assert "wagner.png" in figs
    assert "histories_1_no_pitch.png" in figs
    assert "histories_2_pitch.png" in figs
    assert "histories_3_pitch_Hz_dot_2.png" in figs
    assert sum(f.startswith("wake_") for f in figs) == 3
    for f in figs:
        assert_png(study / "figures" / f)
    index = (study / "figures" / "index.md").read_text()
    assert all(f in index for f in figs)


def test_report_on_nothing(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert cli.main(["report", str(tmp_path / "empty")]) == 1
    assert cli.main(["report", str(tmp_path / "missing")]) == 1


def test_report_with_an_index_and_a_flutter_boundary(aeroelastic_cases, tmp_path):
    from conftest import write_index

    root, paths = aeroelastic_cases
    study = tmp_path / "study"
    (study / "cases").mkdir(parents=True)
    for p in paths[2:4]:
        (study / "cases" / p.name).write_bytes(p.read_bytes())
    write_index(study / "study.h5",
                {"index": [0, 1], "id": ["c0002", "c0003"], "status": ["completed"] * 2,
                 "flow.u_inf": [10.0, 15.0], "Hz_steady": [0.0167, 0.045],
                 "alpha_steady": [0.104, 0.134], "alpha_damping_ratio": [0.03, 0.02]},
                units={"flow.u_inf": "m/s", "Hz_steady": "m", "alpha_steady": "rad",
                       "alpha_damping_ratio": "1"},
                flutter={"section.mu": [0.05, 0.1], "flutter_speed": [25.0, 22.0],
                         "flutter_speed_uncertainty": [0.2, 0.2],
                         "flutter_frequency_hz": [3.9, 3.7], "linear_flutter_speed_pk": [24.8, 21.9],
                         "linear_flutter_frequency_hz_pk": [3.85, 3.72], "ratio": [1.008, 1.005]})
    assert cli.main(["report", str(study), "-q"]) == 0
    figs = sorted(p.name for p in (study / "figures").glob("*.png"))
    assert figs == ["flutter_map.png", "histories_1_pitch.png", "scatter_flow.u_inf.png",
                    "wake_c0002.png"]  # the lowest u∞ of the scenario
    for f in figs:
        assert_png(study / "figures" / f)
