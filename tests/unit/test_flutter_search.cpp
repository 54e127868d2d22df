// The flutter-boundary search (study/flutter_search.hpp) on synthetic decay-rate curves with
// known zeros: what it asks for, when it stops, what it reports.
#include "wakesweep/study/flutter_search.hpp"
#include "wakesweep/study/metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

using namespace wakesweep;
using namespace wakesweep::study;

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

// An evaluation from a model of the response: decay rate and frequency as functions of speed.
struct Model {
    std::function<double(double)> decay;            // [1/s]
    std::function<double(double)> frequency;        // [Hz]
    std::function<bool(double)> diverges = nullptr; // the run stops as diverged
    std::function<bool(double)> fails = nullptr;    // the run fails
    FlutterSample operator()(double u) const {
        FlutterSample s;
        s.speed = u;
        s.decay_rate = decay(u);
        s.frequency_hz = frequency(u);
        if (diverges && diverges(u)) s.status = model::CaseStatus::diverged, s.decay_rate = k_nan;
        if (fails && fails(u)) s.status = model::CaseStatus::failed, s.message = "boom";
        return s;
    }
};

FlutterSettings settings(double lo, double hi, double tol, std::size_t scan = 2) {
    FlutterSettings f;
    f.speed_min = lo, f.speed_max = hi, f.tolerance = tol, f.scan = scan;
    f.max_evaluations = 12;
    return f;
}

FlutterBoundary search(const FlutterSettings& f, const Model& m, std::size_t* rounds = nullptr) {
    const FlutterRound round = [&](std::span<const FlutterRequest> requests) {
        std::vector<FlutterSample> out;
        for (const FlutterRequest& r : requests) out.push_back(m(r.speed));
        return std::optional<std::vector<FlutterSample>>(out);
    };
    const FlutterSearchReport r = search_flutter(1, f, round);
    if (rounds != nullptr) *rounds = r.rounds;
    REQUIRE(r.boundaries.size() == 1);
    return r.boundaries[0];
}

} // namespace

TEST_CASE("flutter search: the first round scans the range evenly, ends included",
          "[unit][flutter_search]") {
    FlutterPointSearch s(settings(20.0, 30.0, 0.01, 5));
    const std::vector<double> u = s.next_speeds();
    REQUIRE(u.size() == 5);
    CHECK(u.front() == 20.0);
    CHECK(u[1] == Approx(22.5));
    CHECK(u.back() == 30.0);
    CHECK_FALSE(s.done());
}

TEST_CASE("flutter search: a linear decay rate is bracketed to the tolerance in two rounds",
          "[unit][flutter_search]") {
    // sigma = 0.4 (23.6385 - u): the zero is the onset; the secant through the scan is exact,
    // so the next pair brackets it at once: width 0.8 tolerance x onset.
    const double uf = 23.6385;
    const Model m{[&](double u) { return 0.4 * (uf - u); },
                  [](double u) { return 4.0 - 0.01 * u; }};
    std::size_t rounds = 0;
    const FlutterBoundary b = search(settings(15.0, 34.0, 0.01), m, &rounds);
    CHECK(b.status == FlutterStatus::found);
    CHECK(b.kind == OnsetKind::flutter);
    CHECK(rounds == 2);
    CHECK(b.evaluations == 4);
    CHECK(b.speed == Approx(uf).epsilon(1e-12));
    CHECK(b.speed_low < uf);
    CHECK(b.speed_high > uf);
    CHECK(b.speed_high - b.speed_low <= 0.01 * b.speed);
    CHECK(b.uncertainty == Approx(std::max(b.speed - b.speed_low, b.speed_high - b.speed)));
    CHECK(b.frequency_hz == Approx(4.0 - 0.01 * uf).epsilon(1e-12)); // linear in between
}

TEST_CASE("flutter search: a curved decay rate still converges inside the bracket",
          "[unit][flutter_search]") {
    // sigma falls slowly, then fast (a hump mode): sigma = 2 - 2 (u / 25)^6, zero at 25 m/s.
    const Model m{[](double u) { return 2.0 - 2.0 * std::pow(u / 25.0, 6); },
                  [](double) { return 3.5; }};
    for (const double tol : {0.05, 0.01, 0.002}) {
        const FlutterBoundary b = search(settings(10.0, 40.0, tol, 3), m);
        INFO("tolerance " << tol << ": " << b.message);
        REQUIRE(b.status == FlutterStatus::found);
        CHECK(b.speed_low <= 25.0);
        CHECK(b.speed_high >= 25.0);
        CHECK(std::abs(b.speed - 25.0) <= b.uncertainty);
        CHECK(b.speed_high - b.speed_low <= tol * b.speed);
        CHECK(b.evaluations <= 12);
    }
}

