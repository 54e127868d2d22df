"""The numpy references of wakesweep.theory against published values
(/work/shared/notes/references.md, tables "Wagner function" and "Theodorsen's function")."""

import numpy as np
import pytest

from wakesweep import theory

# references.md, Wagner table, row "exact" (5 decimals) and row "R. T. Jones".
S = np.array([0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0, 100.0])
EXACT = np.array([0.5, 0.55566, 0.60061, 0.66929, 0.78820, 0.87504, 0.93665, 0.97027, 0.98906])
JONES = np.array([0.5, 0.55037, 0.59417, 0.66550, 0.79383, 0.87864, 0.93275, 0.97326, 0.99826])


def test_wagner_exact_matches_the_table():
    # Table values are rounded to 5 decimals: allow half a unit of the last digit plus 1e-6.
    np.testing.assert_allclose(theory.wagner_exact(S), EXACT, rtol=0, atol=6e-6)
    assert dict(zip(S, EXACT)) == pytest.approx(theory.WAGNER_TABLE)


def test_wagner_exact_limits():
    # phi(0+) = 1/2 and slope 1/8 at s = 0; 1 - phi ~ 1/s for large s (references.md).
    assert theory.wagner_exact(0.0) == pytest.approx(0.5, abs=1e-12)
    h = 1e-4
    assert (theory.wagner_exact(h) - 0.5) / h == pytest.approx(0.125, rel=1e-3)
    s = 2000.0
    assert s * (1.0 - theory.wagner_exact(s)) == pytest.approx(1.0, rel=0.01)
    # monotonic growth towards 1
    phi = theory.wagner_exact(np.linspace(0.0, 50.0, 201))
    assert np.all(np.diff(phi) > 0) and phi[-1] < 1.0
    with pytest.raises(ValueError):
        theory.wagner_exact(-1.0)


def test_jones_approximation_matches_its_table_row():
    np.testing.assert_allclose(theory.wagner_jones(S), JONES, rtol=0, atol=6e-6)


def test_theodorsen_matches_the_table():
    # references.md: C(k) = F + iG to 4 decimals.
    k = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
    F = [0.9090, 0.8319, 0.7276, 0.5979, 0.5394, 0.5130]
    G = [-0.1306, -0.1723, -0.1886, -0.1507, -0.1003, -0.0577]
    c = theory.theodorsen(k)
    np.testing.assert_allclose(c.real, F, atol=6e-5)
    np.testing.assert_allclose(c.imag, G, atol=6e-5)


def test_bessel_wronskian():
    # I0(x) K1(x) + I1(x) K0(x) = 1/x (DLMF 10.28.2): checks I and K independently of any table.
    x = np.array([1e-6, 1e-2, 0.3, 1.0, 3.0, 10.0, 30.0])
    w = theory.bessel_i(0, x) * theory.bessel_k(1, x) + theory.bessel_i(1, x) * theory.bessel_k(0, x)
    np.testing.assert_allclose(x * w, 1.0, rtol=1e-12)


def test_bessel_against_scipy_when_present():
    special = pytest.importorskip("scipy.special", reason="scipy not installed (optional check)")
    x = np.array([1e-3, 0.1, 1.0, 5.0, 20.0])
    for n in (0, 1):
        np.testing.assert_allclose(theory.bessel_i(n, x), special.iv(n, x), rtol=1e-12)
        np.testing.assert_allclose(theory.bessel_k(n, x), special.kn(n, x), rtol=1e-12)
        np.testing.assert_allclose(theory.bessel_j(n, x), special.jv(n, x), atol=1e-13)
        np.testing.assert_allclose(theory.bessel_y(n, x), special.yv(n, x), rtol=1e-8, atol=1e-12)
