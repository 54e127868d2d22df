// The adaptive-study driver (study/adaptive_study.hpp) with a fake case runner: rounds that
// depend on earlier results, replay on resume from a store of finished cases, the same rounds
// for any thread count, exact row encoding (what the ranks broadcast), and the flutter search
// and a continuation-like client (issue 12's shape: cases in order, each from the previous
// one's checkpoint) as clients.
#include "wakesweep/study/adaptive_study.hpp"
#include "wakesweep/study/flutter_search.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>

using namespace wakesweep;
using namespace wakesweep::study;

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

// A case's "physics": the response decays at 0.2 (24.7 - u) 1/s at 3.6 Hz (flutter at
// 24.7 m/s), from the case's parameters alone, as a real case's result is.
CaseResult fake_result(const model::CaseSpec& spec) {
    CaseResult r;
    r.status = model::CaseStatus::completed;
    r.metrics.response_decay_rate = 0.2 * (24.7 - spec.flow.u_inf);
    r.metrics.response_frequency_hz = 3.6 + 0.01 * spec.section.mu;
    r.steps = static_cast<std::int64_t>(spec.flow.u_inf * 1000.0);
    return r;
}

// A case's key in the fake store (the real one is the hash of its parameters).
std::pair<double, double> key(const model::CaseSpec& spec) {
    return {spec.section.mu, spec.flow.u_inf};
}

// The fake runner: cases of a round on `threads` threads in a shuffled order (as a pool or
// the ranks would finish them), stored cases found instead of run, and a stop after
// `stop_after` cases run (then the round is interrupted, as on SIGTERM).
struct FakeRunner {
    int threads = 1;
    std::size_t stop_after = std::numeric_limits<std::size_t>::max();
    std::map<std::pair<double, double>, CaseResult> store; // finished cases on "disk"
    std::size_t ran = 0;                                   // cases run (not found) [-]
    std::vector<std::size_t> firsts;                       // `first` of every round
    unsigned seed = 1;

    RoundRun operator()(std::span<const AdaptiveCase> cases, std::size_t first) {
        firsts.push_back(first);
        RoundRun run;
        run.rows.resize(cases.size());
        std::vector<std::size_t> order(cases.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::shuffle(order.begin(), order.end(), std::mt19937(seed++));
        std::vector<std::size_t> to_run;
        for (const std::size_t i : order) {
            if (const auto it = store.find(key(cases[i].spec)); it != store.end())
                run.rows[i] = it->second;
            else if (ran + to_run.size() < stop_after)
                to_run.push_back(i);
            else
                run.interrupted = true;
        }
        std::atomic<std::size_t> next{0};
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t)
            pool.emplace_back([&] {
                for (std::size_t k; (k = next++) < to_run.size();)
                    run.rows[to_run[k]] = fake_result(cases[to_run[k]].spec);
            });
        for (std::thread& t : pool) t.join();
        for (const std::size_t i : to_run) store[key(cases[i].spec)] = *run.rows[i];
        ran += to_run.size();
        return run;
    }
};

std::vector<model::CaseSpec> points() {
    std::vector<model::CaseSpec> out(2);
    out[0].section.mu = 0.05;
    out[1].section.mu = 0.04;
    return out;
}

FlutterSettings settings() {
    FlutterSettings f;
    f.speed_min = 18.0, f.speed_max = 30.0, f.tolerance = 0.01, f.scan = 3;
    f.max_evaluations = 12;
    return f;
}

struct Outcome {
    AdaptiveReport report;
    std::vector<FlutterBoundary> boundaries;
};

Outcome flutter_run(FakeRunner& runner) {
    FlutterStudy client(points(), settings());
    AdaptiveOptions options;
    options.max_rounds = client.max_rounds();
    const RoundRunner run = [&](std::span<const AdaptiveCase> c, std::size_t first) {
        return runner(c, first);
    };
    Outcome out{run_adaptive(client, run, options), client.boundaries()};
    return out;
}

std::vector<double> speeds(const AdaptiveReport& r) {
    std::vector<double> u;
    for (const AdaptiveCase& c : r.evaluations) u.push_back(c.spec.flow.u_inf);
    return u;
}

} // namespace

