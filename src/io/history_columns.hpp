#pragma once
// The case file's history columns (root datasets on dimension `time`, docs/case-file.md): one
// table that the writer (case_writer.cpp) and the replay of a resumed case
// (checkpoint_file.cpp) both follow, so that a column cannot be written and not read back.
// Private to io (the engine tests include it to check against it).

#include "wakesweep/model/observer.hpp"

#include <cstddef>
#include <cstdint>
#include <iterator>

namespace wakesweep::io::detail {

struct HistoryColumn {
    const char* name;
    const char* units;
    const char* long_name;
    // The field of model::HistorySample: exactly one of the two is set (n_vortices is the only
    // integer, stored as int64).
    double model::HistorySample::*real = nullptr;
    std::int64_t model::HistorySample::*integer = nullptr;
    bool gust_only = false; // written by gust cases only (a case without a gust keeps its file)
};

// Dataset order in the file = this order (a gust-only column comes after the others).
inline constexpr HistoryColumn k_history_columns[] = {
    {"time", "s",
     "simulation time at the end of the stored step: the kinematics are the state at this "
     "time, the loads the mean of the steps before and after it (docs/case-file.md)",
     &model::HistorySample::time},
    {"Hx", "m", "midchord position along x", &model::HistorySample::Hx},
    {"Hz", "m", "midchord position along z (up)", &model::HistorySample::Hz},
    {"alpha", "rad", "angle of attack, nose up positive", &model::HistorySample::alpha},
    {"Hx_dot", "m/s", "midchord velocity along x", &model::HistorySample::Hx_dot},
    {"Hz_dot", "m/s", "midchord velocity along z (up)", &model::HistorySample::Hz_dot},
    {"alpha_dot", "rad/s", "pitch rate, nose up positive", &model::HistorySample::alpha_dot},
    {"Gamma_b", "m2/s", "body circulation, counter-clockwise positive",
     &model::HistorySample::Gamma_b},
    {"Fn", "N/m", "pressure force along the plate normal n", &model::HistorySample::Fn},
    {"Ft", "N/m",
     "tau component (towards the leading edge) of the pressure force, = -F_tau of the "
     "paper's Eq. 25 (the trailing-edge suction); ~0 when the Kutta condition holds",
     &model::HistorySample::Ft},
    {"leading_edge_suction", "N/m",
     "leading-edge suction force, along tau (towards the leading edge)",
     &model::HistorySample::leading_edge_suction},
    {"M", "N", "pressure moment about the midchord, nose up positive", &model::HistorySample::M},
    {"lift", "N/m", "pressure force normal to the free stream", &model::HistorySample::lift},
    {"drag", "N/m", "pressure force along the free stream", &model::HistorySample::drag},
    {"Fn_rk", "N/m", "Runge-Kutta-weighted mean of Fn over the step", &model::HistorySample::Fn_rk},
    {"M_rk", "N", "Runge-Kutta-weighted mean of M over the step", &model::HistorySample::M_rk},
    {"n_vortices", "1", "number of wake vortices, nascent one included", nullptr,
     &model::HistorySample::n_vortices},
    {"gust_velocity", "m/s",
     "gust velocity w at the midchord, normal to the free stream, positive up (0 outside the "
     "gust)",
     &model::HistorySample::gust_velocity, nullptr, true},
};

// Every field of HistorySample (all 8 bytes wide) has its column: a field added to the struct
// without a line above stops the build here.
static_assert(sizeof(model::HistorySample) == std::size(k_history_columns) * 8,
              "a model::HistorySample field has no line in k_history_columns");

// The columns a case file holds: all of them in a gust case, the others otherwise.
inline bool history_column_written(const HistoryColumn& column, bool gust) {
    return gust || !column.gust_only;
}

} // namespace wakesweep::io::detail
