"""`report` says which cases it left out and why (issue 15): a failed case, a truncated file, an
index row without a file."""

import h5py

from wakesweep.report import write_report


def test_report_lists_the_cases_it_skips(aeroelastic_cases, tmp_path):
    from conftest import write_index

    root, paths = aeroelastic_cases
    study = tmp_path / "study"
    (study / "cases").mkdir(parents=True)
    for p in paths[:3]:
        (study / "cases" / p.name).write_bytes(p.read_bytes())
    with h5py.File(study / "cases" / "c0001.h5", "r+") as f:  # a failed case
        del f.attrs["status"]
        f.attrs["status"] = "failed"
        del f.attrs["message"]
        f.attrs["message"] = "simulation error: boom"
    data = (study / "cases" / "c0002.h5").read_bytes()  # a truncated file
    (study / "cases" / "c0002.h5").write_bytes(data[: len(data) // 3])
    write_index(study / "study.h5",
                {"index": [0, 1, 2, 3], "id": ["c0000", "c0001", "c0002", "c0009"],
                 "status": ["completed", "failed", "completed", "failed"],
                 "message": ["", "simulation error: boom", "",
                             "cannot write the case file: No space left on device"],
                 "flow.u_inf": [10.0, 15.0, 10.0, 20.0]},
                units={"flow.u_inf": "m/s"})
    lines = []
    write_report(study, log=lines.append)
    skipped = [line for line in lines if line.startswith("skipped case")]
    assert any("c0001" in s and "status failed: simulation error: boom" in s for s in skipped)
    assert any("c0002" in s and ("truncated" in s or "unreadable" in s) for s in skipped)
    assert any("c0009" in s and "no case file (status failed: cannot write the case file" in s
               for s in skipped)
    assert not any("c0000" in s for s in skipped)
