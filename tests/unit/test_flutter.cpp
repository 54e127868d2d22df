// Linear flutter and divergence of the typical section (model/flutter.hpp) against published
// flutter points, closed forms and an independent assembly from Theodorsen's harmonic loads.

#include "wakesweep/model/flutter.hpp"

#include "wakesweep/model/theodorsen.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <numbers>

using namespace wakesweep::model;
using cd = std::complex<double>;

namespace {

constexpr double k_pi = std::numbers::pi;

// references.md, "Linear flutter of the typical section"
TypicalSection hodges_pierce() {
    TypicalSection s;
    s.mu_c = 20.0;
    s.r_alpha2 = 6.0 / 25.0;
    s.omega_ratio = 2.0 / 5.0;
    s.a = -0.2;
    s.x_alpha = 0.1;
    return s;
}

TypicalSection lee_price_wong() {
    TypicalSection s;
    s.mu_c = 100.0;
    s.r_alpha2 = 0.25;
    s.omega_ratio = 0.2;
    s.a = -0.5;
    s.x_alpha = 0.25;
    return s;
}

// The paper's section (CaseSpec defaults: sigma = 0.1, mu = 0.05, l = 1, f_z = 2.5 Hz,
// f_alpha = 5 Hz), aeroelastic.
CaseSpec paper_case() {
    CaseSpec spec;
    spec.motion.type = MotionType::aeroelastic;
    return spec;
}

// det of the dimensional 2-dof equations of motion at the real frequency omega, assembled from
// theodorsen_loads (midchord, plunge up) moved to the elastic axis at a b aft of the midchord:
//   m h'' - S alpha'' + k_h h = L,  -S h'' + I alpha'' + k_alpha alpha = M_mid + a b L,
// h the elastic-axis plunge (up), the midchord plunge h + a b alpha, S = m x_alpha b
// (Lagrange's equations of T = m (h' - x_alpha b alpha')^2 / 2 + I_cg alpha'^2 / 2). Returned
// relative to the product of the diagonal spring terms.
double loads_determinant(const TypicalSection& s, double speed, double frequency) {
    const double rho = 1.0;
    const double b = s.b;
    const double omega = frequency * s.omega_alpha;
    const double u = speed * b * s.omega_alpha;
    const double m = s.mu_c * k_pi * rho * b * b;
    const double inertia = m * b * b * s.r_alpha2;
    const double unbalance = m * s.x_alpha * b;
    const double k_h = m * std::pow(s.omega_ratio * s.omega_alpha, 2);
    const double k_alpha = inertia * s.omega_alpha * s.omega_alpha;
    const double ab = s.a * b;
    // loads per unit elastic-axis plunge and per unit pitch
    const HarmonicLoads by_h = theodorsen_loads(1.0, 0.0, omega, u, 2.0 * b, rho);
    const HarmonicLoads by_alpha = theodorsen_loads(ab, 1.0, omega, u, 2.0 * b, rho);
    const double w2 = omega * omega;
    const cd a11 = k_h - m * w2 - by_h.lift;
    const cd a12 = unbalance * w2 - by_alpha.lift;
    const cd a21 = unbalance * w2 - (by_h.moment + ab * by_h.lift);
    const cd a22 = k_alpha - inertia * w2 - (by_alpha.moment + ab * by_alpha.lift);
    return std::abs(a11 * a22 - a12 * a21) / (k_h * k_alpha);
}

} // namespace

