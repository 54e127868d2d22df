// Structural nonlinearities and the describing function (model/describing_function.hpp).
// References: the describing functions of Lee, Price & Wong (Prog. Aerosp. Sci. 35 (1999)
// 205-334, sec. 4), checked here against their definition N(A) = (1/(pi A)) int_0^{2 pi}
// f(A sin t) sin t dt by an independent quadrature; the limit-cycle amplitudes against a
// closed-form inversion and an independent bisection; the static equilibria against the
// closed forms of docs/model.md (references.md, "Limit-cycle references").
#include "wakesweep/model/describing_function.hpp"
#include "wakesweep/model/flutter.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace wakesweep::model;

namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_deg = k_pi / 180.0;

// N(A) by the composite midpoint rule on 200 000 points (the kinks of freeplay cost accuracy
// O(h^2) only at the corners: error < 1e-9 here).
double fourier_n(const PitchNonlinearSpec& p, double a) {
    constexpr int n = 200000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
        const double t = 2.0 * k_pi * (i + 0.5) / n;
        sum += pitch_restoring(p, a * std::sin(t)) * std::sin(t);
    }
    return sum * (2.0 * k_pi / n) / (k_pi * a);
}

CaseSpec seed_case() {
    CaseSpec c; // the seed section: sigma 0.1, mu 0.05, f 2.5 / 5 Hz, chord 1
    c.motion.type = MotionType::aeroelastic;
    c.section.equilibrium.alpha_deg = 0.0;
    return c;
}

} // namespace

TEST_CASE("spring laws: zero coefficients are the linear spring exactly, slopes",
          "[unit][nonlinear]") {
    const PitchNonlinearSpec zero;
    for (double da : {-0.7, -1e-3, 0.0, 2e-5, 0.3})
        CHECK(pitch_restoring(zero, da) == da); // bit for bit
    CHECK(is_linear(NonlinearSpec{}));
    PitchNonlinearSpec p;
    p.cubic = 7.0, p.quintic = -3.0, p.freeplay_deg = 0.5, p.offset_deg = 0.2;
    CHECK_FALSE(is_linear(p));
    // freeplay: no stiffness inside [offset - delta, offset + delta], cubic and quintic add
    const double da = 0.25 * k_deg;
    CHECK(pitch_restoring(p, da) == Approx(7.0 * std::pow(da, 3) - 3.0 * std::pow(da, 5)));
    const double out = 1.3 * k_deg;
    CHECK(pitch_restoring(p, out) ==
          Approx(out - 0.7 * k_deg + 7.0 * std::pow(out, 3) - 3.0 * std::pow(out, 5)));
    const double below = -1.3 * k_deg;
    CHECK(pitch_restoring(p, below) ==
          Approx(below + 0.3 * k_deg + 7.0 * std::pow(below, 3) - 3.0 * std::pow(below, 5)));
    for (double x : {-0.4, -0.01, 0.003, 0.2}) { // tangent = central difference away from kinks
        const double h = 1e-6;
        CHECK(pitch_tangent_stiffness(p, x) ==
              Approx((pitch_restoring(p, x + h) - pitch_restoring(p, x - h)) / (2 * h))
                  .epsilon(1e-6));
    }
    PlungeNonlinearSpec z;
    z.cubic = 4.0;
    CHECK(plunge_restoring(z, 0.1, 2.0) == Approx(0.1 + 4.0 * 1e-3 / 4.0));
    CHECK(plunge_tangent_stiffness(z, 0.1, 2.0) == Approx(1.0 + 3.0 * 4.0 * 0.01 / 4.0));
}

