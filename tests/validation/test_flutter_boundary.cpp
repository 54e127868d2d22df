// The flutter-boundary search (study/flutter_search.hpp) on nonlinear free-wake runs against
// linear theory (p-k method with Theodorsen's C, model/flutter.hpp, itself tested against
// Hodges & Pierce in tests/unit/test_flutter.cpp): issue 5 asks the small-amplitude onset to
// lie within 3 % of the p-k speed for the paper's section and for sections with other mass
// and frequency ratios. Coarse here (tolerance 2 %, u dt / l about 0.05, 3 s records: about
// 10 s a section on 2 cores); the fine result is configs/flutter_paper_section.yaml.
#include "wakesweep/model/flutter.hpp"
#include "wakesweep/model/simulation.hpp"
#include "wakesweep/study/flutter_search.hpp"
#include "wakesweep/study/metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <thread>

using namespace wakesweep;
using namespace wakesweep::model;
using namespace wakesweep::study;

namespace {

CaseSpec section(double sigma, double mu, double f_z_hz) {
    CaseSpec c;
    c.section.chord = 1.0, c.section.sigma = sigma, c.section.mu = mu;
    c.section.f_x_hz = 12.5, c.section.f_z_hz = f_z_hz, c.section.f_alpha_hz = 5.0;
    c.section.equilibrium.alpha_deg = 0.0; // about alpha_e = 0, as the study parser sets it
    c.flow.rho = 1.225;
    c.motion.type = MotionType::aeroelastic;
    c.motion.initial.alpha_deg = 0.5;
    c.solver.dt = 2e-3, c.solver.t_end = 3.0;
    c.solver.divergence.max_alpha_deg = 10.0; // flutter.max_alpha_deg's default
    c.output.wake_every = 0;
    return c;
}

// One evaluation: the case at speed u, its metrics, its sample (what `wakesweep run` does,
// without the files).
FlutterSample evaluate(CaseSpec c, double u) {
    c.flow.u_inf = u;
    c.solver.threads = 1;
    HistoryRecorder recorder;
    Simulation simulation(c);
    const CaseOutcome outcome = simulation.run(recorder);
    CaseResult row;
    row.status = outcome.status;
    row.message = outcome.message;
    row.metrics = compute_metrics(c, recorder.histories(), point_linear_reference(c));
    return flutter_sample(row, u);
}

FlutterBoundary search(const CaseSpec& c, double lo, double hi) {
    FlutterSettings f;
    f.speed_min = lo, f.speed_max = hi, f.tolerance = 0.02, f.scan = 2, f.max_evaluations = 12;
    const FlutterRound round = [&](std::span<const FlutterRequest> requests) {
        std::vector<FlutterSample> out(requests.size());
        std::vector<std::thread> threads; // a round's evaluations side by side, as in a study
        for (std::size_t i = 0; i < requests.size(); ++i)
            threads.emplace_back([&, i] { out[i] = evaluate(c, requests[i].speed); });
        for (std::thread& t : threads) t.join();
        return std::optional<std::vector<FlutterSample>>(out);
    };
    const FlutterSearchReport r = search_flutter(1, f, round);
    REQUIRE(r.boundaries.size() == 1);
    return r.boundaries[0];
}

} // namespace

TEST_CASE("nonlinear flutter onset within 3 % of p-k: paper section, other mass and frequency "
          "ratios",
          "[validation][flutter][boundary]") {
    struct Section {
        double sigma, mu, f_z_hz, lo, hi;
    };
    // sigma 0.1, mu 0.05, f_z/f_alpha 0.5: the paper (p-k 23.639 m/s, 3.619 Hz);
    // sigma 0.05, mu 0.03, ratio 0.7: heavier, stiffer plunge (p-k 26.089 m/s);
    // sigma 0.2, mu 0.03, ratio 0.3: lighter, soft plunge (p-k 25.306 m/s).
    for (const Section& s :
         {Section{0.1, 0.05, 2.5, 20.0, 27.0}, Section{0.05, 0.03, 3.5, 22.0, 30.0},
          Section{0.2, 0.03, 1.5, 21.0, 29.0}}) {
        const CaseSpec c = section(s.sigma, s.mu, s.f_z_hz);
        const model::LinearReference linear = point_linear_reference(c);
        const FlutterBoundary b = search(c, s.lo, s.hi);
        INFO("sigma " << s.sigma << ", mu " << s.mu << ", f_z " << s.f_z_hz << " Hz: " << b.message
                      << "; estimate " << b.speed << " m/s at " << b.frequency_hz << " Hz; p-k "
                      << linear.flutter_speed_pk << " m/s at " << linear.flutter_frequency_hz_pk
                      << " Hz");
        REQUIRE(b.status == FlutterStatus::found);
        CHECK(b.kind == OnsetKind::flutter);
        CHECK(std::abs(b.speed / linear.flutter_speed_pk - 1.0) < 0.03);
        // The bracket itself straddles the linear speed to within 1 % (the nonlinear decay
        // rates match the p method to about 0.01 1/s at small amplitude).
        CHECK(b.speed_low < 1.01 * linear.flutter_speed_pk);
        CHECK(b.speed_high > 0.99 * linear.flutter_speed_pk);
        CHECK(std::abs(b.frequency_hz / linear.flutter_frequency_hz_pk - 1.0) < 0.03);
    }
}

TEST_CASE("a section that diverges before it flutters is reported as divergence",
          "[validation][flutter][boundary]") {
    // sigma 0.1, mu 0.08: static divergence at 19.635 m/s below p-k flutter at 20.614 m/s
    // (V_D = sqrt(mu_c r_alpha^2) b omega_alpha, Bisplinghoff, Ashley & Halfman; docs/model.md).
    // Past it the pitch runs away (to a nonlinear equilibrium near 42 deg, cut short by
    // max_alpha_deg); the onset must be within 3 % of V_D and named divergence.
    const CaseSpec c = section(0.1, 0.08, 2.5);
    const model::LinearReference linear = point_linear_reference(c);
    REQUIRE(linear.divergence_speed < linear.flutter_speed_pk);
    const FlutterBoundary b = search(c, 16.0, 24.0);
    INFO(b.message << "; estimate " << b.speed << " m/s; linear divergence "
                   << linear.divergence_speed << " m/s");
    REQUIRE(b.status == FlutterStatus::found);
    CHECK(b.kind == OnsetKind::divergence);
    CHECK(std::abs(b.speed / linear.divergence_speed - 1.0) < 0.03);
    CHECK(onset_ratio(b, linear) == Approx(b.speed / linear.divergence_speed));
}
