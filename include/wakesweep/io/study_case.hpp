#pragma once
// One case of a study on disk (DIR/cases/<id>.h5): the function the study engine is handed to
// run and store a case, and the look-up a resume trusts.
//
// The file is an ordinary case file (docs/case-file.md, written through `.part` + rename by
// io::CaseWriter) whose root attributes, after status/message/steps/wakesweep_version/config,
// are: the linear.* values of io::linear_attributes, then
//   case_id, case_hash (text, 16 hex digits, equal: the id is the hash), case_index (the
//   position in the sweep), study (the study name), wall_time [s] (simulation only), and
//   metrics.<name> for every study metric (study/metrics.hpp; NaN where undefined).
// So the index can be rebuilt from the case files alone.

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/checkpoint.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>

namespace wakesweep::io {

struct StudyCaseLabel {
    std::string study;     // study name
    std::size_t index = 0; // case index in the sweep [-]
    std::string id;        // case id = hash (16 hex digits)
};

// Simulates `spec` and writes `path` (via `path`.part). A failure inside the simulation is
// recorded in the file (status failed); when the file itself cannot be written the result is
// status failed with the reason and no file is left. Never throws for either.
// resume: when `path` holds this case interrupted (resumable_case_file), the run continues
// from its checkpoint, its histories and snapshots copied first, so that the file ends as the
// uninterrupted run's; otherwise (or resume false: --force) it runs from t = 0.
// restart: continue from this state (a continuation step of an adaptive study; the caller has
// checked model::restart_conflict) instead of motion.initial; `restart_from` names its case
// (root attributes restart.from, restart.time, restart.step as `wakesweep case --restart`).
study::CaseResult run_study_case(const model::CaseSpec& spec, const std::string& path,
                                 const StudyCaseLabel& label,
                                 const std::atomic<bool>* stop = nullptr, bool durable = true,
                                 bool resume = true, const model::Checkpoint* restart = nullptr,
                                 const std::string& restart_from = {});

// Whether `path` is an interrupted run of case `hash` = `spec` that a resume may continue: a
// finished case file (renamed from its .part, so whole) of status interrupted, this case_hash,
// written by this build (io::build_id: the same numerics), reading back whole (checksums),
// with a checkpoint group and the same resolved config as `spec` (solver.threads aside).
// Never throws: anything else gives false, and the case runs from t = 0.
bool resumable_case_file(const std::string& path, const std::string& hash,
                         const model::CaseSpec& spec) noexcept;

// The stored row of case `index` if the file at `path` can be trusted: it opens as a finished
// case file (io::read_case_info ok), its status is one of the four, and its case_hash is
// `hash`. Otherwise nullopt (missing, truncated, corrupt, unfinished, or another case's file),
// and the case runs again. Never throws.
std::optional<study::CaseResult> read_study_case(const std::string& path, std::size_t index,
                                                 const std::string& hash) noexcept;

} // namespace wakesweep::io