TEST_CASE("describing functions equal their Fourier definition: cubic, quintic, freeplay, sums",
          "[unit][nonlinear]") {
    // Closed forms (Lee, Price & Wong 1999): cubic 1 + 3/4 beta A^2, quintic + 5/8 gamma A^4,
    // freeplay 1 - (2/pi)(asin(d/A) + (d/A) sqrt(1 - d^2/A^2)); tolerance 1e-8 (quadrature).
    PitchNonlinearSpec cubic;
    cubic.cubic = 12.0;
    PitchNonlinearSpec quintic;
    quintic.quintic = -40.0;
    PitchNonlinearSpec freeplay;
    freeplay.freeplay_deg = 0.8;
    PitchNonlinearSpec all;
    all.cubic = 12.0, all.quintic = -40.0, all.freeplay_deg = 0.8;
    for (double a_deg : {1.0, 3.0, 9.0}) {
        const double a = a_deg * k_deg;
        CHECK(pitch_describing_function(cubic, a) == Approx(1.0 + 0.75 * 12.0 * a * a));
        CHECK(pitch_describing_function(quintic, a) == Approx(1.0 - 0.625 * 40.0 * std::pow(a, 4)));
        for (const PitchNonlinearSpec* p : {&cubic, &quintic, &freeplay, &all})
            CHECK(std::abs(pitch_describing_function(*p, a) - fourier_n(*p, a)) < 1e-8);
    }
    CHECK(freeplay_describing_function(0.01, 0.005) == 0.0);
    CHECK(freeplay_describing_function(0.01, 0.01) == 0.0);
    CHECK(freeplay_describing_function(0.01, 1e6) == Approx(1.0).epsilon(1e-7));
    PitchNonlinearSpec offset = freeplay;
    offset.offset_deg = 0.3; // a biased cycle: not modelled
    CHECK(std::isnan(pitch_describing_function(offset, 0.05)));
}

TEST_CASE("static equilibria: linear, hardening cubic past divergence, freeplay",
          "[unit][nonlinear]") {
    CaseSpec c = seed_case();
    const double u_d = linear_results(c).divergence_speed; // 24.8365 m/s (references.md)
    REQUIRE(u_d == Approx(24.8365).epsilon(1e-5));
    // linear spring: rest below U_D, none past it
    StaticEquilibrium eq = static_equilibrium(c, 0.9 * u_d);
    CHECK(eq.exists);
    CHECK(eq.alpha == 0.0);
    CHECK_FALSE(static_equilibrium(c, 1.1 * u_d).exists);
    // cubic beta: past U_D the rest state is a saddle and +-sqrt(((U/U_D)^2 - 1)/beta) are
    // the stable equilibria (the positive one reported), tangent stiffness 1 + 3 beta da^2
    c.section.nonlinear.alpha.cubic = 40.0;
    const double u = 1.1 * u_d;
    eq = static_equilibrium(c, u);
    REQUIRE(eq.exists);
    const double expected = std::sqrt((1.1 * 1.1 - 1.0) / 40.0);
    CHECK(eq.alpha == Approx(expected).epsilon(1e-10));
    CHECK(eq.pitch_stiffness == Approx(1.0 + 3.0 * 40.0 * expected * expected).epsilon(1e-9));
    // plunge: k_z dz = rho u^2 pi l da (Hz up, lift of the quarter-chord)
    const double mass = k_pi / 4.0 * 1.225 / 0.1, wz = 2.0 * k_pi * 2.5;
    CHECK(eq.Hz == Approx(1.225 * u * u * k_pi * expected / (mass * wz * wz)).epsilon(1e-10));
    // freeplay, offset 0, below U_D: the rest state is on the spring at delta / (1 - theta)
    CaseSpec f = seed_case();
    f.section.nonlinear.alpha.freeplay_deg = 0.5;
    const double theta = 0.7 * 0.7;
    eq = static_equilibrium(f, 0.7 * u_d);
    REQUIRE(eq.exists);
    CHECK(eq.alpha == Approx(0.5 * k_deg / (1.0 - theta)).epsilon(1e-9));
    CHECK(eq.pitch_stiffness == 1.0);
}

