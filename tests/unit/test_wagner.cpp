// Wagner's function (model/wagner.hpp): tables, the two exact evaluations against each other,
// its Laplace transform C(p)/p, and its known behaviour at s = 0 and s -> infinity.

#include "wakesweep/model/wagner.hpp"

#include "wakesweep/model/theodorsen.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace wakesweep::model;

TEST_CASE("Wagner function matches the table of references.md", "[wagner]") {
    // references.md, "Wagner function": exact and R. T. Jones rows to 5 decimals; tolerance
    // half a unit of the last digit (5e-6).
    struct Row {
        double s, exact, jones;
    };
    const Row rows[] = {
        {0.0, 0.5, 0.5},          {0.5, 0.55566, 0.55037},  {1.0, 0.60061, 0.59417},
        {2.0, 0.66929, 0.66550},  {5.0, 0.78820, 0.79383},  {10.0, 0.87504, 0.87864},
        {20.0, 0.93665, 0.93275}, {40.0, 0.97027, 0.97326}, {100.0, 0.98906, 0.99826}};
    for (const Row& r : rows) {
        INFO("s = " << r.s);
        CHECK(std::abs(wagner_phi(r.s) - r.exact) < 5e-6);
        CHECK(std::abs(wagner_phi_fourier(r.s) - r.exact) < 5e-6);
        CHECK(std::abs(wagner_phi_jones(r.s) - r.jones) < 5e-6);
    }
}

TEST_CASE("Branch-cut and Fourier evaluations of phi agree", "[wagner]") {
    // Two independent integrals of C (a real Laplace-inversion integral over the cut with I and
    // K of real argument; a Fourier sine integral of Re C(ik) with its asymptotic tail).
    // Measured agreement ~1e-16 for s <= 100; tolerance 1e-12.
    for (double s : {1e-3, 0.05, 0.3, 1.0, 3.0, 7.0, 15.0, 30.0, 60.0, 100.0}) {
        INFO("s = " << s);
        CHECK(std::abs(wagner_phi(s) - wagner_phi_fourier(s)) < 1e-12);
    }
}

TEST_CASE("Wagner function: start value, start slope, causality, slow approach to 1", "[wagner]") {
    // phi(0) = 1/2 (half the steady lift at once: C(inf) = 1/2); phi'(0) = 1/8 (the
    // initial value theorem on C(p) = 1/2 + 1/(8p) + ..., theodorsen.hpp); phi(s) ~ 1 - 1/s
    // (C(p) = 1 + p ln p + ... at small p; references.md). phi'(0) by a second-order one-sided
    // difference with h = 1e-4, tolerance 1e-6; s (1 - phi(s)) - 1 = O(ln s / s), measured
    // 0.0018 at s = 1e4, tolerance 0.005.
    CHECK(std::abs(wagner_phi(0.0) - 0.5) < 1e-13);
    CHECK(wagner_phi_fourier(0.0) == 0.5);
    CHECK(wagner_phi(-1.0) == 0.0);
    CHECK(wagner_phi_fourier(-1.0) == 0.0);
    CHECK(wagner_phi_jones(-1.0) == 0.0);
    const double h = 1e-4;
    const double slope =
        (-3.0 * wagner_phi(0.0) + 4.0 * wagner_phi(h) - wagner_phi(2.0 * h)) / (2.0 * h);
    CHECK(std::abs(slope - 0.125) < 1e-6);
    const double s = 1e4;
    CHECK(std::abs(s * (1.0 - wagner_phi(s)) - 1.0) < 0.005);
    // monotone rise
    double previous = wagner_phi(0.0);
    for (double t = 0.25; t < 200.0; t *= 1.5) {
        const double value = wagner_phi(t);
        CHECK(value > previous);
        previous = value;
    }
}

TEST_CASE("The Laplace transform of phi is C(p)/p", "[wagner]") {
    // p int_0^inf phi(s) e^{-ps} ds = C(p) for real p > 0 (phi is the indicial response of
    // the lift whose transfer function is C). Quadrature: 5-point Gauss-Legendre on panels
    // [0, 0.05], then doubling, up to s = 30/p (truncation e^{-30}); measured error 2.4e-8,
    // tolerance 1e-7. Jones' phi_J fails this by 0.9e-3 to 3.9e-3 (its transform is C_J/p).
    const double xg[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                          0.9061798459386640};
    const double wg[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                          0.4786286704993665, 0.2369268850561891};
    for (double p : {0.3, 1.0, 3.0}) {
        INFO("p = " << p);
        double sum = 0.0;
        double a = 0.0;
        for (double b = 0.05; a < 30.0 / p; a = b, b *= 2.0) {
            for (int j = 0; j < 5; ++j) {
                const double s = 0.5 * (a + b) + 0.5 * (b - a) * xg[j];
                sum += 0.5 * (b - a) * wg[j] * wagner_phi(s) * std::exp(-p * s);
            }
        }
        const double c = theodorsen_c_p(std::complex<double>(p, 0.0)).real();
        CHECK(std::abs(p * sum - c) < 1e-7);
        CHECK(std::abs(theodorsen_c_p(std::complex<double>(p, 0.0)).imag()) < 1e-15);
    }
}
