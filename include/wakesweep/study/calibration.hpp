#pragma once
// Calibration of the expected costs of study/cost.hpp to the machine at hand, for `wakesweep
// plan`: the reference constants were fitted on one machine under one load, and a plan made
// with them can be off by a factor of 3 elsewhere (or here, under another load). Two ways:
//   - a probe: a shortened copy of the study's most expensive case, run `pool` copies at a
//     time with `kernel_threads` each (as `run -j` would run them, so cache and core sharing
//     count), timed; factor = measured / expected wall time of the shortened case;
//   - the study's own finished cases: factor = sum of their measured wall_time / sum of their
//     expected costs.
// All expected costs are then multiplied by the factor. One factor for all cases: a probe of
// a few hundred steps weighs the per-vortex and pair terms of a step (cost.hpp) differently
// from a case of thousands of steps, so cases much longer than it are estimated less well than
// the machine's speed itself.
//
// Flutter studies: each boundary point runs `scan` evaluations, then typically two more rounds
// of two (flutter_search.hpp), at most max_evaluations: expected_flutter_evaluations().

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/study/flutter_search.hpp"

#include <cstddef>

namespace wakesweep::study {

struct ProbeResult {
    double factor = 1.0;    // measured / expected wall time [-]
    double seconds = 0.0;   // wall time of the probe [s]
    std::int64_t steps = 0; // steps of the shortened case [-]
    int copies = 1;         // cases run at once [-]
};

// Runs the probe on `spec` shortened to about `budget` expected seconds (at least 50 steps).
ProbeResult probe_speed(const model::CaseSpec& spec, int pool, int kernel_threads,
                        double budget = 0.4);

// Expected evaluations of one flutter boundary point, and the rounds they take.
std::size_t expected_flutter_evaluations(const FlutterSettings& f);
std::size_t expected_flutter_rounds(const FlutterSettings& f);

} // namespace wakesweep::study
