"""Shim: the Python package lives in postprocess/wakesweep. This directory lets
``python3 -m wakesweep ...`` and ``import wakesweep`` work from the repository root without
PYTHONPATH or an install (``pip install ./postprocess`` installs the real package)."""

import os as _os

__path__ = [_os.path.join(_os.path.dirname(_os.path.dirname(_os.path.abspath(__file__))),
                          "postprocess", "wakesweep")]
with open(_os.path.join(__path__[0], "__init__.py"), encoding="utf-8") as _f:
    exec(compile(_f.read(), _os.path.join(__path__[0], "__init__.py"), "exec"))
