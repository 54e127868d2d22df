// study::run_study and its parts with an in-memory case store (no files, no simulation):
// thread split, longest-first order, shards, the resume policy, every case exactly once on
// several threads, a stop (SIGTERM) honoured between and inside cases, a throwing case
// isolated.

#include "wakesweep/study/scheduler.hpp"
#include "wakesweep/study/study_runner.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace wakesweep;
using model::CaseStatus;

namespace {

// A store whose cases are recorded instead of simulated.
struct FakeStore {
    std::vector<std::optional<study::CaseResult>> stored;
    std::mutex mutex;
    std::vector<std::size_t> runs;   // indices, in start order
    std::vector<int> kernel_threads; // as handed to each run
    std::function<study::CaseResult(std::size_t, const std::atomic<bool>&)> behaviour;

    explicit FakeStore(std::size_t n) : stored(n) {}

    study::CaseStore store() {
        study::CaseStore s;
        s.stored = [this](std::size_t i) { return stored.at(i); };
        s.run = [this](std::size_t i, int threads, const std::atomic<bool>& stop) {
            {
                const std::lock_guard lock(mutex);
                runs.push_back(i);
                kernel_threads.push_back(threads);
            }
            if (behaviour) return behaviour(i, stop);
            study::CaseResult r;
            r.index = i;
            r.status = CaseStatus::completed;
            r.steps = static_cast<std::int64_t>(i);
            return r;
        };
        return s;
    }
};

study::CaseResult with_status(std::size_t i, CaseStatus s) {
    study::CaseResult r;
    r.index = i;
    r.status = s;
    return r;
}

} // namespace

TEST_CASE("threads go to cases first, then to the kernel of each case", "[study][scheduler]") {
    using study::plan_threads;
    CHECK(plan_threads(8, 100).pool == 8);
    CHECK(plan_threads(8, 100).kernel_threads == 1);
    CHECK(plan_threads(8, 2).pool == 2);
    CHECK(plan_threads(8, 2).kernel_threads == 4);
    CHECK(plan_threads(8, 1).pool == 1);
    CHECK(plan_threads(8, 1).kernel_threads == 8);
    CHECK(plan_threads(8, 3).kernel_threads == 2); // 3 cases, 2 kernel threads each
    CHECK(plan_threads(8, 3, 2).pool == 2);        // 2 ranks: 2 cases per rank at most
    CHECK(plan_threads(8, 3, 2).kernel_threads == 4);
    CHECK(plan_threads(1, 0).pool == 1);
    CHECK(plan_threads(0, 5).kernel_threads == 1);
}

TEST_CASE("longest first, ties by index", "[study][scheduler]") {
    const std::vector<double> cost{1.0, 5.0, 3.0, 5.0, 0.5};
    const std::vector<std::size_t> all{0, 1, 2, 3, 4};
    CHECK(study::longest_first(all, cost) == std::vector<std::size_t>{1, 3, 2, 0, 4});
    const std::vector<std::size_t> some{4, 2, 0};
    CHECK(study::longest_first(some, cost) == std::vector<std::size_t>{2, 0, 4});
}

TEST_CASE("shards partition the study deterministically and balance the cost", "[study][runner]") {
    std::vector<double> cost(101);
    for (std::size_t i = 0; i < cost.size(); ++i) cost[i] = 1.0 + static_cast<double>(i % 7);
    const std::size_t n_shards = 4;
    std::vector<int> owner(cost.size(), -1);
    std::vector<double> load(n_shards, 0.0);
    for (std::size_t s = 1; s <= n_shards; ++s) {
        const std::vector<std::size_t> mine = study::shard_cases(cost, {s, n_shards});
        CHECK(std::is_sorted(mine.begin(), mine.end()));
        CHECK(mine == study::shard_cases(cost, {s, n_shards})); // deterministic
        for (const std::size_t i : mine) {
            CHECK(owner[i] == -1); // disjoint
            owner[i] = static_cast<int>(s);
            load[s - 1] += cost[i];
        }
    }
    CHECK(std::count(owner.begin(), owner.end(), -1) == 0); // complete
    const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
    for (const double l : load) CHECK(std::abs(l - total / n_shards) <= 7.0); // within one case
    // Equal costs: round robin.
    const std::vector<double> flat(6, 1.0);
    CHECK(study::shard_cases(flat, {2, 3}) == std::vector<std::size_t>{1, 4});
    CHECK(study::shard_cases(flat, {1, 1}).size() == 6);

    CHECK(study::parse_shard("3/8").index == 3);
    CHECK(study::parse_shard("3/8").count == 8);
    CHECK_THROWS_AS(study::parse_shard("0/8"), std::invalid_argument);
    CHECK_THROWS_AS(study::parse_shard("9/8"), std::invalid_argument);
    CHECK_THROWS_AS(study::parse_shard("3"), std::invalid_argument);
    CHECK_THROWS_AS(study::parse_shard("a/b"), std::invalid_argument);
}