TEST_CASE("describing-function limit cycle of a cubic pitch spring against closed-form inversion "
          "and independent bisection",
          "[unit][nonlinear][lco]") {
    CaseSpec c = seed_case();
    const double beta = 10.0;
    c.section.nonlinear.alpha.cubic = beta;
    const double u_f = linear_results(c).flutter_speed;
    REQUIRE(u_f == Approx(23.6385).epsilon(1e-5));
    for (double ratio : {1.02, 1.1, 1.2}) {
        const double u = ratio * u_f;
        // independent route: the stiffness ratio whose linear section flutters at u, by plain
        // bisection on U_F(kappa) (U_F grows with kappa here), then A = sqrt((k-1)/(3/4 beta))
        double lo = 1.0, hi = 3.0;
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (equivalent_flutter(c, mid).speed < u ? lo : hi) = mid;
        }
        const double kappa = 0.5 * (lo + hi);
        const double a_expected = std::sqrt((kappa - 1.0) / (0.75 * beta));
        const std::vector<LimitCycle> lcos = describing_function_lcos(c, u);
        REQUIRE(lcos.size() == 1);
        INFO("U/U_F " << ratio << ": A " << lcos[0].amplitude / k_deg << " deg");
        CHECK(lcos[0].amplitude == Approx(a_expected).epsilon(1e-7));
        CHECK(lcos[0].stable); // hardening: supercritical
        CHECK(lcos[0].frequency_hz ==
              Approx(equivalent_flutter(c, kappa).frequency_hz).epsilon(1e-6));
        const PredictedLco stored = predicted_lco([&] {
            CaseSpec at = c;
            at.flow.u_inf = u;
            return at;
        }());
        CHECK(stored.amplitude_deg == Approx(lcos[0].amplitude / k_deg));
        // amplitude scales as 1/sqrt(beta) at fixed U/U_F (references.md)
        CaseSpec c4 = c;
        c4.section.nonlinear.alpha.cubic = 4.0 * beta;
        const std::vector<LimitCycle> l4 = describing_function_lcos(c4, u);
        REQUIRE(l4.size() == 1);
        CHECK(l4[0].amplitude == Approx(0.5 * lcos[0].amplitude).epsilon(1e-7));
    }
    // below U_F a hardening spring has no cycle; the linear case none at all (NaN stored)
    CHECK(describing_function_lcos(c, 0.95 * u_f).empty());
    CaseSpec linear = seed_case();
    linear.flow.u_inf = 1.1 * u_f;
    CHECK(std::isnan(predicted_lco(linear).amplitude_deg));
    CHECK(std::isnan(predicted_lco(linear).frequency_hz));
}

TEST_CASE("describing function: subcritical branch pair (softening cubic, stabilising quintic) "
          "and freeplay cycles below U_F that scale with the gap",
          "[unit][nonlinear][lco]") {
    CaseSpec c = seed_case();
    c.section.nonlinear.alpha.cubic = -10.0;
    c.section.nonlinear.alpha.quintic = 400.0;
    const double u_f = linear_results(c).flutter_speed;
    // N(A) = 1 - 7.5 A^2 + 250 A^4 has its minimum 1 - 7.5^2/1000 = 0.94375 at A^2 = 0.015:
    // U_F(N(A)) dips below U_F, so just below U_F there are two cycles, the smaller unstable.
    const std::vector<LimitCycle> pair = describing_function_lcos(c, 0.99 * u_f);
    REQUIRE(pair.size() == 2);
    CHECK_FALSE(pair[0].stable);
    CHECK(pair[1].stable);
    CHECK(pair[0].amplitude < std::sqrt(0.015));
    CHECK(pair[1].amplitude > std::sqrt(0.015));
    for (const LimitCycle& lc : pair)
        CHECK(equivalent_flutter(c, lc.stiffness).speed == Approx(0.99 * u_f).epsilon(1e-8));

    // freeplay alone is homogeneous of degree one in (delta, A): N depends on delta/A only,
    // so the cycle amplitude is proportional to delta, its frequency independent of it.
    CaseSpec f = seed_case();
    f.section.nonlinear.alpha.freeplay_deg = 0.5;
    const std::vector<LimitCycle> l1 = describing_function_lcos(f, 0.7 * u_f);
    f.section.nonlinear.alpha.freeplay_deg = 1.0;
    const std::vector<LimitCycle> l2 = describing_function_lcos(f, 0.7 * u_f);
    REQUIRE(l1.size() == 1);
    REQUIRE(l2.size() == 1);
    CHECK(l1[0].stable);
    CHECK(l2[0].amplitude == Approx(2.0 * l1[0].amplitude).epsilon(1e-8));
    CHECK(l2[0].frequency_hz == Approx(l1[0].frequency_hz).epsilon(1e-8));
    CHECK(l1[0].amplitude > 0.5 * k_deg);
}

