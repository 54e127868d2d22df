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

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace wakesweep::io {

// Resource bounds checked for every case before anything runs (study key `limits:`, every
// entry optional; `run`/`plan --ignore-limits` skips them): a typo such as `t_end: 1e6` stops
// with its position instead of filling the node's memory.
struct StudyLimits {
    std::int64_t max_steps = 1'000'000; // limits.max_steps: t_end/dt of a case [-]
    double max_case_memory_mb = 4096.0; // limits.max_case_memory_mb: study::expected_memory [MB]
    std::size_t max_cases = 1'000'000;  // limits.max_cases: cases of the study (grid product) [-]
};

// One case of a study.
struct StudyCase {
    std::size_t index = 0;          // position in the sweep's expansion order [-]
    model::CaseSpec spec;           // the resolved case
    std::string id;                 // study::case_hash of its parameters: 16 hex digits
    std::vector<std::string> swept; // canonical value text of each swept key (Study order)
};

struct Study {
    std::string file;                    // path of the study file (for messages)
    std::string name;                    // study.name; default: the file name without .yaml
    std::uint64_t seed = 0;              // study.seed (default seed of lhs) [-]
    std::string description;             // study.description
    std::vector<std::string> swept_keys; // every swept key, in order of first appearance
    std::vector<std::string> factors;    // one line per factor: "grid flow.u_inf: 26 values"
    std::vector<StudyCase> cases;        // in expansion order (flutter: the boundary points)
    std::optional<study::FlutterSettings> flutter;         // the flutter: block, if any
    std::optional<study::BifurcationSettings> bifurcation; // the bifurcation: block, if any
    // bifurcation_specs[p][v]: case p of the sweep with the parameter at bifurcation->values[v]
    std::vector<std::vector<model::CaseSpec>> bifurcation_specs;
    StudyLimits limits;         // the limits: block (or the defaults)
    std::size_t case_count = 0; // cases of the study (also when streamed)
    // The resolved study (DIR/study.resolved.yaml): a study file again, with the base case written
    // out in full (every default filled in) and the sweep as given; it gives the same cases.
    std::string resolved_yaml;
};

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
    std::function<void(const struct Study&, const StudyCase&)> on_case;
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