TEST_CASE("resume policy", "[study][runner]") {
    using study::needs_run;
    const study::RunPolicy plain;
    study::RunPolicy retry;
    retry.retry_failed = true;
    study::RunPolicy force;
    force.force = true;
    CHECK(needs_run(std::nullopt, plain));
    CHECK_FALSE(needs_run(with_status(0, CaseStatus::completed), plain));
    CHECK_FALSE(needs_run(with_status(0, CaseStatus::diverged), plain));
    CHECK_FALSE(needs_run(with_status(0, CaseStatus::failed), plain));
    CHECK(needs_run(with_status(0, CaseStatus::failed), retry));
    CHECK_FALSE(needs_run(with_status(0, CaseStatus::completed), retry));
    CHECK(needs_run(with_status(0, CaseStatus::interrupted), plain));
    CHECK(needs_run(with_status(0, CaseStatus::completed), force));
}

TEST_CASE("every case runs exactly once on several threads", "[study][runner]") {
    const std::size_t n = 200;
    FakeStore fake(n);
    fake.behaviour = [](std::size_t i, const std::atomic<bool>&) {
        std::this_thread::sleep_for(std::chrono::microseconds(200 * (i % 5)));
        return with_status(i, i % 17 == 3 ? CaseStatus::diverged : CaseStatus::completed);
    };
    std::vector<double> cost(n);
    for (std::size_t i = 0; i < n; ++i) cost[i] = static_cast<double>(i % 5);
    study::StudyRunOptions options;
    options.jobs = 4;
    std::size_t reports = 0;
    bool saw_final = false;
    options.progress = [&](const study::StudyProgress& p) {
        ++reports;
        saw_final = p.final;
    };
    const study::StudyRunReport report = study::run_study(cost, fake.store(), options);
    REQUIRE(fake.runs.size() == n);
    CHECK(std::set<std::size_t>(fake.runs.begin(), fake.runs.end()).size() == n);
    REQUIRE(report.rows.size() == n);
    for (std::size_t i = 0; i < n; ++i) {
        REQUIRE(report.rows[i].has_value());
        CHECK(report.rows[i]->index == i);
    }
    CHECK(report.counts.done == n);
    CHECK(report.counts.diverged == 12);
    CHECK(report.counts.completed == n - 12);
    CHECK(report.counts.running == 0);
    CHECK(report.failed == 0);
    CHECK_FALSE(report.interrupted);
    CHECK(saw_final);
    CHECK(reports >= 1);
    for (const int t : fake.kernel_threads) CHECK(t == 1); // 200 cases on 4 threads
}

TEST_CASE("one thread runs the longest expected case first", "[study][runner]") {
    FakeStore fake(5);
    const std::vector<double> cost{1.0, 9.0, 3.0, 7.0, 3.0};
    study::StudyRunOptions options;
    options.jobs = 1;
    study::run_study(cost, fake.store(), options);
    CHECK(fake.runs == std::vector<std::size_t>{1, 3, 2, 4, 0});
}