TEST_CASE("Hodges & Pierce section: flutter with exact and Jones C, divergence", "[flutter]") {
    // references.md: V_F = 2.18391, Omega_F = 0.64898, k_F = 0.297 (exact C); V_F = 2.17036
    // (Jones). Tolerance half a unit of the last published digit. V_D = sqrt(8) (closed form of
    // flutter.hpp, round-off).
    const TypicalSection s = hodges_pierce();
    const FlutterPoint p = flutter_p(s);
    CHECK(std::abs(p.speed - 2.18391) < 5e-6);
    CHECK(std::abs(p.frequency - 0.64898) < 5e-6);
    CHECK(std::abs(p.reduced_frequency - 0.297) < 5e-4);
    FlutterOptions jones;
    jones.lift = LiftDeficiency::jones;
    CHECK(std::abs(flutter_p(s, jones).speed - 2.17036) < 5e-6);
    CHECK(std::abs(divergence_speed(s) - std::sqrt(8.0)) < 1e-14);
}

TEST_CASE("Lee, Price & Wong section: flutter with exact and Jones C", "[flutter]") {
    // references.md: V_F = 6.2566 (exact C), 6.2851 (Jones state-space model, whose poles are
    // the p-method roots with C_J). Tolerance half a unit of the last digit. a = -1/2: no
    // divergence (elastic axis at the quarter chord).
    const TypicalSection s = lee_price_wong();
    CHECK(std::abs(flutter_p(s).speed - 6.2566) < 5e-5);
    FlutterOptions jones;
    jones.lift = LiftDeficiency::jones;
    CHECK(std::abs(flutter_p(s, jones).speed - 6.2851) < 5e-5);
    CHECK(std::isnan(divergence_speed(s)));
}

TEST_CASE("p and p-k methods give the same flutter point", "[flutter]") {
    // At the crossing p = ik in both methods, so V_F and Omega_F must agree to the root-finding
    // tolerance (1e-12 relative requested; checked to 1e-9). The zero-speed identity of the
    // unstable branch may differ: the Lee-Price-Wong roots veer close to each other near
    // V = 6 and which branch goes unstable is path dependent (p method: plunge, p-k: pitch;
    // a 6600-step Python tracking of the p method agrees).
    const TypicalSection sections[] = {hodges_pierce(), lee_price_wong(),
                                       typical_section(paper_case())};
    for (const TypicalSection& s : sections) {
        for (LiftDeficiency lift : {LiftDeficiency::theodorsen, LiftDeficiency::jones}) {
            FlutterOptions o;
            o.lift = lift;
            const FlutterPoint p = flutter_p(s, o);
            const FlutterPoint pk = flutter_pk(s, o);
            REQUIRE(std::isfinite(p.speed));
            CHECK(std::abs(p.speed - pk.speed) < 1e-9 * p.speed);
            CHECK(std::abs(p.frequency - pk.frequency) < 1e-9 * p.frequency);
        }
    }
}

TEST_CASE("Flutter points satisfy the equations assembled from theodorsen_loads", "[flutter]") {
    // Independent assembly (loads_determinant): the harmonic loads of theodorsen.cpp, moved to
    // the elastic axis by hand, must make the dimensional determinant vanish at (V_F, Omega_F)
    // of flutter.cpp. Tolerance 1e-9 of the spring scale; 2 % off in frequency it is not
    // small (so the check can fail).
    const TypicalSection sections[] = {hodges_pierce(), lee_price_wong(),
                                       typical_section(paper_case())};
    for (const TypicalSection& s : sections) {
        const FlutterPoint p = flutter_p(s);
        REQUIRE(std::isfinite(p.speed));
        CHECK(loads_determinant(s, p.speed, p.frequency) < 1e-9);
        CHECK(loads_determinant(s, p.speed, 1.02 * p.frequency) > 1e-4);
    }
}

