// The bifurcation continuation's logic (study/bifurcation.hpp) on rows made up here: which
// cases each round asks for (perturbation, restarts, segment lengths in whole steps), when a
// step settles, decays, is not settled or diverged, and the cycle measures of a known signal.
// The end-to-end run is tests/engine/test_bifurcation_study.cpp.
#include "wakesweep/study/adaptive_study.hpp"
#include "wakesweep/study/bifurcation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <numbers>

using namespace wakesweep;
using namespace wakesweep::study;

namespace {

constexpr double k_pi = std::numbers::pi;

// One point of the default aeroelastic section at each speed (its p-method flutter frequency
// seeds the first segment's length), dt = 10 ms.
std::vector<std::vector<model::CaseSpec>> one_point(const std::vector<double>& speeds) {
    std::vector<model::CaseSpec> point;
    for (const double u : speeds) {
        model::CaseSpec s;
        s.motion.type = model::MotionType::aeroelastic;
        s.section.equilibrium.alpha_deg = 0.0;
        s.flow.u_inf = u;
        s.solver.dt = 0.01;
        point.push_back(s);
    }
    return {point};
}

BifurcationSettings settings(BifurcationDirection d) {
    BifurcationSettings b;
    b.parameter = "flow.u_inf";
    b.values = {20.0, 28.0};
    b.direction = d;
    b.cycles = 4;
    b.tolerance = 0.01;
    b.max_time = 5.0;
    b.floor_deg = 0.05;
    b.perturbation.alpha_deg = 0.5;
    return b;
}

CaseResult row(model::CaseStatus status, double amplitude_deg, double frequency_hz) {
    CaseResult r;
    r.status = status;
    CycleMeasures m;
    m.alpha_amplitude_deg = amplitude_deg;
    m.alpha_mean_deg = 0.0;
    m.frequency_hz = frequency_hz;
    m.cycle_spread = 0.0;
    r.measures = to_values(m);
    return r;
}

} // namespace

TEST_CASE("cycle_measures of a known signal: amplitude, mean, frequency", "[unit][bifurcation]") {
    // alpha = 1 deg + 2 deg sin(2 pi 4 t), Hz = 0.01 cos(2 pi 4 t), 2000 samples over 2.5 s:
    // exact 2 deg, 1 deg, 0.01 m, 4 Hz; sampling at 200 per period errs by < 1e-3 relative.
    Histories h;
    const double deg = k_pi / 180.0;
    for (int i = 0; i <= 2000; ++i) {
        const double t = 2.5 * i / 2000.0;
        h.time.push_back(t);
        h.alpha.push_back((1.0 + 2.0 * std::sin(2.0 * k_pi * 4.0 * t)) * deg);
        h.Hz.push_back(0.01 * std::cos(2.0 * k_pi * 4.0 * t));
        h.Hx.push_back(0.0);
    }
    const CycleMeasures m = cycle_measures(h);
    CHECK(m.alpha_amplitude_deg == Approx(2.0).epsilon(1e-3));
    CHECK(m.alpha_mean_deg == Approx(1.0).epsilon(2e-3));
    CHECK(m.Hz_amplitude == Approx(0.01).epsilon(1e-3));
    CHECK(std::abs(m.Hz_mean) < 1e-4);
    CHECK(m.frequency_hz == Approx(4.0).epsilon(1e-3));
    CHECK(m.cycle_spread < 1e-3);
    const CycleMeasures back = from_values(to_values(m));
    CHECK(back.frequency_hz == m.frequency_hz);
    CHECK(std::isnan(cycle_measures(Histories{}).alpha_amplitude_deg));
}

