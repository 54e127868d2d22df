#include "wakesweep/study/cost.hpp"

#include <cmath>

namespace wakesweep::study {

namespace {
// Fitted to the paper's section at dt = 1e-3..2e-3 on the shared 2-core machine: 200 to
// 1200-step cases one at a time (free and flat wake), and the default study's 1000- and
// 2000-step cases two at a time (-j 2, where they share the caches and run ~1.5x slower);
// within about 30 % of both, which is what ranking and ETAs need.
constexpr double k_c0 = 2.0e-3;      // start-up of a case [s]
constexpr double k_c2_free = 7.0e-7; // per step and vortex, free wake [s]
constexpr double k_c3_free = 5.5e-9; // per vortex pair and step, free wake [s]
constexpr double k_c2_flat = 0.9e-6; // per step and vortex, flat wake [s]
} // namespace

std::int64_t expected_steps(const model::CaseSpec& spec) {
    if (!(spec.solver.dt > 0.0) || !std::isfinite(spec.solver.t_end)) return 0;
    return static_cast<std::int64_t>(std::llround(spec.solver.t_end / spec.solver.dt));
}

double expected_cost(const model::CaseSpec& spec) {
    const auto n = static_cast<double>(expected_steps(spec));
    if (spec.solver.wake == model::WakeModel::flat) return k_c0 + k_c2_flat * n * n;
    return k_c0 + k_c2_free * n * n + k_c3_free * n * n * n / 3.0;
}

} // namespace wakesweep::study
