#pragma once
// How a simulation reports what it computes. The model never writes files or prints: io
// implements Observer (case files), tests implement it to collect samples.

#include <cstdint>
#include <span>
#include <string>

namespace wakesweep::model {

// One row of the time histories. Kinematics and circulation are those of the state at `time`.
// The loads are what the equations of motion integrate, centred on `time`: the mean of the
// Runge-Kutta-weighted stage loads of the step before and the step after it (one of them at
// the first and last rows); a point-vortex wake makes the load at any single stage saw-tooth
// with the step (docs/numerics.md). Units are in the comments; HDF5 datasets carry the names.
struct HistorySample {
    double time = 0;                 // [s]
    double Hx = 0, Hz = 0;           // midchord position [m]
    double alpha = 0;                // angle of attack, nose up positive [rad]
    double Hx_dot = 0, Hz_dot = 0;   // [m/s]
    double alpha_dot = 0;            // [rad/s]
    double Gamma_b = 0;              // body circulation, counter-clockwise positive [m^2/s]
    double Fn = 0;                   // pressure force along the plate normal n [N/m]
    double Ft = 0;                   // pressure force along tau (towards the leading edge) [N/m]
    double leading_edge_suction = 0; // suction force at the leading edge, along tau [N/m]
    double M = 0;                    // moment about the midchord, nose up positive [N]
    double lift = 0;                 // pressure force normal to the free stream [N/m]
    double drag = 0;                 // pressure force along the free stream [N/m]
    // Runge-Kutta-weighted mean of Fn over the step ending at `time` (NaN at 0) [N/m]
    double Fn_rk = 0;
    double M_rk = 0;             // the same for M [N]
    std::int64_t n_vortices = 0; // wake vortices, nascent one included [-]
};

// A wake snapshot: physical positions and circulations of every wake vortex.
struct WakeSnapshot {
    double time = 0;               // [s]
    std::span<const double> x;     // [m]
    std::span<const double> z;     // [m]
    std::span<const double> gamma; // circulation, counter-clockwise positive [m^2/s]
};

enum class CaseStatus { completed, diverged, failed, interrupted };

inline const char* to_string(CaseStatus s) {
    switch (s) {
    case CaseStatus::completed:
        return "completed";
    case CaseStatus::diverged:
        return "diverged";
    case CaseStatus::failed:
        return "failed";
    case CaseStatus::interrupted:
        return "interrupted";
    }
    return "failed";
}

struct CaseOutcome {
    CaseStatus status = CaseStatus::completed;
    std::string message;
    std::int64_t steps = 0;
};

class Observer {
  public:
    virtual ~Observer() = default;
    virtual void history(const HistorySample& sample) = 0;
    virtual void wake(const WakeSnapshot& snapshot) = 0;
};

} // namespace wakesweep::model
