#pragma once
// The expected cost of a case, for scheduling longest first, for `wakesweep plan` and for the
// ETA. Every step adds one wake vortex, and a step with k vortices costs O(k^2) (vortex
// velocities and the c-/c+ double sums of the loads, four Runge-Kutta stages), so a case of
// n = round(t_end / dt) steps costs about
//     c0 + c1 n + c3 n^3 / 3      [s on one core]
// with constants measured on the reference machine (bench/bench_study.sh prints the fit).
// Cases that diverge stop early; only the ranking matters for the schedule, and the ETA is
// rescaled by the measured rate as cases finish.

#include "wakesweep/model/case_spec.hpp"

#include <cstdint>

namespace wakesweep::study {

// round(t_end / dt), as model::Simulation counts steps.
std::int64_t expected_steps(const model::CaseSpec& spec);

// Expected wall time of the case on one core [s].
double expected_cost(const model::CaseSpec& spec);

} // namespace wakesweep::study
