"""Linear unsteady-aerodynamics references in plain numpy (no scipy): the exact Wagner
function, R. T. Jones' approximation of it, and Theodorsen's function C(k).

Bessel functions come from their integral representations, evaluated with quadratures that
converge exponentially for these analytic integrands (Abramowitz & Stegun 9.1.21, 9.1.22 (with
the Y integral split as in DLMF 10.9.7), 9.6.19, 9.6.24 / DLMF 10.32.3, 10.32.9).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

_GL_X, _GL_W = np.polynomial.legendre.leggauss(96)


def bessel_i(n: int, x: ArrayLike) -> np.ndarray:
    """Modified Bessel I_n(x), integer n, real 0 <= x <= ~700:
    I_n(x) = (1/pi) int_0^pi exp(x cos t) cos(n t) dt (A&S 9.6.19). The integrand is even and
    2 pi-periodic, so the trapezoidal rule on [0, pi] converges exponentially."""
    x = np.asarray(x, dtype=float)
    m = 160
    t = np.linspace(0.0, np.pi, m + 1)
    w = np.full(m + 1, np.pi / m)
    w[[0, -1]] *= 0.5
    vals = np.exp(np.multiply.outer(x, np.cos(t))) * np.cos(n * t)
    return vals @ w / np.pi


def bessel_k(n: int, x: ArrayLike) -> np.ndarray:
    """Modified Bessel K_n(x), integer n, real x > 0:
    K_n(x) = int_0^inf exp(-x cosh t) cosh(n t) dt (A&S 9.6.24). Even, analytic in the strip
    |Im t| < pi/2 and decaying double-exponentially: the trapezoidal rule with step h has an
    error of order exp(-pi^2/h); h = 0.05 is far below round-off."""
    x = np.asarray(x, dtype=float)
    h = 0.05
    t_max = np.arccosh(1.0 + 750.0 / max(float(np.min(x)), 1e-300)) if x.size else 1.0
    t = np.arange(0.0, t_max + h, h)
    w = np.full(t.shape, h)
    w[0] *= 0.5
    arg = np.multiply.outer(x, np.cosh(t))
    vals = np.exp(-np.minimum(arg, 800.0)) * np.cosh(n * t)
    return vals @ w


def bessel_j(n: int, x: ArrayLike) -> np.ndarray:
    """Bessel J_n(x), integer n, real x: (1/2pi) int_0^2pi cos(n t - x sin t) dt (A&S 9.1.21),
    trapezoidal rule over the full period (exponential convergence)."""
    x = np.asarray(x, dtype=float)
    m = 256 + int(2 * np.max(np.abs(x), initial=0.0))
    t = np.arange(m) * (2 * np.pi / m)
    return np.cos(n * t - np.multiply.outer(x, np.sin(t))).mean(axis=-1)


def bessel_y(n: int, x: ArrayLike) -> np.ndarray:
    """Bessel Y_n(x), integer n, real x > 0 (DLMF 10.9.7):
    Y_n(x) = (1/pi) int_0^pi sin(x sin t - n t) dt
             - (1/pi) int_0^inf (e^{n t} + (-1)^n e^{-n t}) exp(-x sinh t) dt,
    both by Gauss-Legendre (the second on [0, asinh(745/x)], split in panels)."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    out = np.empty_like(x)
    for i, xi in enumerate(x):
        panels = max(1, int(np.ceil(xi / 20.0)))
        edges = np.linspace(0.0, np.pi, panels + 1)
        first = 0.0
        for a, b in zip(edges[:-1], edges[1:]):
            t = 0.5 * (b - a) * _GL_X + 0.5 * (a + b)
            first += 0.5 * (b - a) * np.sum(_GL_W * np.sin(xi * np.sin(t) - n * t))
        t_end = np.arcsinh(745.0 / xi)
        edges = np.concatenate([[0.0], np.geomspace(1e-3, t_end, 24)])
        second = 0.0
        for a, b in zip(edges[:-1], edges[1:]):
            t = 0.5 * (b - a) * _GL_X + 0.5 * (a + b)
            f = (np.exp(n * t) + (-1) ** n * np.exp(-n * t)) * np.exp(-xi * np.sinh(t))
            second += 0.5 * (b - a) * np.sum(_GL_W * f)
        out[i] = (first - second) / np.pi
    return out.reshape(np.shape(np.asarray(x))) if np.ndim(x) else out[0]


def theodorsen(k: ArrayLike) -> np.ndarray:
    """Theodorsen's function C(k) = F + iG = H1(2)(k) / (H1(2)(k) + i H0(2)(k)), k = omega b/U
    (b the semichord), H(2)_n = J_n - i Y_n; equal to K1(ik) / (K0(ik) + K1(ik))."""
    k = np.atleast_1d(np.asarray(k, dtype=float))
    h0 = bessel_j(0, k) - 1j * bessel_y(0, k)
    h1 = bessel_j(1, k) - 1j * bessel_y(1, k)
    c = h1 / (h1 + 1j * h0)
    return c if np.ndim(k) and c.size > 1 else c.reshape(np.shape(k))


def wagner_exact(s: ArrayLike) -> np.ndarray:
    """The exact Wagner function phi(s), s = 2Ut/l the distance travelled in semichords.

    phi is the inverse Laplace transform of C(p)/p with C(p) = K1(p)/(K0(p) + K1(p))
    (Theodorsen's function continued to p = i k). C is analytic off the negative real axis; the
    pole at p = 0 gives 1 and the branch cut, with K_n(x e^{+-i pi}) = (-1)^n K_n(x) -+ i pi
    I_n(x) and the Wronskian I0 K1 + I1 K0 = 1/x, gives Garrick's real integral

        phi(s) = 1 - int_0^inf exp(-x s) / (x^2 [(K1(x) - K0(x))^2 + pi^2 (I0(x) + I1(x))^2]) dx,

    evaluated with x = e^u and the trapezoidal rule in u (exponential convergence). Gives
    phi(0) = 1/2 and the tabulated values (references.md) to 1e-5. Valid for s >= 0.
    """
    s = np.asarray(s, dtype=float)
    if np.any(s < 0):
        raise ValueError("the Wagner function is defined for s >= 0")
    du = 0.02
    u = np.arange(-40.0, np.log(60.0) + du, du)
    x = np.exp(u)
    k0, k1 = bessel_k(0, x), bessel_k(1, x)
    i0, i1 = bessel_i(0, x), bessel_i(1, x)
    g = 1.0 / ((x * (k1 - k0)) ** 2 + (np.pi * x * (i0 + i1)) ** 2)
    kernel = np.exp(-np.multiply.outer(s, x)) * (g * x * du)
    return 1.0 - kernel.sum(axis=-1)


def wagner_jones(s: ArrayLike) -> np.ndarray:
    """R. T. Jones' approximation phi(s) ~ 1 - 0.165 exp(-0.0455 s) - 0.335 exp(-0.3 s)."""
    s = np.asarray(s, dtype=float)
    return 1.0 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


# Tabulated exact values (references.md, "Wagner function"), s -> phi(s).
WAGNER_TABLE = {0.0: 0.5, 0.5: 0.55566, 1.0: 0.60061, 2.0: 0.66929, 5.0: 0.78820,
                10.0: 0.87504, 20.0: 0.93665, 40.0: 0.97027, 100.0: 0.98906}
