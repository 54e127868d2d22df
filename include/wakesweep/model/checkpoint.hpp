#pragma once
// The whole state a Simulation needs to continue bit for bit (docs/case-file.md, group
// `checkpoint`): the state at the start of step `step`, before anything of that step is done.
// Simulation::checkpoint() gives it where run() ended (the last step, a stop, a divergence);
// Simulation::restart_from() makes the next run() continue from it. The time loop computes
// t = step * dt from the step index, so a run of the same dt continued from a checkpoint takes
// the very times (and decimation of its outputs, step % history_every, step % wake_every) of
// one run that never stopped.

#include "wakesweep/model/case_spec.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace wakesweep::model {

struct Checkpoint {
    std::int64_t step = 0;  // steps taken before this state [-]
    double time = 0;        // step * dt [s]
    double dt = 0;          // time step of the run that wrote it [s]
    double shed_offset = 0; // delta of zeta* = R (1 + delta) of that run [-]
    // Kelvin's constant: body plus wake circulation, motion.initial.Gamma_b of the first run.
    double Gamma_b0 = 0; // [m^2/s]
    // Structure (aeroelastic cases; the prescribed motion's kinematics at `time` otherwise).
    double Hx = 0, Hz = 0, alpha = 0;             // [m], [m], [rad]
    double Hx_dot = 0, Hz_dot = 0, alpha_dot = 0; // [m/s], [m/s], [rad/s]
    // The convected wake vortices, oldest first (after any far-wake amalgamation). In the
    // fixed-position scheme the vortex released at the start of `step` is not among them: a
    // restart releases it again from the state, as the uninterrupted run does.
    std::vector<double> x, z, gamma; // [m], [m], [m^2/s]
    // The nascent vortex at the trailing edge (stage_kutta): its position at this state, and
    // its strength, 0 exactly after a release (every step but the first starts so); NaN when
    // it is still to be set by the Kutta condition (step 0, or no nascent vortex:
    // fixed_position).
    double nascent_x = 0, nascent_z = 0, nascent_gamma = 0; // [m], [m], [m^2/s]
    // Runge-Kutta-weighted loads of the step that ended at `time` (the history row at `time`
    // is their mean with the next step's); loads_valid false at step 0.
    bool loads_valid = false;
    double Fn = 0, Ft = 0, M = 0, leading_edge_suction = 0; // [N/m], [N/m], [N], [N/m]
};

// Why a run of `next` cannot continue from checkpoint `c` written by a run of `previous`, one
// sentence naming the key; "" when it can. What may change and what not: docs/case-file.md,
// "Restart". The state has to mean the same thing (chord, motion, wake model, shedding
// scheme, vortex core, far wake, time step), and next's t_end must lie after the checkpoint.
std::string restart_conflict(const CaseSpec& previous, const Checkpoint& c, const CaseSpec& next);

} // namespace wakesweep::model
