#pragma once
// Writes group `checkpoint` (docs/case-file.md) into a case file being written.

#include "wakesweep/io/hdf5.hpp"
#include "wakesweep/model/checkpoint.hpp"

namespace wakesweep::io::detail {

void write_checkpoint(const hdf5::Location& file, const model::Checkpoint& c);

} // namespace wakesweep::io::detail