TEST_CASE("linear results with nonlinear springs: flutter of the linear springs, eigenvalues "
          "about the static equilibrium",
          "[unit][nonlinear]") {
    CaseSpec c = seed_case();
    c.flow.u_inf = 26.0;
    const LinearResults lin = linear_results(c);
    c.section.nonlinear.alpha.cubic = 40.0;
    const LinearResults nl = linear_results(c);
    CHECK(nl.flutter_speed == lin.flutter_speed);
    CHECK(nl.divergence_speed == lin.divergence_speed);
    // past U_D the linear section has no equilibrium to linearise about; the hardening spring
    // has one with tangent stiffness 1 + 3 beta da^2, whose p-method roots are the section's
    // with that stiffness
    const StaticEquilibrium eq = static_equilibrium(c, 26.0);
    REQUIRE(eq.exists);
    TypicalSection ts = typical_section(c);
    ts.pitch_stiffness = eq.pitch_stiffness;
    const std::vector<ModeRoot> roots = p_method_roots(ts, 26.0 / (ts.b * ts.omega_alpha));
    const std::vector<ModeEigenvalue> ev = p_method_eigenvalues(c, 26.0);
    REQUIRE(roots.size() == ev.size());
    for (std::size_t i = 0; i < roots.size(); ++i)
        if (roots[i].valid)
            CHECK(ev[i].decay_rate == Approx(-roots[i].lambda.real() * ts.omega_alpha));
    // the equilibrium is dynamically stable (U_F of the tangent section above 26 m/s)
    CHECK(equivalent_flutter(c, eq.pitch_stiffness).speed > 26.0);
}

TEST_CASE("describing function with a cubic plunge spring: the cycle is a fixed point of N_z",
          "[unit][nonlinear][lco]") {
    // N_z = 1 + (3/4) c (A_z/l)^2 at the flutter mode's own plunge amplitude, and the
    // equivalent section (N(A), N_z) flutters at U (1e-8).
    CaseSpec c = seed_case();
    c.section.nonlinear.alpha.cubic = 40.0;
    c.section.nonlinear.z.cubic = 200.0;
    const double u = 26.0;
    const std::vector<LimitCycle> lcos = describing_function_lcos(c, u);
    REQUIRE(lcos.size() == 1);
    const LimitCycle& lc = lcos[0];
    CHECK(lc.plunge_stiffness ==
          Approx(1.0 + 0.75 * 200.0 * lc.plunge_amplitude * lc.plunge_amplitude).epsilon(1e-10));
    const EquivalentFlutter ef = equivalent_flutter(c, lc.stiffness, lc.plunge_stiffness);
    CHECK(ef.speed == Approx(u).epsilon(1e-8));
    CHECK(lc.plunge_amplitude == Approx(ef.plunge_ratio * 0.5 * lc.amplitude).epsilon(1e-9));
    // a hardening plunge spring raises the cycle's frequency and amplitude here
    CaseSpec pitch_only = c;
    pitch_only.section.nonlinear.z.cubic = 0.0;
    const std::vector<LimitCycle> ref = describing_function_lcos(pitch_only, u);
    REQUIRE(ref.size() == 1);
    CHECK(lc.frequency_hz > ref[0].frequency_hz);
    CHECK(ref[0].plunge_stiffness == 1.0);
}
