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

// t_end / dt as a double: the step count without the int64 overflow of absurd inputs.
double step_count(const model::CaseSpec& spec);

// Memory one running case needs, an upper estimate [bytes]: the time loop's vortex arrays
// sized once for every step (model/simulation.cpp: 9 doubles per vortex; the wake evaluator
// 20 more, model/aerodynamics.cpp), the FMM tree when it is used (about 20 doubles per vortex),
// the largest wake snapshot buffered by the case writer (3 doubles per vortex), the recorded
// histories of the metrics (4 doubles per stored row) and a fixed part for HDF5's caches and
// the writer's chunks (16 MB).
double expected_memory(const model::CaseSpec& spec);

} // namespace wakesweep::study
