// The conformal map of paper Eq. 11 and its inverse, edges, derivatives and rates.
#include "wakesweep/model/conformal_map.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace wakesweep::model;

TEST_CASE("map and inverse are consistent outside the circle", "[map]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const ConformalMap m{1.7, 0.6, cplx(0.3, -0.2), 0.4};
    for (int i = 0; i < 1000; ++i) {
        const cplx zeta = std::polar(m.R * (1.0 + 1e-6 + 3.0 * std::abs(u(rng))), 3.2 * u(rng));
        const cplx back = m.to_circle(m.to_physical(zeta));
        REQUIRE(std::abs(back - zeta) <= 1e-12 * std::abs(zeta));
    }
}

TEST_CASE("edges, chord and derivatives of the map", "[map]") {
    const double l = 2.0, alpha = 0.3;
    const ConformalMap m{l, 1.0, cplx(1.0, 0.5), alpha};
    // trailing edge x+ = H + (l/2) conj(chi), leading edge x- = H - (l/2) conj(chi) (Eq. 11)
    const cplx chib(std::cos(alpha), -std::sin(alpha));
    CHECK(std::abs(m.trailing_edge() - (m.H + 0.5 * l * chib)) < 1e-14);
    CHECK(std::abs(m.leading_edge() - (m.H - 0.5 * l * chib)) < 1e-14);
    CHECK(std::abs(m.leading_edge() - m.trailing_edge()) == Approx(l));
    // nose up: the leading edge is above the trailing edge for alpha > 0
    CHECK(m.leading_edge().imag() > m.trailing_edge().imag());
    // x' by central differences, and the Routh factor x''/x'
    const cplx z(1.3, 0.8), h(1e-5, 0.0);
    const cplx fd = (m.to_physical(z + h) - m.to_physical(z - h)) / (2.0 * h);
    CHECK(std::abs(fd - m.dx_dzeta(z)) < 1e-9);
    const cplx fd2 = (m.dx_dzeta(z + h) - m.dx_dzeta(z - h)) / (2.0 * h);
    CHECK(std::abs(fd2 / m.dx_dzeta(z) - ConformalMap::d2x_over_dx(z, m.R)) < 1e-8);
    // plate axes (Eq. 12): tau towards the leading edge, n the upper normal
    CHECK(std::abs(plate_tau(alpha) - (m.leading_edge() - m.trailing_edge()) / l) < 1e-14);
    CHECK(std::abs(plate_normal(alpha) - cplx(0, 1) * plate_tau(alpha) * -1.0) < 1e-14);
}

TEST_CASE("circle-plane rate of a moving point under the moving map", "[map]") {
    const double l = 1.0;
    ConformalMap m0{l, 0.25, cplx(0.0, 0.1), 0.2};
    const cplx H_dot(0.3, -1.1), x_dot(12.0, 0.7);
    const double alpha_dot = 2.5, dt = 1e-6;
    const cplx zeta(0.4, 0.3), x = m0.to_physical(zeta);
    ConformalMap m1 = m0, mm = m0;
    m1.H += H_dot * dt, m1.alpha += alpha_dot * dt;
    mm.H -= H_dot * dt, mm.alpha -= alpha_dot * dt;
    const cplx fd = (m1.to_circle(x + x_dot * dt) - mm.to_circle(x - x_dot * dt)) / (2.0 * dt);
    CHECK(std::abs(fd - m0.zeta_rate(zeta, x_dot, H_dot, alpha_dot)) < 1e-7);
    // a point fixed on the circle moves with point_velocity
    const cplx pv = (m1.to_physical(zeta) - mm.to_physical(zeta)) / (2.0 * dt);
    CHECK(std::abs(pv - m0.point_velocity(zeta, H_dot, alpha_dot)) < 1e-7);
}