TEST_CASE("adaptive driver: rounds follow the results, evaluations numbered in round order",
          "[unit][adaptive_study]") {
    FakeRunner runner;
    const Outcome o = flutter_run(runner);
    REQUIRE_FALSE(o.report.interrupted);
    REQUIRE(o.boundaries.size() == 2);
    for (const FlutterBoundary& b : o.boundaries) {
        // The fake decay rate is linear in u: the search's zero is 24.7 m/s (tolerance 1 %).
        CHECK(b.status == FlutterStatus::found);
        CHECK(b.kind == OnsetKind::flutter);
        CHECK(b.speed == Approx(24.7).epsilon(1e-9));
    }
    // Round 1 scans 18, 24, 30 for both points (point order, then speed); later rounds depend
    // on those results.
    REQUIRE(o.report.evaluations.size() >= 8);
    const std::vector<double> u = speeds(o.report);
    CHECK(std::vector<double>(u.begin(), u.begin() + 6) ==
          std::vector<double>{18.0, 24.0, 30.0, 18.0, 24.0, 30.0});
    CHECK(o.report.evaluations[3].group == 1);
    CHECK(runner.firsts.front() == 0);
    CHECK(runner.firsts[1] == 6);
    CHECK(o.report.rounds == runner.firsts.size());
    CHECK(o.report.rows.size() == o.report.evaluations.size());
    CHECK(runner.ran == o.report.evaluations.size());
    for (std::size_t i = 0; i < o.report.rows.size(); ++i) {
        REQUIRE(o.report.rows[i]);
        CHECK(o.report.rows[i]->steps ==
              fake_result(o.report.evaluations[i].spec).steps); // row i is case i's
    }
}

TEST_CASE("adaptive driver: a resumed study replays the same rounds and runs only what is left",
          "[unit][adaptive_study]") {
    FakeRunner whole;
    const Outcome reference = flutter_run(whole);

    FakeRunner runner;
    runner.stop_after = 8; // stopped in round 2
    const Outcome stopped = flutter_run(runner);
    CHECK(stopped.report.interrupted);
    CHECK(stopped.boundaries[0].status == FlutterStatus::searching);
    CHECK(runner.ran == 8);

    // Resume: the same store, no stop. Round 1 and the done part of round 2 are found.
    runner.stop_after = std::numeric_limits<std::size_t>::max();
    runner.ran = 0;
    const Outcome resumed = flutter_run(runner);
    REQUIRE_FALSE(resumed.report.interrupted);
    CHECK(speeds(resumed.report) == speeds(reference.report));
    CHECK(runner.ran == reference.report.evaluations.size() - 8);
    for (std::size_t p = 0; p < 2; ++p) {
        CHECK(resumed.boundaries[p].speed == reference.boundaries[p].speed);
        CHECK(resumed.boundaries[p].message == reference.boundaries[p].message);
    }
}

TEST_CASE("adaptive driver: the same rounds and results for any thread count",
          "[unit][adaptive_study]") {
    FakeRunner one;
    const Outcome reference = flutter_run(one);
    for (const int threads : {2, 3, 8}) {
        FakeRunner runner;
        runner.threads = threads;
        runner.seed = 100u + static_cast<unsigned>(threads); // another finishing order
        const Outcome o = flutter_run(runner);
        CHECK(speeds(o.report) == speeds(reference.report));
        CHECK(o.report.rounds == reference.report.rounds);
        for (std::size_t p = 0; p < 2; ++p) {
            CHECK(std::memcmp(&o.boundaries[p].speed, &reference.boundaries[p].speed,
                              sizeof(double)) == 0);
            CHECK(o.boundaries[p].evaluations == reference.boundaries[p].evaluations);
        }
    }
}

TEST_CASE("adaptive driver: rows cross the ranks bit for bit", "[unit][adaptive_study]") {
    std::vector<std::optional<CaseResult>> rows(3);
    rows[0] = CaseResult{};
    rows[0]->index = 7;
    rows[0]->status = model::CaseStatus::diverged;
    rows[0]->message = "diverged: |alpha - alpha_e| > 10 deg\nsecond line";
    rows[0]->wall_time = 1.0 / 3.0;
    rows[0]->steps = 1234;
    rows[0]->metrics.response_decay_rate = -0x1.23456789abcdep-7;
    rows[0]->metrics.Hz_peak = std::numeric_limits<double>::denorm_min();
    rows[2] = CaseResult{}; // rows[1]: not run
    const std::vector<std::optional<CaseResult>> back = decode_rows(encode_rows(rows));
    REQUIRE(back.size() == 3);
    REQUIRE(back[0]);
    CHECK_FALSE(back[1]);
    REQUIRE(back[2]);
    CHECK(back[0]->index == 7);
    CHECK(back[0]->status == model::CaseStatus::diverged);
    CHECK(back[0]->message == rows[0]->message);
    CHECK(back[0]->steps == 1234);
    CHECK(back[0]->wall_time == rows[0]->wall_time);
    visit_metrics(back[0]->metrics, [&, i = std::size_t{0}](const MetricInfo&, double v) mutable {
        std::vector<double> want;
        visit_metrics(rows[0]->metrics, [&](const MetricInfo&, double w) { want.push_back(w); });
        CHECK(std::memcmp(&v, &want[i++], sizeof(double)) == 0); // NaN payloads too
    });
    CHECK_THROWS_AS(decode_rows(encode_rows(rows).substr(0, 20)), std::runtime_error);
}

