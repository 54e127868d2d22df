// Validation of the aeroelastic typical section (paper Sec. IV, Eqs. 29-32) against the
// closed-form static equilibrium, the paper's numbers (Sec. V.B-C) and linear theory (exact p
// method with Theodorsen's C, model/flutter.hpp, itself tested against Hodges & Pierce).
#include "support/collect.hpp"
#include "wakesweep/model/flutter.hpp"
#include "wakesweep/study/signal_analysis.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace wakesweep;
using namespace wakesweep::model;
using testing::Collector;

namespace {

constexpr double k_deg = k_pi / 180.0;

// The paper's section (Sec. V.B): sigma 0.1, mu 0.05, f = 12.5 / 2.5 / 5 Hz, l = 1 m.
CaseSpec paper_section(double u, double alpha_deg, bool pitch) {
    CaseSpec c;
    c.section.chord = 1.0, c.section.sigma = 0.1, c.section.mu = 0.05;
    c.section.f_x_hz = 12.5, c.section.f_z_hz = 2.5, c.section.f_alpha_hz = 5.0;
    c.flow.u_inf = u, c.flow.rho = 1.225;
    c.motion.type = MotionType::aeroelastic;
    c.motion.free = {true, true, pitch};
    c.motion.initial.alpha_deg = alpha_deg;
    c.solver.dt = 0.025 * c.section.chord / std::max(u, 1.0);
    c.output.wake_every = 0;
    return c;
}

// Closed-form static equilibrium (docs/model.md): the steady normal force
// rho pi l u^2 sin a cos a acts at the quarter chord and is balanced by the springs.
struct Static {
    double alpha, Hz, Hx;
};
Static static_equilibrium(const CaseSpec& c) {
    const auto& s = c.section;
    const double u = c.flow.u_inf, l = s.chord;
    const double wa = 2 * k_pi * s.f_alpha_hz, wz = 2 * k_pi * s.f_z_hz, wx = 2 * k_pi * s.f_x_hz;
    const double ae = s.equilibrium.alpha_deg.value_or(c.motion.initial.alpha_deg) * k_deg;
    double a = ae;
    if (c.motion.free.alpha) { // Newton on a - ae = K sin a cos a
        const double K = 32.0 * s.mu * u * u / (l * l * wa * wa);
        for (int i = 0; i < 50; ++i)
            a -= (a - ae - 0.5 * K * std::sin(2 * a)) / (1.0 - K * std::cos(2 * a));
    }
    const double f = 4.0 * s.sigma * u * u * std::sin(a) * std::cos(a) / l;
    return {a, f * std::cos(a) / (wz * wz), f * std::sin(a) / (wx * wx)};
}

std::vector<double> column(const Collector& out, double HistorySample::*field) {
    std::vector<double> v;
    for (const auto& r : out.rows) v.push_back(r.*field);
    return v;
}

study::ModeFit fit(const Collector& out, double HistorySample::*field, double t_start, double dt) {
    const std::vector<double> y = column(out, field);
    study::ModeFitOptions opt;
    opt.t_start = t_start;
    opt.max_frequency_hz = 20.0;
    return study::fit_damped_modes(study::UniformSignal{0.0, dt, y}, opt);
}

// The largest mode of `fit` within 20 % of frequency f.
std::optional<study::DampedMode> near(const study::ModeFit& f, double hz) {
    return study::dominant_mode(f, study::ModeBand{0.8 * hz, 1.2 * hz});
}

double steady(const Collector& out, double HistorySample::*field, double t_from) {
    std::vector<double> t, y;
    for (const auto& r : out.rows)
        if (r.time >= t_from) t.push_back(r.time), y.push_back(r.*field);
    return testing::tail_fit(t, y);
}

} // namespace

