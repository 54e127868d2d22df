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
// A flutter study (study_config.hpp) indexes its evaluations on `case` (the swept keys and
// flow.u_inf as columns, index = order of evaluation) and adds the group `flutter` with the
// dimension `point`, one row per boundary point, variables in this order:
//   point (int64), id (the point's id without flow.u_inf: the hash of its base parameters),
//   every swept key (as above), status (found | stable_in_range | unstable_at_min |
//   unconverged | failed | searching), kind (flutter | divergence | unknown | none), message,
//   n_evaluations (int64), flutter_speed, flutter_speed_uncertainty, flutter_speed_low,
//   flutter_speed_high [m/s], flutter_frequency_hz, flutter_frequency_hz_uncertainty [Hz],
//   divergence_speed, divergence_speed_uncertainty [m/s], linear_flutter_speed_pk [m/s],
//   linear_flutter_frequency_hz_pk [Hz] (p-k), linear_divergence_speed [m/s], ratio [1].
// flutter_* hold the onset when its kind is flutter or unknown, divergence_* when it is
// divergence (the other pair NaN); _low/_high are the bracket's ends (the stable and the
// unstable sample); ratio is the onset over the linear speed of the same kind. DIR/flutter.csv
// has the same columns.
// Both files are written to a unique `.part` and renamed, so a reader never sees half a file
// and concurrent shards of one study do not clash (the last to finish wins).

#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/bifurcation.hpp"
#include "wakesweep/study/flutter_search.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <optional>
#include <string>
#include <vector>

namespace wakesweep::io {

// The boundary of a flutter study: its points (the Study as read), one result and the linear
// reference (study::point_linear_reference) per point.
struct FlutterIndex {
    const Study* points = nullptr;
    std::vector<study::FlutterBoundary> boundaries;
    std::vector<model::LinearReference> linear;
};

// The map of a bifurcation study (docs/study-file.md, "Bifurcation maps"): its points (the
// Study as read), the branches' steps [point][branch][step], the evaluations (for the case
// ids) and the linear reference of every point at every value [point][value] (the describing
// function's LCO beside).
struct BifurcationIndex {
    const Study* points = nullptr;
    std::vector<std::string> branches; // "up", "down"
    std::vector<std::vector<std::vector<study::BifurcationStep>>> steps;
    const std::vector<StudyCase>* evaluations = nullptr;
    std::vector<std::vector<model::LinearReference>> linear;
};

// rows: one per case of `study` (nullopt = pending); for a flutter study `study` lists the
// evaluations (flutter_evaluation) and `flutter` the boundary; for a bifurcation study the
// evaluations (continuation_case) and `bifurcation` the map (group `bifurcation` of study.h5,
// DIR/bifurcation.csv). Throws std::runtime_error on I/O errors.
void write_study_index(const std::string& directory, const Study& study,
                       const std::vector<std::optional<study::CaseResult>>& rows,
                       const FlutterIndex* flutter = nullptr,
                       const BifurcationIndex* bifurcation = nullptr);

} // namespace wakesweep::io