namespace {

// bytes with the uint64 at `offset` replaced by `value`.
std::string with_u64(std::string bytes, std::size_t offset, std::uint64_t value) {
    std::memcpy(bytes.data() + offset, &value, sizeof value);
    return bytes;
}

bool throws_naming(const std::string& bytes, const std::string& part) {
    try {
        decode_rows(bytes);
    } catch (const std::runtime_error& e) {
        INFO(e.what());
        return std::string(e.what()).find(part) != std::string::npos;
    }
    return false;
}

} // namespace

// The bytes come from the root's own broadcast, but a truncated or corrupt buffer must stop
// with an error, not size a vector by a wild count or read past the end (ASan/UBSan run the
// unit tests in .ci/run, so an out-of-bounds read fails there too).
TEST_CASE("adaptive driver: decode_rows refuses truncated bytes and counts past the end",
          "[unit][adaptive_study]") {
    std::vector<std::optional<CaseResult>> rows(2);
    rows[0] = CaseResult{};
    rows[0]->message = "a message";
    rows[0]->measures = {1.5, -2.5, 3.5};
    const std::string bytes = encode_rows(rows);
    REQUIRE(decode_rows(bytes).size() == 2);

    // Every proper prefix throws (none reads out of bounds).
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        INFO("prefix of " << n << " of " << bytes.size() << " bytes");
        CHECK_THROWS_AS(decode_rows(bytes.substr(0, n)), std::runtime_error);
    }
    CHECK(throws_naming(bytes + "x", "trailing bytes"));

    // The measures count of row 0 sits before its 3 values and row 1's flag byte.
    const std::size_t measures_at = bytes.size() - 1 - 3 * sizeof(double) - sizeof(std::uint64_t);
    std::uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + measures_at, sizeof stored);
    REQUIRE(stored == 3);
    CHECK(throws_naming(with_u64(bytes, measures_at, 4), "measures"));
    CHECK(throws_naming(with_u64(bytes, measures_at, std::uint64_t{1} << 61), "measures"));
    CHECK(throws_naming(with_u64(bytes, measures_at, ~std::uint64_t{0}), "measures"));
    // A wild row count, and a message length that would wrap pos + n around.
    CHECK(throws_naming(with_u64(bytes, 0, std::uint64_t{1} << 62), "rows"));
    const std::size_t message_at = 8 + 1 + 8 + 4 + 8 + 8;
    std::memcpy(&stored, bytes.data() + message_at, sizeof stored);
    REQUIRE(stored == rows[0]->message.size());
    CHECK(throws_naming(with_u64(bytes, message_at, ~std::uint64_t{0} - 4), "text"));
}

namespace {

// A client of issue 12's shape: one branch per point, cases in order up a parameter, each from
// the checkpoint of the one before, stopping where the (fake) response stops decaying.
class Continuation final : public AdaptiveClient {
  public:
    explicit Continuation(std::vector<model::CaseSpec> points) : m_points(std::move(points)) {
        m_last.assign(m_points.size(), std::nullopt);
        m_step.assign(m_points.size(), 0);
        m_done.assign(m_points.size(), false);
    }
    std::vector<AdaptiveCase> next_round() override {
        std::vector<AdaptiveCase> out;
        m_asked.clear();
        for (std::size_t b = 0; b < m_points.size(); ++b) {
            if (m_done[b]) continue;
            AdaptiveCase c{m_points[b], b, m_last[b]};
            c.spec.flow.u_inf = 20.0 + 2.0 * static_cast<double>(m_step[b]);
            out.push_back(c);
            m_asked.push_back(b);
        }
        return out;
    }
    void add_results(std::span<const CaseResult> rows) override {
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const std::size_t b = m_asked[i];
            m_last[b] = rows[i].index; // the evaluation the next step continues from
            ++m_step[b];
            m_done[b] = rows[i].metrics.response_decay_rate <= 0.0;
        }
    }

  private:
    std::vector<model::CaseSpec> m_points;
    std::vector<std::optional<std::size_t>> m_last;
    std::vector<std::size_t> m_step;
    std::vector<bool> m_done;
    std::vector<std::size_t> m_asked;
};

} // namespace

TEST_CASE("adaptive driver: a continuation client chains each branch through restart_from",
          "[unit][adaptive_study]") {
    Continuation client(points());
    FakeRunner runner;
    const RoundRunner run = [&](std::span<const AdaptiveCase> c, std::size_t first) {
        return runner(c, first);
    };
    const AdaptiveReport r = run_adaptive(client, run);
    // u = 20, 22, 24, 26: decaying below 24.7 m/s, the fourth step is the first that does not.
    REQUIRE(r.evaluations.size() == 8);
    CHECK(r.rounds == 4);
    for (std::size_t i = 0; i < r.evaluations.size(); ++i) {
        const AdaptiveCase& c = r.evaluations[i];
        CHECK(c.group == i % 2);
        if (i < 2)
            CHECK_FALSE(c.restart_from);
        else
            CHECK(c.restart_from == std::optional<std::size_t>(i - 2)); // its branch's last
    }
}