TEST_CASE("static equilibrium with pitch: paper Sec. V.B and the closed form",
          "[validation][aeroelastic][static]") {
    // Paper Sec. V.B / Fig. 5, u = 10 m/s, alpha0 = alpha_e = 5 deg: steady alpha ~ 5.96 deg,
    // Hz ~ 0.017 m, Hx ~ 0. Reference: the closed-form equilibrium (alpha 5.962 deg,
    // Hz 0.01672 m). Tolerance 0.5 % (issue 3) after a c0 + c1/t + c2/t^2 fit of the late
    // history (Wagner's tail). Structural damping 0.3 only shortens the transient: it does not
    // enter the static balance.
    CaseSpec c = paper_section(10.0, 5.0, true);
    c.section.damping = {0.3, 0.3, 0.3};
    c.solver.t_end = 3.0;
    const Collector out = testing::run(c);
    const Static ref = static_equilibrium(c);
    const double a = steady(out, &HistorySample::alpha, 1.5);
    const double hz = steady(out, &HistorySample::Hz, 1.5);
    const double hx = steady(out, &HistorySample::Hx, 1.5);
    INFO("alpha " << a / k_deg << " deg (closed form " << ref.alpha / k_deg << "), Hz " << hz
                  << " (" << ref.Hz << "), Hx " << hx << " (" << ref.Hx << ")");
    CHECK(std::abs(ref.alpha / k_deg - 5.96) < 0.01); // the paper's number
    CHECK(std::abs(ref.Hz - 0.0167) < 0.0001);
    CHECK(std::abs((a - 5.0 * k_deg) / (ref.alpha - 5.0 * k_deg) - 1.0) < 0.005);
    CHECK(std::abs(hz / ref.Hz - 1.0) < 0.005);
    CHECK(std::abs(hx / ref.Hx - 1.0) < 0.02); // Hx ~ 1e-4 m: 2 %
}

TEST_CASE("without pitch: plunge damping grows with speed, steady Hz closed form (paper Fig. 4)",
          "[validation][aeroelastic][static]") {
    // Paper Fig. 4a: alpha fixed at 5 deg, u = 10, 20, 30 m/s, no structural damping. The
    // aerodynamic damping of plunge is positive and grows with u (paper Sec. V.B); linear
    // theory (exact p method, plunge-only section) gives the decay rate: tolerance 10 %.
    // Steady Hz = 4 sigma u^2 sin a cos^2 a / (l w_z^2): tolerance 0.5 % after the tail fit,
    // from a second run with structural damping 0.3 (it shortens the transient only) at
    // u dt / l = 0.05 over t >= 3 s and s = 2ut/l >= 90, fitted over its second half.
    double previous = 0.0;
    for (double u : {10.0, 20.0, 30.0}) {
        CaseSpec c = paper_section(u, 5.0, false);
        c.solver.t_end = 1.5;
        const Collector out = testing::run(c);
        CaseSpec damped = c;
        damped.section.damping = {0.3, 0.3, 0.3};
        damped.solver.dt = 0.05 / u;
        damped.solver.t_end = std::max(3.0, 45.0 / u);
        const Collector settled = testing::run(damped);
        const Static ref = static_equilibrium(c);
        const double hz = steady(settled, &HistorySample::Hz, 0.5 * damped.solver.t_end);
        const study::ModeFit f = fit(out, &HistorySample::Hz, 0.2, c.solver.dt);
        REQUIRE(f.status == study::FitStatus::ok);
        const auto plunge = near(f, 2.5);
        REQUIRE(plunge);
        CaseSpec lin = c;
        lin.motion.initial.alpha_deg = 0.0;
        double p_decay = 0, p_freq = 0;
        for (const auto& m : p_method_eigenvalues(lin, u))
            if (m.kind == ModeKind::plunge) p_decay = m.decay_rate, p_freq = m.frequency_hz;
        INFO("u " << u << ": Hz " << hz << " (closed form " << ref.Hz << "); plunge decay "
                  << plunge->decay_rate << " 1/s at " << plunge->frequency_hz << " Hz (p method "
                  << p_decay << " at " << p_freq << ")");
        CHECK(std::abs(hz / ref.Hz - 1.0) < 0.005);
        CHECK(plunge->decay_rate > previous);
        CHECK(std::abs(plunge->decay_rate / p_decay - 1.0) < 0.10);
        previous = plunge->decay_rate;
    }
}

namespace {

// Decay rate and frequency of the plunge- and pitch-dominated modes of a small-amplitude run
// about alpha_e = 0, fitted from Hz(t) and alpha(t).
struct FittedModes {
    study::DampedMode plunge, pitch;
};
FittedModes small_amplitude_modes(double u, SheddingScheme scheme, double dt, double t_end) {
    CaseSpec c = paper_section(u, 1.0, true);
    c.section.equilibrium.alpha_deg = 0.0;
    c.motion.initial.Hz_dot = 0.05;
    c.solver.dt = dt, c.solver.t_end = t_end, c.solver.shedding = scheme;
    if (scheme == SheddingScheme::fixed_position) c.solver.shed_offset = 0.1;
    const Collector out = testing::run(c);
    const double f_pl = 2.4, f_pi = 4.7;
    const auto z = near(fit(out, &HistorySample::Hz, 0.3, dt), f_pl);
    const auto a = near(fit(out, &HistorySample::alpha, 0.3, dt), f_pi);
    REQUIRE(z);
    REQUIRE(a);
    return {*z, *a};
}

} // namespace

