// Hysteresis of a subcritical limit cycle by chained restarts (issue 12, validation item 3): the
// seed section (sigma 0.1, mu 0.05, f_z 2.5 Hz, f_alpha 5 Hz, plunge and pitch free, lag
// locked, flat wake) on a softening-then-hardening pitch spring f(da) = da - 49 da^3 + 3858 da^5
// (da in rad). Its describing function N(A) = 1 - (3/4) 49 A^2 + (5/8) 3858 A^4 dips to 0.86
// near A = 5 deg, so a large limit cycle lives below the linear flutter speed U_F (a subcritical
// Hopf bifurcation at U_F, a fold of cycles below it): going up in speed from rest the section
// stays at rest until U_F; coming down from the large cycle it keeps the cycle down to the fold,
// then drops to rest. Reference: the independent oracle of tests/support/lco_oracle.hpp (linear
// unsteady aerodynamics, 12-term exponential fit of the exact Wagner function, RK4), run
// through the same protocol: each segment continues the state of the one before at a new speed
// (the engine by Simulation::restart_from with a new flow.u_inf, wake and all; the oracle by
// keeping its state, Wagner lag states included). Its fold, found by holding the cycle for 60 s
// at bisected speeds, is at 0.914 U_F. Expected behaviour: Lee, Price & Wong, Prog. Aerosp.
// Sci. 35 (1999) 205-334, Sec. 4 (subcritical LCOs with hysteresis from a cubic-quintic spring).
// Tolerances: amplitude 2 % and frequency 0.5 % of the oracle on the down branch (as issue 12
// asks of LCOs; test_limit_cycles.cpp measures the flat wake within 0.1-1.7 % of the oracle at
// dt = 2 ms); the jump speeds as brackets: the down jump between 0.88 and 0.94 U_F in the
// engine, and the oracle's fold inside that bracket; the up jump at U_F, above 0.96 U_F where
// the up branch is still at rest (the engine's U_F itself is tested within 0.07 % of p-k in
// test_flutter_boundary.cpp).
#include "support/lco_oracle.hpp"

#include "wakesweep/model/checkpoint.hpp"
#include "wakesweep/model/simulation.hpp"
#include "wakesweep/study/metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace wakesweep;
using namespace wakesweep::model;

namespace {

constexpr double k_deg = lco_oracle::k_pi / 180.0;
constexpr double k_oracle_dt = 5e-4;
constexpr double k_cubic = -49.0, k_quintic = 3858.0;

// Amplitude of alpha over the first and the last second of a segment [deg], frequency [Hz].
struct Segment {
    double first_deg = 0, last_deg = 0, frequency_hz = 0;
};

Segment measure(const std::vector<double>& t, const std::vector<double>& a, double t0, double t1) {
    std::vector<double> ta, aa, tb, ab;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] >= t0 && t[i] < t0 + 1.0) ta.push_back(t[i]), aa.push_back(a[i]);
        if (t[i] >= t1 - 1.0 && t[i] <= t1) tb.push_back(t[i]), ab.push_back(a[i]);
    }
    const lco_oracle::Cycle c0 = lco_oracle::measure_cycle(ta, aa, t0);
    const lco_oracle::Cycle c1 = lco_oracle::measure_cycle(tb, ab, t1 - 1.0);
    REQUIRE(c0.ok);
    REQUIRE(c1.ok);
    return {c0.amplitude / k_deg, c1.amplitude / k_deg, c1.frequency_hz};
}

