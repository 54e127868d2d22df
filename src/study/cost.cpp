#include "wakesweep/study/cost.hpp"

#include <cmath>

namespace wakesweep::study {

namespace {
// Fitted on 2-core Debian 12 (g++ 12 -O3, 1 kernel thread), see bench/bench_study.sh.
constexpr double k_c0 = 0.01;   // start-up and file [s]
constexpr double k_c1 = 5.0e-5; // per step [s]
constexpr double k_c3 = 4.5e-9; // per vortex pair and step [s]
} // namespace

std::int64_t expected_steps(const model::CaseSpec& spec) {
    if (!(spec.solver.dt > 0.0) || !std::isfinite(spec.solver.t_end)) return 0;
    return static_cast<std::int64_t>(std::llround(spec.solver.t_end / spec.solver.dt));
}

double expected_cost(const model::CaseSpec& spec) {
    const auto n = static_cast<double>(expected_steps(spec));
    return k_c0 + k_c1 * n + k_c3 * n * n * n / 3.0;
}

} // namespace wakesweep::study