TEST_CASE("flutter search: nothing unstable in range, or already unstable at its bottom",
          "[unit][flutter_search]") {
    const Model stable{[](double u) { return 40.0 - u; }, [](double) { return 3.0; }};
    const FlutterBoundary b = search(settings(20.0, 30.0, 0.01, 3), stable);
    CHECK(b.status == FlutterStatus::stable_in_range);
    CHECK(std::isnan(b.speed));
    CHECK(b.speed_low == 30.0);
    CHECK(b.evaluations == 3);
    const Model unstable{[](double u) { return 10.0 - u; }, [](double) { return 3.0; }};
    const FlutterBoundary c = search(settings(20.0, 30.0, 0.01, 3), unstable);
    CHECK(c.status == FlutterStatus::unstable_at_min);
    CHECK(c.kind == OnsetKind::flutter);
    CHECK(c.speed_high == 20.0);
    CHECK(std::isnan(c.speed));
}

TEST_CASE("flutter search: the first crossing counts, not a later one", "[unit][flutter_search]") {
    // Unstable between 22 and 26 m/s, stable again above (a hump mode), and past 30:
    // sigma = -0.1 (u - 22)(u - 26)(u - 30).
    const Model m{[](double u) { return -0.1 * (u - 22.0) * (u - 26.0) * (u - 30.0); },
                  [](double) { return 3.0; }};
    const FlutterBoundary b = search(settings(10.0, 40.0, 0.01, 7), m);
    REQUIRE(b.status == FlutterStatus::found);
    CHECK(b.speed_low <= 22.0);
    CHECK(b.speed_high >= 22.0);
    CHECK(b.speed_high < 26.0);
}

TEST_CASE("flutter search: runs that diverge bound the bracket, the estimate uses the stable side",
          "[unit][flutter_search]") {
    // A static divergence at 19.6 m/s: below it an aperiodic mode decays at 0.5 (19.6 - u);
    // above it the run leaves the small-perturbation regime (status diverged, no fit).
    const double ud = 19.6;
    Model m{[&](double u) { return 0.5 * (ud - u); }, [](double) { return 0.0; },
            [&](double u) { return u > ud; }};
    const FlutterBoundary b = search(settings(15.0, 25.0, 0.01, 2), m);
    INFO(b.message);
    REQUIRE(b.status == FlutterStatus::found);
    CHECK(b.kind == OnsetKind::unknown); // a diverged run without a fit: nature unmeasured
    CHECK(b.speed_low < ud);
    CHECK(b.speed_high > ud);
    CHECK(b.speed_high - b.speed_low <= 0.01 * b.speed);
    CHECK(b.evaluations <= 8);
    // With the aperiodic growth measured above the onset, the kind is divergence.
    m.diverges = nullptr;
    const FlutterBoundary c = search(settings(15.0, 25.0, 0.01, 2), m);
    CHECK(c.kind == OnsetKind::divergence);
    CHECK(c.frequency_hz == 0.0);
    CHECK(c.speed == Approx(ud).epsilon(1e-12));
}

TEST_CASE("flutter search: a failed evaluation ends the point with its message",
          "[unit][flutter_search]") {
    const Model m{[](double u) { return 25.0 - u; }, [](double) { return 3.0; }, nullptr,
                  [](double u) { return u > 29.0; }};
    const FlutterBoundary b = search(settings(20.0, 30.0, 0.01, 2), m);
    CHECK(b.status == FlutterStatus::failed);
    CHECK(b.message.find("30 m/s failed: boom") != std::string::npos);
}

TEST_CASE("flutter search: max_evaluations stops an unconverged point with its bracket",
          "[unit][flutter_search]") {
    FlutterSettings f = settings(10.0, 40.0, 1e-6, 2);
    f.max_evaluations = 5;
    const Model m{[](double u) { return std::cbrt(23.0 - u); }, [](double) { return 3.0; }};
    const FlutterBoundary b = search(f, m);
    CHECK(b.status == FlutterStatus::unconverged);
    CHECK(b.evaluations == 5);
    CHECK(b.speed_low <= 23.0);
    CHECK(b.speed_high >= 23.0);
    CHECK(std::isfinite(b.speed));
}

