"""Shared fixtures: the C++ tool and small case files it writes once per test session.

WAKESWEEP_CLI names the built `wakesweep` executable (the README test command sets it);
default /work/main/build/wakesweep. Tests that need it skip, saying so, only when it is missing.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

POSTPROCESS = Path(__file__).resolve().parents[1]
REPO = POSTPROCESS.parent
if str(POSTPROCESS) not in sys.path:
    sys.path.insert(0, str(POSTPROCESS))

import matplotlib  # noqa: E402

matplotlib.use("Agg")  # no display, whatever the environment says

DEFAULT_CLI = REPO / "build" / "wakesweep"

# A prescribed sudden start (the Wagner problem): alpha = 5 deg, u_inf = 20 m/s, 50 steps of
# 2 ms, a wake snapshot every 10 steps (t = 0, 0.02, ..., 0.1 s). Runs in ~0.05 s.
SUDDEN_START = """\
flow: {u_inf: 20.0}
solver: {dt: 2.0e-3, t_end: 0.1}
motion:
  type: prescribed
  initial: {alpha_deg: 5.0}
output: {history_every: 1, wake_every: 10}
"""

# The paper's section (defaults: sigma 0.1, mu 0.05, 12.5/2.5/5 Hz) released from elastic
# equilibrium at alpha0 = 5 deg (Sec. V.B), shortened to 0.4 s.
AEROELASTIC = """\
flow: {{u_inf: {u_inf}}}
solver: {{dt: 2.0e-3, t_end: 0.4}}
motion:
  type: aeroelastic
  free: {free}
  initial: {{alpha_deg: 5.0, Hz_dot: {hz_dot}}}
output: {{history_every: 1, wake_every: 50}}
"""


def cli_path() -> Path:
    return Path(os.environ.get("WAKESWEEP_CLI") or DEFAULT_CLI)


def require_cli() -> Path:
    cli = cli_path()
    if not (cli.is_file() and os.access(cli, os.X_OK)):
        pytest.skip(f"wakesweep executable not found at {cli} (set WAKESWEEP_CLI)")
    return cli


def run_case(yaml_text: str, out: Path) -> Path:
    cli = require_cli()
    case_yaml = out.with_suffix(".yaml")
    case_yaml.write_text(yaml_text)
    proc = subprocess.run([str(cli), "case", str(case_yaml), "-o", str(out)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, f"wakesweep case failed: {proc.stdout}{proc.stderr}"
    assert out.exists()
    return out


@pytest.fixture(scope="session")
def ws_cli() -> Path:
    return require_cli()


@pytest.fixture(scope="session")
def case_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("cases")


@pytest.fixture(scope="session")
def sudden_start(case_dir) -> Path:
    return run_case(SUDDEN_START, case_dir / "sudden_start.h5")


@pytest.fixture(scope="session")
def aeroelastic_cases(tmp_path_factory):
    """A little study directory made of `wakesweep case` runs: no pitch at 10 and 15 m/s,
    with pitch at 10 and 15 m/s, and a vertical impulse of 2 m/s (paper Figs. 4, 5, 7)."""
    root = tmp_path_factory.mktemp("mini_study")
    (root / "cases").mkdir()
    specs = [("c0000", 10.0, "[x, z]", 0.0), ("c0001", 15.0, "[x, z]", 0.0),
             ("c0002", 10.0, "[x, z, alpha]", 0.0), ("c0003", 15.0, "[x, z, alpha]", 0.0),
             ("c0004", 10.0, "[x, z, alpha]", 2.0)]
    paths = [run_case(AEROELASTIC.format(u_inf=u, free=free, hz_dot=hz),
                      root / "cases" / f"{name}.h5") for name, u, free, hz in specs]
    for p in paths:  # keep only the .h5 files in cases/
        p.with_suffix(".yaml").unlink()
    return root, paths


def python_module(*args, cwd=None, timeout=120):
    """Run `python3 -m wakesweep ARGS` with this interpreter and the package on the path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(POSTPROCESS) + os.pathsep + env.get("PYTHONPATH", "")
    env["MPLBACKEND"] = "Agg"
    return subprocess.run([sys.executable, "-m", "wakesweep", *map(str, args)], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=timeout)


def assert_png(path: Path):
    """A real, non-blank PNG: signature, size, and pixels that are not all one colour."""
    import matplotlib.image as mpimg
    import numpy as np

    path = Path(path)
    assert path.exists(), f"{path} not written"
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    assert len(data) > 5000, f"{path} is suspiciously small ({len(data)} bytes)"
    img = mpimg.imread(path)
    assert img.shape[0] > 200 and img.shape[1] > 200
    assert float(np.std(img[..., :3])) > 0.01, f"{path} is blank"


def write_index(path, columns, units=None, flutter=None, flutter_units=None):
    """A study index in the netCDF-4 layout, by hand (h5py): dimension `case` without a
    variable, every column attached to it (text as variable-length strings, `units`
    attributes), and optionally group `flutter` on dimension `point`."""
    import h5py
    import numpy as np

    def table(grp, dim_name, cols, col_units):
        n = len(next(iter(cols.values())))
        dim = grp.create_dataset(dim_name, shape=(n,), dtype="f4")
        dim.make_scale(f"This is a netCDF dimension but not a netCDF variable. {n:10d}")
        for name, values in cols.items():
            values = np.asarray(values)
            if values.dtype.kind in "OUS":
                d = grp.create_dataset(name, data=values.astype(object),
                                       dtype=h5py.string_dtype())
            else:
                d = grp.create_dataset(name, data=values)
            d.dims[0].attach_scale(dim)
            if col_units and name in col_units:
                d.attrs["units"] = np.bytes_(col_units[name])

    with h5py.File(path, "w", track_order=True) as f:
        table(f, "case", columns, units)
        if flutter is not None:
            table(f.create_group("flutter", track_order=True), "point", flutter, flutter_units)
