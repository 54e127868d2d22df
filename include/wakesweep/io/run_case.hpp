#pragma once
// Runs one case and stores it: the function the study engine is handed, and what
// `wakesweep case` calls. A failure inside the simulation is recorded in the file (status
// failed, with its message) instead of being thrown.

#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/linear_reference.hpp"
#include "wakesweep/model/observer.hpp"

#include <atomic>
#include <string>
#include <utility>
#include <vector>

namespace wakesweep::io {

struct RunCaseOptions {
    // Extra root attributes (case_id, case_hash, ...), written after the standard ones.
    std::vector<std::pair<std::string, AttributeValue>> attributes;
    const std::atomic<bool>* stop = nullptr; // polled every step; set by SIGINT/SIGTERM
    bool durable = true;                     // fsync before the rename
};

// Simulates `spec` and writes `path` (through `path`.part). Returns the outcome; throws only
// when the file itself cannot be written.
model::CaseOutcome run_case_to_file(const model::CaseSpec& spec, const std::string& path,
                                    const RunCaseOptions& options = {});

// The linear reference stored with every case: `linear.<name>` root attributes, one per
// quantity of model::LinearReference (visit_linear_reference order).
std::vector<std::pair<std::string, AttributeValue>>
linear_attributes(const model::LinearReference& linear);
// The same for `spec` (model::linear_reference; none for a prescribed motion). Throws what
// linear_reference throws.
std::vector<std::pair<std::string, AttributeValue>> linear_attributes(const model::CaseSpec& spec);

} // namespace wakesweep::io