TEST_CASE("with pitch: mode decay rates and frequencies follow the exact p method",
          "[validation][aeroelastic][modes]") {
    // Paper Fig. 5 section about alpha_e = 0 (small amplitude, linear regime), u = 10 and
    // 15 m/s. Reference: exact p method (Theodorsen's C at complex reduced frequency; notes:
    // pitch decay 0.96 1/s at 10 m/s, 1.35 1/s at 15). Tolerances (issue 3): decay rates
    // 10 %, frequencies 2 %. The pitch mode's decay rate grows from 10 to 15 m/s as linear
    // theory says (the paper's remark of a decrease is a coarse-step effect: below).
    double pitch_decay_10 = 0;
    for (double u : {10.0, 15.0}) {
        const FittedModes m = small_amplitude_modes(u, SheddingScheme::stage_kutta, 0.025 / u, 3.0);
        CaseSpec c = paper_section(u, 0.0, true);
        for (const auto& e : p_method_eigenvalues(c, u)) {
            const study::DampedMode& got = e.kind == ModeKind::pitch ? m.pitch : m.plunge;
            INFO("u " << u << (e.kind == ModeKind::pitch ? " pitch" : " plunge") << ": decay "
                      << got.decay_rate << " 1/s at " << got.frequency_hz << " Hz; p method "
                      << e.decay_rate << " at " << e.frequency_hz);
            CHECK(std::abs(got.decay_rate / e.decay_rate - 1.0) < 0.10);
            CHECK(std::abs(got.frequency_hz / e.frequency_hz - 1.0) < 0.02);
        }
        if (u == 10.0)
            pitch_decay_10 = m.pitch.decay_rate;
        else
            CHECK(m.pitch.decay_rate > pitch_decay_10);
    }
}

TEST_CASE("the paper's scheme at its step loses pitch damping",
          "[validation][aeroelastic][modes]") {
    // Why the paper saw "the aerodynamic damping decreases with u" (Sec. V.B, Fig. 5): with
    // strengths frozen in each step and delta = 0.1 at dt = 1e-3 s the stage loads lag, and
    // the pitch mode's decay rate at 15 m/s falls short of the p method (1.35 1/s) by more
    // than the 10 % the default scheme meets. docs/numerics.md has the numbers.
    const FittedModes paper =
        small_amplitude_modes(15.0, SheddingScheme::fixed_position, 1e-3, 3.0);
    INFO("paper's scheme, u 15: pitch decay " << paper.pitch.decay_rate << " 1/s");
    CHECK(paper.pitch.decay_rate < 0.9 * 1.35198);
}

TEST_CASE("without free stream the section oscillates with the fluid's added mass",
          "[validation][aeroelastic][still]") {
    // u = 0: plunge at f_z / sqrt(1 + sigma), pitch at f_alpha / sqrt(1 + mu) (added mass
    // pi rho l^2/4 and inertia pi rho l^4/128, paper Eq. 28); small oscillations barely shed
    // (no aerodynamic damping without a stream). Tolerances: frequencies 0.5 %, decay rates
    // below 1 % of the angular frequency.
    CaseSpec c = paper_section(0.0, 0.5, true);
    c.section.equilibrium.alpha_deg = 0.0;
    c.motion.initial.Hz_dot = 0.01;
    c.solver.dt = 2e-3, c.solver.t_end = 2.0;
    const Collector out = testing::run(c);
    const double fz = 2.5 / std::sqrt(1.1), fa = 5.0 / std::sqrt(1.05);
    const auto z = near(fit(out, &HistorySample::Hz, 0.0, c.solver.dt), fz);
    const auto a = near(fit(out, &HistorySample::alpha, 0.0, c.solver.dt), fa);
    REQUIRE(z);
    REQUIRE(a);
    INFO("plunge " << z->frequency_hz << " Hz (" << fz << "), decay " << z->decay_rate << "; pitch "
                   << a->frequency_hz << " Hz (" << fa << "), decay " << a->decay_rate);
    CHECK(std::abs(z->frequency_hz / fz - 1.0) < 0.005);
    CHECK(std::abs(a->frequency_hz / fa - 1.0) < 0.005);
    CHECK(std::abs(z->decay_rate) < 0.01 * 2 * k_pi * fz);
    CHECK(std::abs(a->decay_rate) < 0.01 * 2 * k_pi * fa);
}

