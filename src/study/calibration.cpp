#include "wakesweep/study/calibration.hpp"

#include "wakesweep/model/observer.hpp"
#include "wakesweep/model/simulation.hpp"
#include "wakesweep/study/cost.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

namespace wakesweep::study {

namespace {
class NullObserver final : public model::Observer {
  public:
    void history(const model::HistorySample&) override {}
    void wake(const model::WakeSnapshot&) override {}
};
} // namespace

ProbeResult probe_speed(const model::CaseSpec& spec, int pool, int kernel_threads, double budget) {
    model::CaseSpec probe = spec;
    const std::int64_t full = std::max<std::int64_t>(expected_steps(spec), 1);
    // The longest prefix of the case (at least 50 steps) whose expected cost fits the budget.
    std::int64_t lo = std::min<std::int64_t>(50, full), hi = full;
    const auto cost_of = [&](std::int64_t n) {
        model::CaseSpec s = spec;
        s.solver.t_end = static_cast<double>(n) * spec.solver.dt;
        return expected_cost(s);
    };
    if (cost_of(hi) <= budget) {
        lo = hi;
    } else {
        while (hi - lo > 1) {
            const std::int64_t mid = (lo + hi) / 2;
            (cost_of(mid) <= budget ? lo : hi) = mid;
        }
    }
    probe.solver.t_end = static_cast<double>(lo) * spec.solver.dt;
    probe.solver.threads = std::max(kernel_threads, 1);
    probe.output.wake_every = 0;
    const int copies = std::max(pool, 1);
    std::vector<double> wall(static_cast<std::size_t>(copies), 0.0);
    {
        std::vector<std::jthread> threads;
        for (int c = 0; c < copies; ++c)
            threads.emplace_back([&, c] {
                const auto t0 = std::chrono::steady_clock::now();
                try {
                    NullObserver none;
                    model::Simulation(probe).run(none);
                } catch (...) {
                    // an invalid case fails in `run` too; the time spent still says the speed
                }
                wall[static_cast<std::size_t>(c)] =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            });
    }
    ProbeResult r;
    r.steps = lo;
    r.copies = copies;
    double sum = 0.0;
    for (const double w : wall) {
        sum += w;
        r.seconds = std::max(r.seconds, w);
    }
    const double expected = expected_cost(probe);
    if (expected > 0.0 && sum > 0.0) r.factor = sum / copies / expected;
    return r;
}

// A point: the scan, then typically two rounds of two speeds (the estimate -+ 0.4 tolerance)
// until the bracket is the pair itself (flutter_search.hpp).
std::size_t expected_flutter_evaluations(const FlutterSettings& f) {
    return std::min(f.max_evaluations, f.scan + 4);
}

std::size_t expected_flutter_rounds(const FlutterSettings& f) {
    const std::size_t after_scan =
        expected_flutter_evaluations(f) - std::min(expected_flutter_evaluations(f), f.scan);
    return 1 + (after_scan + 1) / 2;
}

} // namespace wakesweep::study