double oracle_flutter_speed() {
    lco_oracle::Section lin;
    double lo = 15.0, hi = 35.0;
    for (int i = 0; i < 50; ++i) {
        const double mid = 0.5 * (lo + hi);
        (lco_oracle::Oracle(lin, mid).max_growth_rate() > 0.0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

lco_oracle::Section oracle_section() {
    lco_oracle::Section s;
    s.cubic = k_cubic, s.quintic = k_quintic;
    return s;
}

// The oracle for `duration` at speed u from state x (continued in place).
Segment oracle_segment(lco_oracle::State& x, double u, double duration) {
    const lco_oracle::Oracle o(oracle_section(), u);
    const long n = std::lround(duration / k_oracle_dt);
    std::vector<double> t, a;
    for (long k = 0; k <= n; ++k) {
        t.push_back(static_cast<double>(k) * k_oracle_dt), a.push_back(x[1]);
        if (k < n) o.step(x, k_oracle_dt);
    }
    return measure(t, a, 0.0, duration);
}

CaseSpec section_case(double u, double t_end, const std::array<double, 4>& q0) {
    CaseSpec c;
    c.motion.type = MotionType::aeroelastic;
    c.motion.free.x = false; // plunge and pitch, as the oracle
    c.section.equilibrium.Hx = 0.0, c.section.equilibrium.Hz = 0.0;
    c.section.equilibrium.alpha_deg = 0.0;
    c.section.nonlinear.alpha.cubic = k_cubic, c.section.nonlinear.alpha.quintic = k_quintic;
    c.flow.u_inf = u;
    c.motion.initial.Hz = q0[0], c.motion.initial.alpha_deg = q0[1] / k_deg;
    c.motion.initial.Hz_dot = q0[2], c.motion.initial.alpha_dot_deg = q0[3] / k_deg;
    c.solver.wake = WakeModel::flat;
    c.solver.kernel = KernelKind::fmm;
    c.solver.dt = 2e-3;
    c.solver.t_end = t_end;
    c.solver.threads = 1;
    c.output.wake_every = 0;
    return c;
}

// A chain of engine segments: the first from q0, each next one restarted from the checkpoint
// of the one before with its own speed; durations in seconds.
std::vector<Segment> engine_chain(const std::array<double, 4>& q0, const std::vector<double>& u,
                                  const std::vector<double>& duration) {
    std::vector<Segment> out;
    Checkpoint c;
    double t_end = 0.0;
    CaseSpec previous;
    for (std::size_t i = 0; i < u.size(); ++i) {
        const double t0 = t_end;
        t_end += duration[i];
        const CaseSpec spec = section_case(u[i], t_end, q0);
        Simulation sim(spec);
        if (i > 0) {
            REQUIRE(restart_conflict(previous, c, spec).empty());
            sim.restart_from(c);
        }
        study::HistoryRecorder recorder;
        REQUIRE(sim.run(recorder).status == CaseStatus::completed);
        const auto& h = recorder.histories();
        out.push_back(measure(h.time, h.alpha, t0, t_end));
        c = sim.checkpoint();
        previous = spec;
    }
    return out;
}

} // namespace

TEST_CASE("subcritical LCO, cubic-quintic pitch spring: hysteresis by chained restarts, limit "
          "cycles below U_F on the down branch only, jump speeds against the oracle",
          "[validation][lco][hysteresis][restart]") {
    const double uf = oracle_flutter_speed();
    const double r_lco1 = 0.96, r_lco2 = 0.94, r_rest = 0.88;

    // The oracle's fold: the lowest speed at which its cycle at 0.96 U_F, held 60 s, persists.
    lco_oracle::State cycle{};
    cycle[1] = 8.0 * k_deg;
    {
        const lco_oracle::Oracle o(oracle_section(), r_lco1 * uf);
        for (int k = 0; k < 80000; ++k) o.step(cycle, k_oracle_dt); // 40 s onto the cycle
    }
    double lo = 0.85, hi = 0.96;
    for (int it = 0; it < 10; ++it) {
        const double q = 0.5 * (lo + hi);
        lco_oracle::State x = cycle;
        const lco_oracle::Oracle o(oracle_section(), q * uf);
        double peak = 0.0;
        for (int k = 0; k < 120000; ++k) {
            o.step(x, k_oracle_dt);
            if (k >= 100000) peak = std::max(peak, std::abs(x[1]));
        }
        (peak > 1.0 * k_deg ? hi : lo) = q;
    }
    const double fold = 0.5 * (lo + hi);
    INFO("oracle: U_F " << uf << " m/s, fold at " << fold << " U_F");
    CHECK(fold > r_rest);
    CHECK(fold < r_lco2);

    // Down branch: from the cycle at 0.96 U_F (wake at rest), 3 s each at 0.96, 0.94, 0.88 U_F.
    const std::array<double, 4> q_down = {cycle[0], cycle[1], cycle[2], cycle[3]};
    lco_oracle::State xo{};
    for (int i = 0; i < 4; ++i) xo[i] = q_down[i];
    std::vector<Segment> oracle_down;
    for (double r : {r_lco1, r_lco2, r_rest})
        oracle_down.push_back(oracle_segment(xo, r * uf, 3.0));
    const std::vector<Segment> down =
        engine_chain(q_down, {r_lco1 * uf, r_lco2 * uf, r_rest * uf}, {3.0, 3.0, 3.0});
    for (std::size_t i = 0; i < 2; ++i) {
        INFO("down branch at " << (i == 0 ? r_lco1 : r_lco2) << " U_F: engine A "
                               << down[i].last_deg << " deg, f " << down[i].frequency_hz
                               << " Hz; oracle A " << oracle_down[i].last_deg << " deg, f "
                               << oracle_down[i].frequency_hz << " Hz");
        CHECK(down[i].last_deg > 5.0); // a limit cycle below U_F
        CHECK(down[i].last_deg == Approx(oracle_down[i].last_deg).epsilon(0.02));
        CHECK(down[i].frequency_hz == Approx(oracle_down[i].frequency_hz).epsilon(0.005));
    }
    // Below the fold the cycle dies out: the amplitude halves within the segment (oracle 0.47).
    INFO("down branch at " << r_rest << " U_F: engine " << down[2].first_deg << " -> "
                           << down[2].last_deg << " deg; oracle " << oracle_down[2].first_deg
                           << " -> " << oracle_down[2].last_deg << " deg");
    CHECK(oracle_down[2].last_deg < 0.6 * oracle_down[2].first_deg);
    CHECK(down[2].last_deg < 0.6 * down[2].first_deg);

    // Up branch: from rest (0.5 deg) at 0.94 U_F, restarted at 0.96 U_F, 2 s each: the rest state
    // is stable below U_F, no limit cycle where the down branch has one.
    lco_oracle::State xu{};
    xu[1] = 0.5 * k_deg;
    std::vector<Segment> oracle_up;
    for (double r : {r_lco2, r_lco1}) oracle_up.push_back(oracle_segment(xu, r * uf, 2.0));
    const std::vector<Segment> up =
        engine_chain({0.0, 0.5 * k_deg, 0.0, 0.0}, {r_lco2 * uf, r_lco1 * uf}, {2.0, 2.0});
    for (std::size_t i = 0; i < 2; ++i) {
        INFO("up branch at " << (i == 0 ? r_lco2 : r_lco1) << " U_F: engine " << up[i].first_deg
                             << " -> " << up[i].last_deg << " deg; oracle "
                             << oracle_up[i].first_deg << " -> " << oracle_up[i].last_deg);
        CHECK(oracle_up[i].last_deg < oracle_up[i].first_deg);
        CHECK(up[i].last_deg < up[i].first_deg);
        CHECK(up[i].last_deg < 0.5);
    }
}