TEST_CASE("small perturbations decay 3 % below the linear flutter speed and grow 3 % above",
          "[validation][aeroelastic][flutter]") {
    // Paper section about alpha_e = 0: linear flutter (exact p method) at 23.64 m/s, just
    // below divergence at 24.84 m/s. The nonlinear free-wake run, perturbed by 0.5 deg, must
    // decay at 0.97 V_F and grow at 1.03 V_F (issue 3): the sign of the fitted pitch-mode
    // decay rate over the second half of a 4 s run. u dt / l = 0.04.
    CaseSpec base = paper_section(20.0, 0.5, true);
    base.section.equilibrium.alpha_deg = 0.0;
    const double vf = linear_results(base).flutter_speed;
    REQUIRE(std::abs(vf - 23.64) < 0.01);
    for (double factor : {0.97, 1.03}) {
        CaseSpec c = paper_section(factor * vf, 0.5, true);
        c.section.equilibrium.alpha_deg = 0.0;
        c.solver.dt = 0.04 / c.flow.u_inf, c.solver.t_end = 4.0;
        model::CaseOutcome outcome;
        const Collector out = testing::run(c, &outcome);
        REQUIRE(outcome.status == CaseStatus::completed);
        const auto m = near(fit(out, &HistorySample::alpha, 2.0, c.solver.dt), 3.6);
        REQUIRE(m);
        INFO("u = " << factor << " V_F: pitch-mode decay rate " << m->decay_rate << " 1/s at "
                    << m->frequency_hz << " Hz");
        if (factor < 1.0)
            CHECK(m->decay_rate > 0.0);
        else
            CHECK(m->decay_rate < 0.0);
    }
}

TEST_CASE("impulses: a horizontal one excites the lag mode, a vertical one does not",
          "[validation][aeroelastic][impulse]") {
    // Paper Sec. V.C, Figs. 7-9: from the steady state of u = 10 m/s, alpha_e = 5 deg, an
    // initial horizontal velocity of 2 m/s excites lag (12.5 Hz) which shows in Hz too; a
    // vertical one leaves Hx small. Expected lag amplitude ~ 2 / (2 pi 12.5) = 0.025 m;
    // criteria: lag amplitude within 10 % of that, and the vertical impulse's Hx below 5 % of
    // it.
    double lag[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
        CaseSpec c = paper_section(10.0, 5.96, true);
        c.section.equilibrium.alpha_deg = 5.0;
        c.motion.initial.Hz = 0.0167;
        c.motion.initial.Gamma_b = -k_pi * 10.0 * std::sin(5.96 * k_deg);
        (k == 0 ? c.motion.initial.Hx_dot : c.motion.initial.Hz_dot) = 2.0;
        c.solver.dt = 1e-3, c.solver.t_end = 0.4;
        const Collector out = testing::run(c);
        for (const auto& r : out.rows) lag[k] = std::max(lag[k], std::abs(r.Hx));
        if (k == 0) {
            const auto z = near(fit(out, &HistorySample::Hz, 0.05, c.solver.dt), 12.5);
            REQUIRE(z); // the lag harmonic in the vertical motion (Fig. 7a)
            CHECK(std::abs(z->frequency_hz / 12.5 - 1.0) < 0.05);
        }
    }
    INFO("lag amplitude: horizontal impulse " << lag[0] << " m, vertical " << lag[1] << " m");
    CHECK(std::abs(lag[0] / (2.0 / (2 * k_pi * 12.5)) - 1.0) < 0.10);
    CHECK(lag[1] < 0.05 * lag[0]);
}

TEST_CASE("past divergence the case ends as diverged and keeps its history",
          "[validation][aeroelastic][divergence]") {
    // Paper section at 30 m/s, above the static divergence speed 24.84 m/s (closed form
    // l w_alpha / sqrt(32 mu)): alpha runs away until |alpha - alpha_e| passes the configured
    // bound (here 20 deg); the outcome is `diverged` with a message naming the bound, and the
    // rows up to that time are all reported.
    CaseSpec c = paper_section(30.0, 2.0, true);
    c.section.equilibrium.alpha_deg = 0.0;
    c.solver.dt = 2e-3, c.solver.t_end = 5.0;
    c.solver.divergence.max_alpha_deg = 20.0;
    model::CaseOutcome outcome;
    const Collector out = testing::run(c, &outcome);
    INFO(outcome.message);
    CHECK(outcome.status == CaseStatus::diverged);
    CHECK(outcome.message.find("alpha") != std::string::npos);
    REQUIRE(!out.rows.empty());
    CHECK(out.rows.back().time < c.solver.t_end);
    CHECK(std::abs(out.rows.back().alpha) > 20.0 * k_deg);
    CHECK(out.rows.size() == static_cast<std::size_t>(outcome.steps) + 1);
}