TEST_CASE("few cases give their threads to the kernel", "[study][runner]") {
    FakeStore fake(2);
    const std::vector<double> cost{1.0, 1.0};
    study::StudyRunOptions options;
    options.jobs = 6;
    study::run_study(cost, fake.store(), options);
    CHECK(fake.kernel_threads == std::vector<int>{3, 3});
}

TEST_CASE("resume skips final cases, reruns interrupted ones, keeps stored rows",
          "[study][runner]") {
    const std::size_t n = 10;
    FakeStore fake(n);
    for (std::size_t i = 0; i < n; i += 2) fake.stored[i] = with_status(i, CaseStatus::completed);
    fake.stored[1] = with_status(1, CaseStatus::failed);
    fake.stored[3] = with_status(3, CaseStatus::interrupted);
    const std::vector<double> cost(n, 1.0);
    study::StudyRunOptions options;
    options.jobs = 2;
    study::StudyRunReport report = study::run_study(cost, fake.store(), options);
    CHECK(std::set<std::size_t>(fake.runs.begin(), fake.runs.end()) ==
          std::set<std::size_t>{3, 5, 7, 9});
    CHECK(report.counts.skipped == 6);
    CHECK(report.counts.to_run == 4);
    CHECK(report.failed == 1); // the stored failure still counts (exit code 1)
    CHECK(report.rows[1]->status == CaseStatus::failed);
    CHECK(report.rows[3]->status == CaseStatus::completed);

    fake.runs.clear();
    options.policy.retry_failed = true;
    report = study::run_study(cost, fake.store(), options);
    CHECK(fake.runs == std::vector<std::size_t>{1, 3, 5, 7, 9});
    CHECK(report.failed == 0);

    fake.runs.clear();
    options.policy.force = true;
    options.shard = {2, 3};
    report = study::run_study(cost, fake.store(), options);
    CHECK(std::set<std::size_t>(fake.runs.begin(), fake.runs.end()) ==
          std::set<std::size_t>{1, 4, 7});
    CHECK(report.rows.size() == n); // other shards' rows come from the store
    CHECK(report.rows[0]->status == CaseStatus::completed);
}

TEST_CASE("a stop interrupts running cases and hands out no more", "[study][runner]") {
    const std::size_t n = 20;
    FakeStore fake(n);
    std::atomic<bool> stop{false};
    std::atomic<int> started{0};
    fake.behaviour = [&](std::size_t i, const std::atomic<bool>& halt) {
        if (++started == 2) stop = true; // SIGTERM while two cases run
        while (!halt.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return with_status(i, CaseStatus::interrupted);
    };
    const std::vector<double> cost(n, 1.0);
    study::StudyRunOptions options;
    options.jobs = 2;
    options.stop = &stop;
    const auto t0 = std::chrono::steady_clock::now();
    const study::StudyRunReport report = study::run_study(cost, fake.store(), options);
    CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5));
    CHECK(fake.runs.size() == 2); // nothing after the stop
    CHECK(report.interrupted);
    CHECK(report.unfinished == n);
    CHECK(report.counts.interrupted == 2);
    std::size_t pending = 0;
    for (const auto& row : report.rows) pending += row.has_value() ? 0 : 1;
    CHECK(pending == n - 2);
}

TEST_CASE("a case that throws is recorded as failed, the others run", "[study][runner]") {
    FakeStore fake(6);
    fake.behaviour = [](std::size_t i, const std::atomic<bool>&) -> study::CaseResult {
        if (i == 2) throw std::runtime_error("disk on fire");
        return with_status(i, CaseStatus::completed);
    };
    const std::vector<double> cost(6, 1.0);
    study::StudyRunOptions options;
    options.jobs = 3;
    const study::StudyRunReport report = study::run_study(cost, fake.store(), options);
    CHECK(fake.runs.size() == 6);
    REQUIRE(report.rows[2].has_value());
    CHECK(report.rows[2]->status == CaseStatus::failed);
    CHECK(report.rows[2]->message == "disk on fire");
    CHECK(report.failed == 1);
    CHECK(report.counts.completed == 5);
    CHECK_FALSE(report.interrupted);
}
