// Theodorsen's function and harmonic flat-plate loads (model/theodorsen.hpp).

#include "wakesweep/model/theodorsen.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

using namespace wakesweep::model;
using cd = std::complex<double>;

namespace {
constexpr double k_pi = std::numbers::pi;
constexpr double k_gamma = 0.57721566490153286;
} // namespace

TEST_CASE("C(k) matches the table of references.md", "[theodorsen]") {
    // references.md, "Theodorsen's function": F and G to 4 decimals; tolerance half a unit of
    // the last digit (5e-5).
    struct Row {
        double k, f, g;
    };
    const Row rows[] = {{0.05, 0.9090, -0.1306}, {0.1, 0.8319, -0.1723}, {0.2, 0.7276, -0.1886},
                        {0.5, 0.5979, -0.1507},  {1.0, 0.5394, -0.1003}, {2.0, 0.5130, -0.0577}};
    for (const Row& r : rows) {
        INFO("k = " << r.k);
        const cd c = theodorsen_c(r.k);
        CHECK(std::abs(c.real() - r.f) < 5e-5);
        CHECK(std::abs(c.imag() - r.g) < 5e-5);
    }
}

TEST_CASE("C(k) limits: 1 at k -> 0 and 1/2 at k -> infinity, with their rates", "[theodorsen]") {
    // Small p from A&S 9.6.8/9.6.9 (K0 ~ -ln(p/2) - gamma, K1 ~ 1/p): C = 1/(1 + p K0)
    // = 1 + p (ln(p/2) + gamma) + O(p^2 ln^2 p); at k = 1e-4 the remainder is ~1e-6.
    CHECK(theodorsen_c(0.0) == cd(1.0, 0.0));
    for (double k : {1e-4, 1e-6}) {
        const cd p(0.0, k);
        const cd expected = 1.0 + p * (std::log(0.5 * p) + k_gamma);
        CHECK(std::abs(theodorsen_c(k) - expected) < 2.0 * std::pow(k * std::log(k), 2));
    }
    // Large p from A&S 9.7.2: K1/K0 ~ (1 + 3/(8p) - 15/(128p^2)) / (1 - 1/(8p) + 9/(128p^2)), so
    // C = 1/2 + 1/(8p) - 1/(16p^2) + O(p^-3): at k = 1e3 the remainder is ~1e-10.
    for (double k : {1e3, 1e5}) {
        const cd p(0.0, k);
        const cd expected = 0.5 + 1.0 / (8.0 * p) - 1.0 / (16.0 * p * p);
        CHECK(std::abs(theodorsen_c(k) - expected) < 1.0 / (k * k * k));
    }
}

TEST_CASE("C(p) continues C(k) and obeys conjugate symmetry", "[theodorsen]") {
    // C(ik) from the complex-argument function equals C(k) exactly; C(-k) = conj C(k) (real
    // motion); C(conj p) = conj C(p). Round-off tolerances.
    for (double k : {0.01, 0.3, 2.5, 40.0}) {
        CHECK(std::abs(theodorsen_c_p(cd(0.0, k)) - theodorsen_c(k)) < 1e-15);
        CHECK(std::abs(theodorsen_c(-k) - std::conj(theodorsen_c(k))) < 1e-15);
    }
    const cd p(-0.08, 0.45);
    CHECK(std::abs(theodorsen_c_p(std::conj(p)) - std::conj(theodorsen_c_p(p))) < 1e-15);
}

TEST_CASE("dC/dp matches a central difference", "[theodorsen]") {
    // Central difference with step 1e-5 |p|: truncation ~1e-10, round-off ~1e-11, relative
    // tolerance 1e-8. Points in the right and (decaying motion) left half plane.
    for (const cd p : {cd(0.0, 0.3), cd(0.05, 1.2), cd(-0.1, 0.5), cd(-0.4, 3.0), cd(0.2, 25.0)}) {
        INFO("p = " << p);
        const cd h = 1e-5 * std::abs(p);
        for (LiftDeficiency kind : {LiftDeficiency::theodorsen, LiftDeficiency::jones}) {
            const auto vd = lift_deficiency(kind, p);
            const cd fd =
                (lift_deficiency(kind, p + h).value - lift_deficiency(kind, p - h).value) /
                (2.0 * h);
            CHECK(std::abs(vd.derivative - fd) < 1e-8 * std::abs(vd.derivative));
            const cd direct = kind == LiftDeficiency::jones ? jones_c_p(p) : theodorsen_c_p(p);
            CHECK(std::abs(vd.value - direct) < 1e-15);
        }
    }
}

TEST_CASE("Jones' C_J is the transform of his Wagner function and close to C", "[theodorsen]") {
    // C_J(p) = p L[phi_J](p) with phi_J = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}: C_J(0) = 1,
    // C_J(inf) = 1/2 exactly. Jones' fit of C is good to about 0.01 over the whole k range
    // (measured max |C_J - C| = 0.0145 at k ~ 0.40, tolerance 0.02): a sign or coefficient
    // error would show here.
    CHECK(std::abs(jones_c(0.0) - 1.0) < 1e-15);
    CHECK(std::abs(jones_c(1e12) - 0.5) < 1e-12);
    double worst = 0.0;
    for (double k = 1e-3; k < 100.0; k *= 1.05)
        worst = std::max(worst, std::abs(jones_c(k) - theodorsen_c(k)));
    CHECK(worst < 0.02);
    CHECK(worst > 1e-3); // it is an approximation, not the function itself
}