TEST_CASE("flutter search: points advance together, one round for all, deterministically",
          "[unit][flutter_search]") {
    const FlutterSettings f = settings(15.0, 35.0, 0.01, 2);
    std::vector<std::size_t> requests_per_round;
    const auto run = [&] {
        requests_per_round.clear();
        const FlutterRound round = [&](std::span<const FlutterRequest> requests) {
            requests_per_round.push_back(requests.size());
            std::vector<FlutterSample> out;
            for (const FlutterRequest& r : requests) { // onset at 20, 25, 30 m/s for points 0-2
                FlutterSample s;
                s.speed = r.speed;
                s.decay_rate = 0.3 * (20.0 + 5.0 * static_cast<double>(r.point) - r.speed) +
                               0.01 * std::sin(r.speed);
                s.frequency_hz = 3.0;
                out.push_back(s);
            }
            return std::optional<std::vector<FlutterSample>>(out);
        };
        return search_flutter(3, f, round);
    };
    const FlutterSearchReport a = run();
    const std::vector<std::size_t> first = requests_per_round;
    const FlutterSearchReport b = run();
    REQUIRE(a.boundaries.size() == 3);
    CHECK(first.front() == 6); // the scan of every point in round 1
    CHECK(requests_per_round == first);
    for (std::size_t p = 0; p < 3; ++p) {
        CHECK(a.boundaries[p].status == FlutterStatus::found);
        CHECK(a.boundaries[p].speed == b.boundaries[p].speed); // same samples, same bits
        CHECK(std::abs(a.boundaries[p].speed - (20.0 + 5.0 * static_cast<double>(p))) < 0.2);
    }
}

TEST_CASE("flutter search: an interrupted round ends the search, not done",
          "[unit][flutter_search]") {
    const FlutterRound round = [](std::span<const FlutterRequest>) {
        return std::optional<std::vector<FlutterSample>>();
    };
    const FlutterSearchReport r = search_flutter(2, settings(15.0, 35.0, 0.01), round);
    CHECK(r.interrupted);
    REQUIRE(r.boundaries.size() == 2);
    CHECK(r.boundaries[0].status == FlutterStatus::searching);
}

TEST_CASE("flutter search: samples from case rows, stability and kind", "[unit][flutter_search]") {
    CaseResult row;
    row.status = model::CaseStatus::completed;
    row.metrics.response_decay_rate = -0.25;
    row.metrics.response_frequency_hz = 3.6;
    const FlutterSample s = flutter_sample(row, 24.0);
    CHECK(s.speed == 24.0);
    CHECK(s.decay_rate == -0.25);
    CHECK(is_unstable(s));
    CHECK(onset_kind(s) == OnsetKind::flutter);
    FlutterSample quiet = s;
    quiet.decay_rate = k_nan; // nothing above the noise: it decayed
    CHECK_FALSE(is_unstable(quiet));
    quiet.status = model::CaseStatus::diverged;
    CHECK(is_unstable(quiet));
    CHECK(onset_kind(quiet) == OnsetKind::unknown);
    FlutterSample drift = s;
    drift.frequency_hz = 0.0;
    CHECK(onset_kind(drift) == OnsetKind::divergence);
}

TEST_CASE("flutter search: linear reference of a point is p-k in m/s and Hz",
          "[unit][flutter_search]") {
    // The paper's section: p-k flutter at 23.6385 m/s, 3.6191 Hz; divergence 24.8365 m/s
    // (model/flutter.hpp, tested against Hodges & Pierce in test_flutter.cpp).
    model::CaseSpec c;
    c.motion.type = model::MotionType::aeroelastic;
    const model::LinearReference l = point_linear_reference(c);
    CHECK(l.flutter_speed_pk == Approx(23.6385).epsilon(1e-5));
    CHECK(l.flutter_frequency_hz_pk == Approx(3.6191).epsilon(1e-4));
    CHECK(l.divergence_speed == Approx(24.8365).epsilon(1e-5));
    FlutterBoundary b;
    b.status = FlutterStatus::found, b.kind = OnsetKind::flutter, b.speed = 23.0;
    CHECK(onset_ratio(b, l) == Approx(23.0 / l.flutter_speed_pk));
    b.kind = OnsetKind::divergence;
    CHECK(onset_ratio(b, l) == Approx(23.0 / l.divergence_speed));
    c.motion.type = model::MotionType::prescribed;
    CHECK(std::isnan(point_linear_reference(c).flutter_speed_pk));
}
