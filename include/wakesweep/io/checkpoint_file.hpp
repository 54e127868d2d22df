#pragma once
// The `checkpoint` group of a case file (layout in docs/case-file.md) read back, and what a
// restart or a resume needs of an older case file: its spec, its checkpoint, its histories and
// wake snapshots. io::CaseWriter::set_checkpoint writes the group.

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/checkpoint.hpp"
#include "wakesweep/model/observer.hpp"

#include <string>

namespace wakesweep::io {

// Group `checkpoint` of the case file at `path`. Throws std::runtime_error when the file has no
// such group or a part of it is missing or unreadable.
model::Checkpoint read_checkpoint(const std::string& path);

// Sends the time histories and then the wake snapshots stored in the case file at `path` to
// `observer`, in their order (a resumed run's writer then holds what the interrupted run had
// written). Throws std::runtime_error when a dataset is missing or unreadable.
void replay_case_file(const std::string& path, model::Observer& observer);

// An older case file to continue from.
struct RestartSource {
    model::CaseSpec spec;         // its resolved case (root attribute `config`)
    model::Checkpoint checkpoint; // its final state
    std::string status;           // completed | interrupted
};

// Opens `path` for a restart: a finished case file whose status is completed or interrupted
// (a diverged or failed case's state is no state to continue), that reads back whole (every
// checksum, as `wakesweep verify`) and holds a checkpoint group. Throws std::runtime_error
// with one sentence saying why not.
RestartSource load_restart_source(const std::string& path);

} // namespace wakesweep::io