TEST_CASE("Theodorsen loads: quasi-steady, added-mass and quarter-chord limits", "[theodorsen]") {
    const double rho = 1.225, u = 20.0, l = 0.8, b = 0.5 * l;
    SECTION("quasi-steady pitch: lift slope 2 pi at the quarter chord") {
        // k -> 0, C -> 1: L = 2 pi (rho U^2 / 2) l alpha (thin-airfoil theory), acting at the
        // quarter chord, so M_mid = L l/4. At k = 1e-7 the corrections are O(k ln k) ~ 1e-6.
        const double omega = 1e-7 * u / b;
        const cd alpha(0.01, 0.0);
        const auto loads = theodorsen_loads(0.0, alpha, omega, u, l, rho);
        const double lift_qs = k_pi * rho * u * u * l * alpha.real();
        CHECK(std::abs(loads.lift - lift_qs) < 1e-5 * lift_qs);
        CHECK(std::abs(loads.moment - lift_qs * l / 4.0) < 1e-5 * lift_qs * l);
    }
    SECTION("slow plunge is pure damping") {
        // k -> 0: L = -2 pi rho U b h' (the quasi-steady angle -h'/U), no in-phase part.
        const double omega = 1e-6 * u / b;
        const cd h(0.05, 0.0);
        const auto loads = theodorsen_loads(h, 0.0, omega, u, l, rho);
        const cd expected = -2.0 * k_pi * rho * u * b * cd(0.0, omega) * h;
        CHECK(std::abs(loads.lift - expected) < 1e-4 * std::abs(expected));
    }
    SECTION("fast motion is added mass and added inertia") {
        // k -> infinity: L -> -pi rho b^2 h'' = pi rho b^2 omega^2 h, M -> pi rho b^4/8 omega^2
        // alpha (model.md, Eq. 28: pi rho l^2/4 and pi rho l^4/128); the circulatory and
        // velocity terms are O(1/k) relative: k = 1e6, tolerance 1e-5.
        const double omega = 1e6 * u / b;
        const auto plunge = theodorsen_loads(cd(0.01, 0.0), 0.0, omega, u, l, rho);
        CHECK(std::abs(plunge.lift - k_pi * rho * l * l / 4.0 * omega * omega * 0.01) <
              1e-5 * std::abs(plunge.lift));
        const auto pitch = theodorsen_loads(0.0, cd(0.0, 0.02), omega, u, l, rho);
        CHECK(std::abs(pitch.moment - k_pi * rho * std::pow(l, 4) / 128.0 * omega * omega *
                                          cd(0.0, 0.02)) < 1e-5 * std::abs(pitch.moment));
    }
    SECTION("the moment about the quarter chord does not depend on C") {
        // The circulatory lift acts at the quarter chord (Theodorsen's (a + 1/2) factor), so
        // M_quarter = M_mid - L b/2 is the same for any C. Round-off tolerance.
        const cd h(0.02, -0.01), alpha(0.03, 0.04);
        const double omega = 0.7 * u / b;
        const auto one = theodorsen_loads(h, alpha, omega, u, l, rho, cd(1.0, 0.0));
        const auto other = theodorsen_loads(h, alpha, omega, u, l, rho, cd(0.3, -0.4));
        const cd m_one = one.moment - one.lift * b / 2.0;
        const cd m_other = other.moment - other.lift * b / 2.0;
        CHECK(std::abs(m_one - m_other) < 1e-12 * std::abs(m_one));
        CHECK(std::abs(one.lift - other.lift) > 1e-3 * std::abs(one.lift)); // C does matter
    }
    SECTION("the default overload uses C(k)") {
        const cd h(0.02, 0.0), alpha(0.0, 0.01);
        const double omega = 0.4 * u / b;
        const auto a = theodorsen_loads(h, alpha, omega, u, l, rho);
        const auto c = theodorsen_loads(h, alpha, omega, u, l, rho, theodorsen_c(0.4));
        CHECK(std::abs(a.lift - c.lift) < 1e-14 * std::abs(a.lift));
        CHECK(std::abs(a.moment - c.moment) < 1e-14 * std::abs(a.moment));
    }
}

TEST_CASE("A plunging plate always loses energy to the flow", "[theodorsen]") {
    // Mean power into the plate (1/2) Re(L conj(h')) = -2 pi rho U b omega^2 F(k) |h|^2 < 0
    // for all k since F > 0: checks the phase of the circulatory term against the closed form.
    const double rho = 1.0, u = 10.0, l = 1.0, b = 0.5;
    for (double k : {0.01, 0.1, 0.5, 1.0, 3.0, 10.0}) {
        const double omega = k * u / b;
        const cd h(0.1, 0.0);
        const auto loads = theodorsen_loads(h, 0.0, omega, u, l, rho);
        const double power = 0.5 * (loads.lift * std::conj(cd(0.0, omega) * h)).real();
        const double expected =
            -2.0 * k_pi * rho * u * b * omega * omega * theodorsen_c(k).real() * std::norm(h) / 2.0;
        CHECK(power < 0.0);
        CHECK(std::abs(power - expected) < 1e-12 * std::abs(expected));
    }
}
