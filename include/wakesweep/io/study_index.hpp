#pragma once
// The study index: DIR/study.h5 (netCDF-4 compatible) and DIR/summary.csv, one row per case of
// the study, rebuilt in full at the end of every `wakesweep run` from this run's results and
// the case files (so a missing or stale index is rebuilt by running the study again; with
// nothing left to run that only reads the case files).
//
// study.h5: dimension `case` (netCDF dimension without coordinate variable, length = cases),
// variables on it, in this order:
//   index (int64), id, status, message (variable-length UTF-8 strings, netCDF NC_STRING),
//   wall_time [s] (float64), steps (int64),
//   every swept key under its dotted name ("flow.u_inf"), float64 when every value is a
//   number, else a string,
//   every metric of study/metrics.hpp (float64 with units and long_name; NaN = undefined).
// status is completed | diverged | failed | interrupted | pending (never run); a pending row
// has empty message, NaN wall_time and metrics, steps 0. Root attributes: title, study,
// study_file, description, wakesweep_version, cases, swept_keys (comma-separated).
// summary.csv: the same columns (RFC 4180 quoting, NaN as an empty field), header first.
// Both files are written to a unique `.part` and renamed, so a reader never sees half a file
// and concurrent shards of one study do not clash (the last to finish wins).

#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <optional>
#include <string>
#include <vector>

namespace wakesweep::io {

// rows: one per case of `study` (nullopt = pending). Throws std::runtime_error on I/O errors.
void write_study_index(const std::string& directory, const Study& study,
                       const std::vector<std::optional<study::CaseResult>>& rows);

} // namespace wakesweep::io
