#pragma once
// The plain description of one case. Field names are the YAML keys (case file schema in
// docs/case-file.md); values are in the units the key names (deg where it says _deg, SI
// otherwise). The model converts to radians itself. No YAML, HDF5 or printing here.

#include "wakesweep/model/kernel_kind.hpp"

#include <optional>
#include <string>

namespace wakesweep::model {

enum class MotionType { prescribed, aeroelastic };
enum class WakeModel { free, flat };
// stage_kutta: Kutta condition at every Runge-Kutta stage, nascent strength varying inside the
// step (default). fixed_position: the paper's scheme, strengths frozen inside a step.
enum class SheddingScheme { stage_kutta, fixed_position };

struct DampingSpec {
    double x = 0.0;     // structural damping ratio of lag [-]
    double z = 0.0;     // structural damping ratio of plunge [-]
    double alpha = 0.0; // structural damping ratio of pitch [-]
};

struct EquilibriumSpec {
    // Elastic equilibrium (zero spring force); each defaults to the initial position.
    std::optional<double> Hx;        // [m]
    std::optional<double> Hz;        // [m]
    std::optional<double> alpha_deg; // [deg]
};

// Structural nonlinearities of the springs (docs/model.md, "Structural nonlinearities"). All
// zero: the linear springs, bit for bit. Restoring moment k_alpha f(da), da = alpha - alpha_e:
//   f(da) = L(da) + cubic da^3 + quintic da^5,
//   L(da) = da without freeplay; with freeplay half-width d > 0 and e = da - offset,
//   L = 0 for |e| <= d, e - d for e > d, e + d for e < -d (no stiffness inside the gap).
// Plunge: k_z (dz + cubic dz^3 / l^2), dz = Hz - Hz_e.
struct PitchNonlinearSpec {
    double cubic = 0.0;        // beta: coefficient of da^3 in f [1/rad^2]
    double quintic = 0.0;      // gamma: coefficient of da^5 in f [1/rad^4]
    double freeplay_deg = 0.0; // freeplay half-width delta (0 = none) [deg]
    double offset_deg = 0.0;   // centre of the freeplay gap relative to alpha_e [deg]
};

struct PlungeNonlinearSpec {
    double cubic = 0.0; // coefficient of (dz / l)^2 dz in the plunge restoring force [-]
};

struct NonlinearSpec {
    PitchNonlinearSpec alpha; // pitch spring
    PlungeNonlinearSpec z;    // plunge spring
};

struct SectionSpec {
    double chord = 1.0;      // l [m]
    double sigma = 0.1;      // (pi/4) l^2 rho / m, added-mass ratio, Eq. 29 [-]
    double mu = 0.05;        // (pi/128) l^4 rho / J_alpha, added-inertia ratio, Eq. 29 [-]
    double f_x_hz = 12.5;    // uncoupled lag frequency omega_x / 2 pi [Hz]
    double f_z_hz = 2.5;     // uncoupled plunge frequency omega_z / 2 pi [Hz]
    double f_alpha_hz = 5.0; // uncoupled pitch frequency omega_alpha / 2 pi [Hz]
    DampingSpec damping;     // structural damping ratios
    EquilibriumSpec equilibrium;
    NonlinearSpec nonlinear; // structural nonlinearities of the pitch and plunge springs
};

struct FlowSpec {
    double u_inf = 20.0;   // free-stream speed [m/s]
    double beta_deg = 0.0; // free-stream direction, counter-clockwise from +x [deg]
    double rho = 1.225;    // fluid density [kg/m^3]
};

struct InitialSpec {
    double Hx = 0.0;            // midchord position, x [m]
    double Hz = 0.0;            // midchord position, z (up) [m]
    double alpha_deg = 0.0;     // angle of attack, clockwise (nose up) positive [deg]
    double Hx_dot = 0.0;        // [m/s]
    double Hz_dot = 0.0;        // [m/s]
    double alpha_dot_deg = 0.0; // [deg/s]
    double Gamma_b = 0.0;       // initial body circulation Gamma_b0, counter-clockwise [m^2/s]
};

struct PitchSpec {
    double amplitude_deg = 0.0; // A_alpha [deg]
    double frequency_hz = 0.0;  // f_alpha [Hz]
    double phase_deg = 0.0;     // phi_alpha [deg]
};

struct PlungeSpec {
    double amplitude = 0.0;    // A_h [m]
    double frequency_hz = 0.0; // f_h [Hz]
    double phase_deg = 0.0;    // phi_h [deg]
};

struct FreeDofs {
    bool x = true;
    bool z = true;
    bool alpha = true;
};

struct MotionSpec {
    MotionType type = MotionType::prescribed;
    InitialSpec initial;
    // prescribed: alpha(t) = alpha0 + A sin(2 pi f t + phi), Hz(t) = Hz0 + A_h sin(2 pi f_h t +
    // phi_h)
    PitchSpec pitch;
    PlungeSpec plunge;
    FreeDofs free; // aeroelastic: the degrees of freedom that move
};

struct DivergenceSpec {
    double max_alpha_deg = 60.0; // |alpha - alpha_e| beyond this ends the case as diverged [deg]
    double max_H = 10.0;         // |H - H_e| beyond this ends the case as diverged [m]
};

// Far-wake model (far_wake.hpp, docs/numerics.md): amalgamation of the vortices beyond
// `distance` chords behind the trailing edge; 0 = off (every vortex kept).
struct FarWakeSpec {
    double distance = 0.0; // [chords]
    double spacing = 0.1;  // merge spacing at `distance`, growing as (xi / distance)^2 [chords]
    // A vortex may merge with the nearest earlier vortex of its sign up to `skip` places back in
    // shedding order, over vortices of the opposite sign (the rows of an oscillating wake merge
    // within each row, which bounds its count); 0 = neighbours only (the method before).
    int skip = 2;
    // > 0: instead of the spacing law, the vortices beyond `distance` are held to at most this
    // many by merging, each step, the candidate pair whose merge changes the far field least
    // (far_wake.hpp): the count stops growing once the wake is this many vortices past the
    // distance. 0 = the spacing law.
    int max_vortices = 0;
};

struct SolverSpec {
    double dt = 1.0e-3; // time step [s]
    double t_end = 1.0; // final time [s]
    WakeModel wake = WakeModel::free;
    double vortex_core = 0.0; // Lamb-Oseen core radius, vortex-vortex terms only; 0 = point [m]
    SheddingScheme shedding = SheddingScheme::stage_kutta;
    // delta of zeta* = R (1 + delta); absent = tied to the step (see docs/numerics.md)
    std::optional<double> shed_offset;
    DivergenceSpec divergence;
    KernelKind kernel = KernelKind::direct;
    double fmm_tolerance = 1.0e-10; // FMM error bound per target, relative to sum |terms| [-]
    int threads = 0;                // OpenMP threads of the vortex kernel in this case; 0 = inherit
    FarWakeSpec far_wake;
};

// A frozen gust convected with the free stream (gust.hpp, docs/model.md "Gusts"); none = no
// gust, the case as before the keys existed.
enum class GustType { none, sharp_edged, one_minus_cosine, harmonic };

struct GustSpec {
    GustType type = GustType::none;
    double amplitude = 1.0; // w0, normal to the free stream, positive up [m/s]
    double length = 10.0;   // one_minus_cosine: gust length L; harmonic: wavelength [m]
    double front = 0.5;     // distance of the gust front upstream of the midchord at t = 0 [m]
};

struct OutputSpec {
    int history_every = 1; // store every n-th step of the time histories
    int wake_every = 100;  // store a wake snapshot every n-th step (0 = only the last)
};

struct CaseSpec {
    SectionSpec section;
    FlowSpec flow;
    MotionSpec motion;
    SolverSpec solver;
    GustSpec gust;
    OutputSpec output;
};

} // namespace wakesweep::model
