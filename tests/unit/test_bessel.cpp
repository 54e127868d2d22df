// Modified Bessel functions K0, K1 of complex argument (model/bessel.hpp), checked against
// tabulated values, a quadrature of their integral representation, the Wronskian, the
// analytic continuation formula and the agreement of the three methods at the seams.

#include "wakesweep/model/bessel.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

using wakesweep::model::bessel_i01;
using wakesweep::model::bessel_k0;
using wakesweep::model::bessel_k01;
using wakesweep::model::bessel_k1;
using cd = std::complex<double>;

namespace {

double rel_err(cd value, cd reference) {
    return std::abs(value - reference) / std::abs(reference);
}

// K_nu(z) = int_0^inf exp(-z cosh t) cosh(nu t) dt, Re z > 0 (A&S 9.6.24), by the trapezoidal
// rule, which converges geometrically for this analytic, doubly exponentially decaying
// integrand (step h = 1e-3 resolves the phase Im z cosh t for the points used below).
cd k_by_quadrature(int nu, cd z) {
    const double h = 1e-3;
    cd sum = 0.5 * std::exp(-z);
    for (int j = 1;; ++j) {
        const double t = j * h;
        const cd term = std::exp(-z * std::cosh(t)) * std::cosh(nu * t);
        sum += term;
        if (std::abs(term) < 1e-19 && t > 1.0) break;
    }
    return h * sum;
}

} // namespace

TEST_CASE("K0, K1 at real arguments match A&S Table 9.8", "[bessel]") {
    // K0(1), K1(1), K0(2), K1(2): A&S Table 9.8 (10 digits) extended to 17 digits with mpmath
    // 1.2.1 at 25 digits. Tolerance 1e-15 relative (series region, |z| <= 2).
    CHECK(rel_err(bessel_k0(1.0), 0.42102443824070833) < 1e-15);
    CHECK(rel_err(bessel_k1(1.0), 0.60190723019723458) < 1e-15);
    CHECK(rel_err(bessel_k0(2.0), 0.11389387274953344) < 2e-15);
    CHECK(rel_err(bessel_k1(2.0), 0.13986588181652243) < 2e-15);
}

TEST_CASE("K0, K1 on the imaginary axis match J and Y (A&S 9.6.4, Table 9.1)", "[bessel]") {
    // A&S 9.6.4: K0(ix) = -(pi/2)(Y0(x) + i J0(x)), K1(ix) = -(pi/2)(J1(x) - i Y1(x)).
    // J, Y: A&S Table 9.1 (10 digits) extended with mpmath 1.2.1 at 25 digits. x = 1 and 3 are
    // in the series region, 5 and 10 in the CF2 region, 20 in the asymptotic region.
    // Tolerance 1e-14 relative (the target accuracy of bessel.hpp).
    struct Row {
        double x, j0, y0, j1, y1;
    };
    const Row rows[] = {
        {1.0, 0.765197686557966551, 0.088256964215676958, 0.440050585744933516,
         -0.781212821300288717},
        {3.0, -0.260051954901933438, 0.376850010012790382, 0.339058958525936459,
         0.324674424791799978},
        {5.0, -0.177596771314338304, -0.30851762524903378, -0.327579137591465222,
         0.147863143391226845},
        {10.0, -0.245935764451348335, 0.0556711672835993914, 0.0434727461688614367,
         0.249015424206953884},
        {20.0, 0.167024664340583155, 0.0626405968093838312, 0.0668331241758500456,
         -0.165511614362521296},
    };
    const double half_pi = 0.5 * std::numbers::pi;
    for (const Row& r : rows) {
        INFO("x = " << r.x);
        const auto k = bessel_k01(cd(0.0, r.x));
        CHECK(rel_err(k.k0, -half_pi * cd(r.y0, r.j0)) < 1e-14);
        CHECK(rel_err(k.k1, -half_pi * cd(r.j1, -r.y1)) < 1e-14);
    }
}

TEST_CASE("K0, K1 in the right half plane match a quadrature of A&S 9.6.24", "[bessel]") {
    // Second method: trapezoidal quadrature of the integral representation (k_by_quadrature).
    // Points in each region: series, CF2 (two), asymptotic. Tolerance 1e-13 relative (the
    // quadrature itself is good to about 1e-15 here; summation of ~1e4 terms costs a little).
    const cd points[] = {cd(0.3, 1.2), cd(2.0, 3.0), cd(5.0, -5.0), cd(1.0, 7.0), cd(10.0, 15.0)};
    for (const cd z : points) {
        INFO("z = " << z);
        const auto k = bessel_k01(z);
        CHECK(rel_err(k.k0, k_by_quadrature(0, z)) < 1e-13);
        CHECK(rel_err(k.k1, k_by_quadrature(1, z)) < 1e-13);
    }
}