TEST_CASE("a bifurcation branch: perturbation first, then restarts in whole steps until it settles",
          "[unit][bifurcation]") {
    BifurcationStudy study(one_point({20.0, 28.0}), settings(BifurcationDirection::up));
    CHECK(study.branch_names() == std::vector<std::string>{"up"});
    // Round 1: the first value from motion.initial + 0.5 deg, from t = 0.
    std::vector<AdaptiveCase> r1 = study.next_round();
    REQUIRE(r1.size() == 1);
    CHECK_FALSE(r1[0].restart_from);
    CHECK(r1[0].spec.motion.initial.alpha_deg == 0.5);
    CHECK(r1[0].spec.flow.u_inf == 20.0);
    const double t1 = r1[0].spec.solver.t_end;
    CHECK(std::abs(t1 / 0.01 - std::round(t1 / 0.01)) < 1e-9); // whole steps
    // It measured 4 Hz: the next segment is 4 cycles of 4 Hz = 1 s = 100 steps, restarted.
    study.add_results(std::vector<CaseResult>{row(model::CaseStatus::completed, 1.0, 4.0)});
    std::vector<AdaptiveCase> r2 = study.next_round();
    REQUIRE(r2.size() == 1);
    CHECK(r2[0].restart_from == std::optional<std::size_t>(0));
    CHECK(r2[0].spec.motion.initial.alpha_deg == 0.0); // the state comes from the checkpoint
    CHECK(r2[0].spec.solver.t_end == Approx(t1 + 1.0).margin(1e-12));
    // Within 1 %: settled on a limit cycle; the next value continues evaluation 1.
    study.add_results(std::vector<CaseResult>{row(model::CaseStatus::completed, 1.005, 4.0)});
    std::vector<AdaptiveCase> r3 = study.next_round();
    REQUIRE(r3.size() == 1);
    CHECK(r3[0].restart_from == std::optional<std::size_t>(1));
    CHECK(r3[0].spec.flow.u_inf == 28.0);
    CHECK(r3[0].spec.solver.t_end == Approx(t1 + 2.0).margin(1e-12));
    study.add_results(std::vector<CaseResult>{row(model::CaseStatus::diverged, 30.0, 4.0)});
    CHECK(study.next_round().empty());
    const auto steps = study.steps();
    REQUIRE(steps.size() == 1);
    REQUIRE(steps[0].size() == 1);
    CHECK(steps[0][0][0].status == BifurcationStatus::lco);
    CHECK(steps[0][0][0].segments == 2);
    CHECK(steps[0][0][0].evaluation == std::optional<std::size_t>(1));
    CHECK(steps[0][0][0].measures.alpha_amplitude_deg == 1.005);
    CHECK(steps[0][0][1].status == BifurcationStatus::diverged);
}

TEST_CASE("bifurcation steps decay, stay unsettled at max_time, and the down branch runs in "
          "parallel from the top value",
          "[unit][bifurcation]") {
    BifurcationStudy study(one_point({20.0, 28.0}), settings(BifurcationDirection::up_down));
    CHECK(study.branch_names() == std::vector<std::string>{"up", "down"});
    std::vector<AdaptiveCase> r = study.next_round();
    REQUIRE(r.size() == 2);
    CHECK(r[0].spec.flow.u_inf == 20.0);
    CHECK(r[1].spec.flow.u_inf == 28.0);
    CHECK(r[1].spec.motion.initial.alpha_deg == 0.5);
    CHECK(r[0].group != r[1].group);
    // Up: shrinking below the floor decays (after two segments); down: grows at every segment
    // of 1 s until max_time = 5 s is used up.
    bool up_done = false;
    std::size_t rounds = 1;
    for (double a_up = 0.04, a_down = 0.5; !r.empty(); ++rounds, a_up *= 0.5, a_down *= 1.5) {
        std::vector<CaseResult> rows;
        for (const AdaptiveCase& c : r)
            rows.push_back(row(model::CaseStatus::completed, c.group == 0 ? a_up : a_down, 4.0));
        study.add_results(rows);
        r = study.next_round();
        if (!up_done && study.steps()[0][0][0].status == BifurcationStatus::decayed) {
            up_done = true;
            CHECK(study.steps()[0][0][0].segments == 2);
        }
        REQUIRE(rounds < 30);
    }
    const auto steps = study.steps();
    CHECK(steps[0][0][0].status == BifurcationStatus::decayed);
    CHECK(steps[0][1][0].status == BifurcationStatus::not_settled);
    CHECK(steps[0][1][0].settle_time >= 5.0 - 1e-9);
    CHECK(steps[0][1][0].settle_time <= 5.0 + 0.01 + 1e-9);
    CHECK(steps[0][1][0].parameter == 28.0);
    CHECK(steps[0][1][1].parameter == 20.0);
}

TEST_CASE("encode_rows carries the measures of a row", "[unit][bifurcation][adaptive]") {
    std::vector<std::optional<CaseResult>> rows(2);
    rows[0] = row(model::CaseStatus::completed, 1.25, 3.5);
    const auto back = decode_rows(encode_rows(rows));
    REQUIRE(back.size() == 2);
    REQUIRE(back[0]);
    // Bit for bit, NaNs included.
    REQUIRE(back[0]->measures.size() == rows[0]->measures.size());
    CHECK(std::memcmp(back[0]->measures.data(), rows[0]->measures.data(),
                      rows[0]->measures.size() * sizeof(double)) == 0);
    CHECK_FALSE(back[1]);
}
