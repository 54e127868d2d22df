#pragma once
// Study files: a `base:` case and a `sweep:` of overrides, read into the list of resolved
// cases, all validated before anything runs (grammar in docs/study-file.md).
//
//   study: {name: flutter_scan, seed: 1, description: "..."}   # all optional
//   base: { ...a case, the case-file schema (config.hpp)... }   # optional: all defaults
//   flutter:                           # optional: a flutter-boundary search (below)
//     speed: {min: 20.0, max: 34.0}    # search range of flow.u_inf [m/s], 0 < min < max
//     tolerance: 0.01                  # relative, on the flutter speed, (0, 0.5]; default 0.01
//     scan: 3                          # speeds of the first round, 2..100; default 3
//     max_evaluations: 12              # per point, >= scan; default max(12, scan + 4)
//     max_alpha_deg: 10.0              # |alpha - alpha_e| ending an evaluation as diverged [deg]
//   sweep:                             # required unless there is a flutter block; not empty
//     grid:  {KEY: VALUES, ...}        # cartesian product, one factor per key
//     zip:   {KEY: VALUES, ...}        # advanced together (equal lengths); or a list of such
//                                      # maps (several zip groups)
//     list:  [{KEY: VALUE, ...}, ...]  # explicit cases (one factor)
//     lhs:   {samples: N, seed: S, bounds: {KEY: [LO, HI], ...}}   # Latin hypercube
//   VALUES: a YAML list of values, or one generator
//     {linspace: [START, STOP, NUM]}   {logspace: [START_EXP, STOP_EXP, NUM]}
//     {geomspace: [START, STOP, NUM]}  {range: [START, STOP, STEP]}
// KEY is a dotted case key ("flow.u_inf"); output.* and solver.threads cannot be swept (they
// do not change a case: they are not part of its id). The factors are the grid keys, the zip
// groups, the list and the lhs in the order they are written; the cases are their product,
// the LAST factor varying fastest. Generated values go through the case parser like written
// ones.
//
// With a flutter block the cases are the boundary points (the sweep's cases, or the base alone
// without a sweep); flow.u_inf cannot be swept, every point must be aeroelastic, its
// section.equilibrium.alpha_deg defaults to 0 (about alpha_e = 0 unless set) and it must not
// start at rest at its equilibrium (nothing would move). The search itself is
// study/flutter_search.hpp; its evaluations are flutter_evaluation cases.
//
// Every error is an InputError "FILE:LINE:COL: error: ...; expected ..." pointing into the
// study file: at the offending key or value of the sweep, at the base key a case rejects, or,
// for a value a generator made, at the generator.

#include "wakesweep/io/input_error.hpp"
#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/study/bifurcation.hpp"
#include "wakesweep/study/flutter_search.hpp"
#include "wakesweep/study/study.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace wakesweep::io {

// The study types live in the study layer (study/study.hpp); io reads them from files.
using study::Study;
using study::StudyCase;
using study::StudyLimits;

// Evaluation `index` of an adaptive study (study/adaptive_study.hpp): the case `spec`, its id
// the hash of its parameters and `swept` the canonical values of `keys` (the study's swept
// keys and the keys the study kind varies, e.g. flutter_evaluation_keys).
StudyCase evaluation_case(const model::CaseSpec& spec, std::size_t index,
                          const std::vector<std::string>& keys);
// Evaluation `index` of a continuation (a bifurcation step's segment): evaluation_case, and
// when it starts from the checkpoint of the case `restart_id` its id is the hash of its
// parameters and restart.from = restart_id (the same parameters from another state are
// another case).
StudyCase continuation_case(const model::CaseSpec& spec, std::size_t index,
                            const std::vector<std::string>& keys, const std::string& restart_id);
// The columns of a bifurcation study's evaluations: the swept keys, the parameter, solver.t_end.
std::vector<std::string> bifurcation_evaluation_keys(const Study& study);
// Evaluation `index` of a flutter study: boundary point `point` at flow.u_inf = speed [m/s],
// its id the hash of those parameters and `swept` the values of flutter_evaluation_keys.
StudyCase flutter_evaluation(const Study& study, std::size_t point, double speed,
                             std::size_t index);
// The columns of a flutter study's evaluations: the swept keys, then flow.u_inf.
std::vector<std::string> flutter_evaluation_keys(const Study& study);

struct StudyLoadOptions {
    bool ignore_limits = false; // skip the StudyLimits checks (not the hard ones: k_max_cases)
    // When set, each case is handed to it as it is resolved and `cases` stays empty: a plan of a
    // big study in bounded memory.
    // Its first argument is the study read so far (everything but `cases`).
    std::function<void(const Study&, const StudyCase&)> on_case;
};

// The same bounds for one case file (`wakesweep case`): throws InputError at the file's
// solver.t_end (or dt, or its first line) when `spec` is over `limits`.
void check_case_limits(const model::CaseSpec& spec, const std::string& path,
                       const StudyLimits& limits = {});

// Reads, parses and validates a study file; throws InputError (also when it cannot be read).
Study load_study(const std::string& path, const StudyLoadOptions& options = {});

// The same from YAML text; `filename` is used in messages and for the default name.
Study parse_study_text(const std::string& text, const std::string& filename,
                       const StudyLoadOptions& options = {});

} // namespace wakesweep::io
