#pragma once
// The expected cost of a case, for scheduling longest first, for `wakesweep plan` and for the
// ETA. Every step adds one wake vortex, and the loads and (free wake) the vortex velocities of
// a step with k vortices cost O(k) to O(k^2), so a case of n = round(t_end / dt) steps costs
// about
//     c0 + c2 n^2 + c3 n^3 / 3      [s on one core]
// (c3 = 0 for a flat wake, whose vortices do not move each other), with constants fitted to
// wall times of 50..1200-step cases measured on the 2-core reference machine (Debian 12,
// g++ 12 -O3, one kernel thread; docs/study-file.md). Cases that diverge stop early; only the
// ranking matters for the schedule, and the ETA is rescaled by the measured rate as cases end.

#include "wakesweep/model/case_spec.hpp"

#include <cstdint>

namespace wakesweep::study {

// round(t_end / dt), as model::Simulation counts steps.
std::int64_t expected_steps(const model::CaseSpec& spec);

// Expected wall time of the case on one core [s].
double expected_cost(const model::CaseSpec& spec);

} // namespace wakesweep::study