TEST_CASE("Paper section: flutter, divergence and the pitch-mode decay rates", "[flutter]") {
    const CaseSpec spec = paper_case();
    const LinearResults r = linear_results(spec);
    // model.md ("Numerics"): flutter near 23.64 m/s; tolerance 0.01 m/s (published digits).
    CHECK(std::abs(r.flutter_speed - 23.64) < 0.01);
    // model.md ("Closed-form static equilibrium"): divergence where 32 mu u^2/(l^2 w_a^2) = 1,
    // i.e. u_D = l w_a / sqrt(32 mu) = 24.836 m/s; round-off tolerance.
    const double omega_alpha = 2.0 * k_pi * spec.section.f_alpha_hz;
    const double u_d = spec.section.chord * omega_alpha / std::sqrt(32.0 * spec.section.mu);
    CHECK(std::abs(r.divergence_speed - u_d) < 1e-12 * u_d);
    CHECK(std::abs(r.divergence_speed - 24.84) < 0.005);
    // k_F = omega_F l / (2 U_F) consistent with the frequency
    CHECK(std::abs(r.flutter_reduced_frequency - 2.0 * k_pi * r.flutter_frequency_hz *
                                                     spec.section.chord / (2.0 * r.flutter_speed)) <
          1e-12);

    // model.md ("Numerics"): the pitch mode's decay rate grows from 0.96 1/s at 10 m/s to
    // 1.35 1/s at 15 m/s, then falls to zero at flutter. Tolerance half a unit of the last
    // digit (0.005 1/s).
    auto pitch = [&](double u) {
        for (const ModeEigenvalue& m : p_method_eigenvalues(spec, u))
            if (m.kind == ModeKind::pitch) return m;
        FAIL("no pitch mode");
        return ModeEigenvalue{};
    };
    CHECK(std::abs(pitch(10.0).decay_rate - 0.96) < 0.005);
    CHECK(std::abs(pitch(15.0).decay_rate - 1.35) < 0.005);
    CHECK(pitch(20.0).decay_rate < pitch(15.0).decay_rate);
    CHECK(pitch(20.0).decay_rate > 0.0);
    CHECK(std::abs(pitch(r.flutter_speed).decay_rate) < 1e-8);
    CHECK(pitch(r.flutter_speed + 0.5).decay_rate < 0.0); // growing above flutter
    CHECK(std::abs(pitch(r.flutter_speed).frequency_hz - r.flutter_frequency_hz) < 1e-8);
    // linear_results reports the modes at the case's own speed (flow.u_inf = 20 m/s)
    CHECK(r.pitch_decay_rate == pitch(spec.flow.u_inf).decay_rate);
    CHECK(std::isfinite(r.plunge_decay_rate));
    CHECK(r.plunge_decay_rate > 0.0);
}

TEST_CASE("Zero-speed roots are the structural modes with added mass and damping", "[flutter]") {
    // At U = 0 only the added mass and inertia remain (model.md, Eq. 31/32): plunge at
    // f_z / sqrt(1 + sigma), pitch at f_alpha / sqrt(1 + mu) (a = x_alpha = 0 decouples them);
    // viscous damping zeta gives decay zeta w_n,0 / (1 + ratio) with the damped frequency
    // sqrt(w0^2 - decay^2). Round-off tolerances.
    CaseSpec spec = paper_case();
    spec.section.damping.alpha = 0.03;
    const double w_a = 2.0 * k_pi * 5.0;
    const auto modes = p_method_eigenvalues(spec, 0.0);
    REQUIRE(modes.size() == 2);
    CHECK(modes[0].kind == ModeKind::plunge);
    CHECK(modes[1].kind == ModeKind::pitch);
    CHECK(std::abs(modes[0].frequency_hz - 2.5 / std::sqrt(1.1)) < 1e-12);
    CHECK(std::abs(modes[0].decay_rate) < 1e-12);
    const double decay = 0.03 * w_a / 1.05;
    const double w0 = w_a / std::sqrt(1.05);
    CHECK(std::abs(modes[1].decay_rate - decay) < 1e-12);
    CHECK(std::abs(modes[1].frequency_hz - std::sqrt(w0 * w0 - decay * decay) / (2.0 * k_pi)) <
          1e-12);
}