TEST_CASE("Wronskian I0 K1 + I1 K0 = 1/z (A&S 9.6.15)", "[bessel]") {
    // Holds on the whole principal branch. |z| <= 8 keeps the series for I accurate to ~1e-13
    // near the imaginary axis (its error grows like exp(|z| - |Re z|)); tolerance 1e-12 of the
    // size of the two products.
    const cd points[] = {cd(0.01, 0.0), cd(0.5, 0.5),  cd(0.0, 1.0),  cd(2.5, 0.0),
                         cd(3.0, 4.0),  cd(0.0, 8.0),  cd(-0.2, 3.0), cd(-0.5, 6.0),
                         cd(-2.0, 2.0), cd(6.0, -3.0), cd(0.1, -5.0)};
    for (const cd z : points) {
        INFO("z = " << z);
        const auto k = bessel_k01(z);
        const auto i = bessel_i01(z);
        const cd w = i.i0 * k.k1 + i.i1 * k.k0;
        const double scale = std::abs(i.i0 * k.k1) + std::abs(i.i1 * k.k0);
        CHECK(std::abs(w - 1.0 / z) < 1e-12 * scale);
    }
}

TEST_CASE("K0, K1 in the left half plane match the continuation A&S 9.6.31", "[bessel]") {
    // A&S 9.6.31 with m = 1: K0(w e^{i pi}) = K0(w) - i pi I0(w),
    // K1(w e^{i pi}) = -K1(w) - i pi I1(w), w = -z in the right half plane (Im z > 0).
    // This is the region of decaying modes of the p method. Tolerance 1e-13 relative (I from
    // its series, |w| <= 6).
    const cd points[] = {cd(-0.3, 2.0), cd(-0.5, 3.0), cd(-1.0, 6.0), cd(-2.0, 2.5),
                         cd(-0.05, 4.5)};
    const double pi = std::numbers::pi;
    for (const cd z : points) {
        INFO("z = " << z);
        const cd w = -z;
        const auto kw = bessel_k01(w);
        const auto iw = bessel_i01(w);
        const auto k = bessel_k01(z);
        CHECK(rel_err(k.k0, kw.k0 - cd(0.0, pi) * iw.i0) < 1e-13);
        CHECK(rel_err(k.k1, -kw.k1 - cd(0.0, pi) * iw.i1) < 1e-13);
    }
}

TEST_CASE("The three methods agree across their seams", "[bessel]") {
    // Series | CF2 at |z| = 2 and on |z| + Re z = 3.5; CF2 | asymptotic at |z| = 17. Each
    // method alone is good to ~4e-15 there (measured against mpmath), so the two sides of a
    // seam must agree to 2e-14 relative: a jump would show a wrong branch or normalisation.
    const double eps = 1e-9;
    auto check_seam = [&](cd inside, cd outside) {
        INFO("inside " << inside << " outside " << outside);
        const auto a = bessel_k01(inside);
        const auto b = bessel_k01(outside);
        // Across the seam the change must be the derivative times the step, K0' = -K1 and
        // K1' = -K0 - K1/z (A&S 9.6.27); the Taylor remainder is ~1e-18 relative.
        const cd dz = outside - inside;
        CHECK(std::abs((b.k0 - a.k0) + a.k1 * dz) < 2e-14 * std::abs(a.k0));
        CHECK(std::abs((b.k1 - a.k1) + (a.k0 + a.k1 / inside) * dz) < 2e-14 * std::abs(a.k1));
    };
    for (double deg : {-120.0, -60.0, 0.0, 45.0, 80.0}) {
        const cd u = std::polar(1.0, deg * std::numbers::pi / 180.0);
        check_seam(2.0 * (1.0 - eps) * u, 2.0 * (1.0 + eps) * u);
        check_seam(17.0 * (1.0 - eps) * u, 17.0 * (1.0 + eps) * u);
    }
    // |z| + Re z = 3.5 at arg z = 100 deg: r (1 + cos) = 3.5
    const double th = 100.0 * std::numbers::pi / 180.0;
    const double r = 3.5 / (1.0 + std::cos(th));
    check_seam(std::polar(r * (1.0 - eps), th), std::polar(r * (1.0 + eps), th));
}

TEST_CASE("K0, K1 obey conjugate symmetry and behave at small z", "[bessel]") {
    // K(conj z) = conj K(z) (real on the positive axis), to round-off. Small z: the first two
    // terms of A&S 9.6.13 and 9.6.11, K0 = -(L + gamma)(1 + z^2/4) + z^2/4 + O(z^4 L) and
    // K1 = 1/z + (z/2)(L + gamma - 1/2) + O(z^3 L), L = ln(z/2): at |z| = 1e-4 the remainders
    // are ~1e-16 relative, tolerance 1e-15.
    const cd z(1.3, 2.7);
    CHECK(rel_err(bessel_k0(std::conj(z)), std::conj(bessel_k0(z))) < 1e-15);
    CHECK(rel_err(bessel_k1(std::conj(z)), std::conj(bessel_k1(z))) < 1e-15);
    const double gamma = 0.57721566490153286;
    for (const cd small : {cd(0.0, 1e-4), cd(1e-4, 0.0), cd(-0.7e-4, 0.7e-4)}) {
        INFO("z = " << small);
        const cd log_half = std::log(0.5 * small);
        const cd t = 0.25 * small * small;
        CHECK(rel_err(bessel_k0(small), -(log_half + gamma) * (1.0 + t) + t) < 1e-15);
        CHECK(rel_err(bessel_k1(small), 1.0 / small + 0.5 * small * (log_half + gamma - 0.5)) <
              1e-15);
    }
}
