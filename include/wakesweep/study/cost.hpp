#pragma once
// The expected cost of a case, for scheduling longest first, for `wakesweep plan` and for the
// ETA: the sum over its steps of the cost of one step with the wake the case has then,
//     c0 + sum_k step_cost(N_k)      [s on one core],
// with N_k the wake vortices after k steps (expected_vortices):
//   - full wake: N_k = k + 1 (a vortex shed per step);
//   - far wake (solver.far_wake.distance D > 0, far_wake.hpp): the vortices shed within the
//     last D chords of travel, n_D = D l / (U dt), plus the amalgamated far wake, which keeps
//     about D / (2 spacing) vortices and gains one per sign change of the shed circulation,
//     two per cycle of the motion (the pitch or plunge frequency; aeroelastic: the mean of the
//     plunge and pitch frequencies), so N_k = min(k, n_D) + 1 + min(k - n_D, a + 2 f t_far);
// and the cost of a step with N vortices
//   - flat wake (vortices do not move each other, but the step still has a pair term):
//     b_flat N + p_flat N^2;
//   - free wake, direct sums (kernel direct, reference, or auto below model::wake_fmm_preferred):
//     b N + p N^2 (the pair sums);
//   - free wake, FMM (kernel fmm, or auto from the crossover on): s_fmm + b_fmm N.
// The constants are fitted to measured runs (cost.cpp says which). Cases that diverge stop
// early; only the ranking matters for the schedule, and the ETA is rescaled by the measured
// rate as cases end.

#include "wakesweep/model/case_spec.hpp"

#include <cstdint>

namespace wakesweep::study {

// round(t_end / dt), as model::Simulation counts steps.
std::int64_t expected_steps(const model::CaseSpec& spec);

// Expected wall time of the case on one core [s]: c0 + expected_cost_between(spec, 0, steps).
double expected_cost(const model::CaseSpec& spec);

// Expected wall time on one core of the case's steps from `from` to `to` (step counts; a
// resumed case continues from its checkpoint's step with the wake it had there) [s].
double expected_cost_between(const model::CaseSpec& spec, double from, double to);

// Expected wake vortices after `steps` steps, nascent one included (the history n_vortices).
double expected_vortices(const model::CaseSpec& spec, double steps);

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