TEST_CASE("Structural damping and locked degrees of freedom", "[flutter]") {
    // Viscous structural damping raises the flutter speed of the paper section (physical
    // expectation; measured +6.2 % for zeta = 0.02 in both modes). Pitch only or plunge only:
    // a one-dof midchord section does not flutter; divergence needs pitch.
    CaseSpec spec = paper_case();
    const double base = linear_results(spec).flutter_speed;
    spec.section.damping.z = spec.section.damping.alpha = 0.02;
    const double damped = linear_results(spec).flutter_speed;
    CHECK(damped > base);
    CHECK(damped < 1.2 * base);

    CaseSpec pitch_only = paper_case();
    pitch_only.motion.free.z = false;
    const LinearResults rp = linear_results(pitch_only);
    CHECK(std::isnan(rp.flutter_speed));
    CHECK(std::isnan(rp.plunge_decay_rate));
    CHECK(rp.pitch_decay_rate > 0.0);
    CHECK(std::abs(rp.divergence_speed - linear_results(paper_case()).divergence_speed) < 1e-12);

    CaseSpec plunge_only = paper_case();
    plunge_only.motion.free.alpha = false;
    const LinearResults rz = linear_results(plunge_only);
    CHECK(std::isnan(rz.flutter_speed));
    CHECK(std::isnan(rz.divergence_speed));
    CHECK(std::isnan(rz.pitch_decay_rate));
    CHECK(rz.plunge_decay_rate > 0.0);
}

TEST_CASE("p-k damping differs from the exact p method away from flutter", "[flutter]") {
    // references.md: away from the flutter point p-k damping depends on the method; the exact
    // p method is what a time-domain run shows. At 10 m/s on the paper section the two differ
    // by ~0.7 % in the pitch decay rate (measured 0.9565 vs 0.9498 1/s): the p-k result must not
    // be mistaken for the p method. The frequencies agree to ~1e-4.
    const TypicalSection s = typical_section(paper_case());
    const double v = 10.0 / (s.b * s.omega_alpha);
    const auto p = p_method_roots(s, v);
    const auto pk = pk_method_roots(s, v);
    REQUIRE(p.size() == 2);
    REQUIRE(pk.size() == 2);
    const double decay_p = -p[1].lambda.real() * s.omega_alpha;
    const double decay_pk = -pk[1].lambda.real() * s.omega_alpha;
    CHECK(std::abs(decay_p - decay_pk) > 1e-3);
    CHECK(std::abs(decay_p - decay_pk) < 0.05 * decay_p);
    CHECK(std::abs(p[1].lambda.imag() - pk[1].lambda.imag()) < 1e-3 * p[1].lambda.imag());
}

TEST_CASE("linear_results is repeatable", "[flutter]") {
    // It runs once per case in sweeps of thousands (its speed, ~0.8 ms, is a benchmark
    // figure, not a test): repeated calls give the same bits.
    const CaseSpec spec = paper_case();
    const LinearResults a = linear_results(spec), b = linear_results(spec);
    CHECK(std::isfinite(a.flutter_speed));
    CHECK(a.flutter_speed == b.flutter_speed);
    CHECK(a.divergence_speed == b.divergence_speed);
}

TEST_CASE("Degenerate sections give NaN, not a hang", "[flutter]") {
    // Zero pitch frequency (infinite reduced speed), zero inertia ratio, zero mass ratio:
    // nothing to compute; every result must be NaN (and return promptly).
    for (int which = 0; which < 3; ++which) {
        CaseSpec spec = paper_case();
        if (which == 0) spec.section.f_alpha_hz = 0.0;
        if (which == 1) spec.section.mu = 0.0;
        if (which == 2) spec.section.sigma = 0.0;
        INFO("case " << which);
        const LinearResults r = linear_results(spec);
        CHECK(std::isnan(r.flutter_speed));
        CHECK(std::isnan(r.divergence_speed));
        CHECK(std::isnan(r.pitch_decay_rate));
        CHECK(std::isnan(r.plunge_decay_rate));
    }
}
