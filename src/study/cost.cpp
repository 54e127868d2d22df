#include "wakesweep/study/cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
    const double n = step_count(spec);
    if (n >= 9.0e18) return std::numeric_limits<std::int64_t>::max(); // not an int64 overflow
    return static_cast<std::int64_t>(n);
}

double expected_cost(const model::CaseSpec& spec) {
    const auto n = static_cast<double>(expected_steps(spec));
    if (spec.solver.wake == model::WakeModel::flat) return k_c0 + k_c2_flat * n * n;
    return k_c0 + k_c2_free * n * n + k_c3_free * n * n * n / 3.0;
}

double step_count(const model::CaseSpec& spec) {
    if (!(spec.solver.dt > 0.0) || !std::isfinite(spec.solver.t_end)) return 0.0;
    return std::round(spec.solver.t_end / spec.solver.dt);
}

double expected_memory(const model::CaseSpec& spec) {
    const double vortices = step_count(spec) + 3.0;
    constexpr double k_double = 8.0;
    double per_vortex = (9.0 + 20.0 + 3.0) * k_double;
    if (spec.solver.kernel != model::KernelKind::reference) per_vortex += 20.0 * k_double;
    const double rows = vortices / std::max(1, spec.output.history_every);
    return 16.0e6 + per_vortex * vortices + 4.0 * k_double * rows;
}

} // namespace wakesweep::study
