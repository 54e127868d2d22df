#pragma once
// Structural nonlinearities of the typical section's springs and their linear-theory companion,
// the describing function (one-harmonic balance), next to p-k (flutter.hpp). docs/model.md,
// "Structural nonlinearities" and "Describing function".
//
// Spring laws (case_spec.hpp, NonlinearSpec), da = alpha - alpha_e [rad], dz = Hz - Hz_e [m]:
//   pitch moment  k_alpha f(da),  f(da) = L(da) + beta da^3 + gamma da^5,
//                 L(da) = da (no freeplay) or, with half-width delta and e = da - offset,
//                 L = 0 for |e| <= delta, e - delta above, e + delta below;
//   plunge force  k_z g(dz),      g(dz) = dz + c dz^3 / l^2.
// Freeplay and the polynomial terms add (the polynomial is centred on alpha_e, the gap on
// alpha_e + offset), so their describing functions add too.
//
// Describing function of f for da = A sin(theta) (offset 0), the equivalent linear stiffness
// over k_alpha (Lee, Price & Wong, Prog. Aerosp. Sci. 35 (1999) 205-334, sec. 4):
//   N(A) = N_L(A) + (3/4) beta A^2 + (5/8) gamma A^4,
//   N_L = 1 without freeplay; with freeplay N_L = 0 for A <= delta and
//   N_L = 1 - (2/pi) [asin(delta/A) + (delta/A) sqrt(1 - delta^2/A^2)] for A > delta.
// With offset != 0 the cycle is biased (a dual-input describing function would be needed): not
// modelled, N = NaN.
//
// Limit cycle at speed U: the pitch amplitude A whose equivalent section (pitch stiffness
// N(A) k_alpha, exact p method, Theodorsen's C) flutters at U, i.e. U_F(N(A)) = U; its
// frequency is that flutter frequency. A branch is stable where U_F(N(A)) grows with A (a
// larger cycle is then below its own flutter speed and decays back). A plunge nonlinearity
// enters through its own describing function N_z = 1 + (3/4) c (A_z / l)^2 at the plunge
// amplitude A_z = |h / (b alpha)| b A of the equivalent section's flutter mode, solved by
// fixed-point iteration on N_z at every A.

#include "wakesweep/model/case_spec.hpp"

#include <vector>

namespace wakesweep::model {

bool is_linear(const PitchNonlinearSpec& p);
bool is_linear(const PlungeNonlinearSpec& p);
bool is_linear(const NonlinearSpec& n);

// f(da) of the pitch spring [rad] and its slope f'(da) [-] (the tangent stiffness over
// k_alpha; at a freeplay corner the outer value).
double pitch_restoring(const PitchNonlinearSpec& p, double da);
double pitch_tangent_stiffness(const PitchNonlinearSpec& p, double da);

// g(dz) of the plunge spring [m] and its slope g'(dz) [-], chord l [m].
double plunge_restoring(const PlungeNonlinearSpec& p, double dz, double chord);
double plunge_tangent_stiffness(const PlungeNonlinearSpec& p, double dz, double chord);

// Describing functions (equivalent stiffness over k) at amplitude A [rad] >= 0.
double freeplay_describing_function(double delta, double amplitude); // N_L of freeplay [-]
double pitch_describing_function(const PitchNonlinearSpec& p, double amplitude); // N(A) [-]

// Static equilibrium of the case's section at speed u_inf in linear (quasi-steady, flat plate)
// aerodynamics about alpha = 0 with the stream along x, as the rest of linear theory: lift
// rho u^2 pi l da at the quarter chord. Pitch: f(da) = (u/U_D)^2 da, U_D the linear divergence
// speed; of its statically stable roots (f' > (u/U_D)^2 there) within the divergence guard
// (solver.divergence.max_alpha_deg) the one nearest da = 0 (the positive one of a symmetric
// pair). Plunge: k_z g(dz) = rho u^2 pi l da, the root nearest 0.
struct StaticEquilibrium {
    bool exists = false;           // a stable equilibrium within the guard [-]
    double alpha = 0.0;            // da of the equilibrium; NaN if none [rad]
    double Hz = 0.0;               // dz of the equilibrium; NaN if none [m]
    double pitch_stiffness = 1.0;  // f'(da): tangent pitch stiffness over k_alpha [-]
    double plunge_stiffness = 1.0; // g'(dz): tangent plunge stiffness over k_z [-]
};
StaticEquilibrium static_equilibrium(const CaseSpec& spec, double u_inf);

struct LimitCycle {
    double amplitude = 0.0;        // pitch amplitude A of da (half peak-to-peak) [rad]
    double frequency_hz = 0.0;     // flutter frequency of the equivalent section [Hz]
    double stiffness = 1.0;        // N(A) [-]
    bool stable = false;           // dU_F/dA > 0 on the branch [-]
    double plunge_amplitude = 0.0; // A_z of the flutter mode [m]
    double plunge_stiffness = 1.0; // N_z(A_z) [-]
};

struct LimitCycleOptions {
    int scan_points = 48;          // amplitudes scanned (geometric grid) [-]
    double min_amplitude = 1.0e-4; // smallest amplitude scanned without freeplay [rad]
    double tolerance = 1.0e-10;    // relative tolerance of each amplitude [-]
};

// Every limit cycle the describing function predicts at speed u_inf [m/s] with pitch
// amplitude up to the divergence guard, by increasing amplitude. Empty if the springs are
// linear or the case is not modelled (pitch or, with z.cubic != 0, plunge locked; freeplay
// offset != 0).
std::vector<LimitCycle> describing_function_lcos(const CaseSpec& spec, double u_inf,
                                                 const LimitCycleOptions& options = {});

// The case's stored prediction (linear.lco_amplitude_deg, linear.lco_frequency_hz): the stable
// limit cycle at flow.u_inf of largest amplitude; NaN where there is none.
struct PredictedLco {
    double amplitude_deg; // [deg]
    double frequency_hz;  // [Hz]
};
PredictedLco predicted_lco(const CaseSpec& spec);

// The section's flutter speed [m/s], frequency [Hz] and mode shape |h / (b alpha)| with pitch
// stiffness kappa k_alpha and plunge stiffness kappa_z k_z (exact p method); NaN if none.
struct EquivalentFlutter {
    double speed;
    double frequency_hz;
    double plunge_ratio;
};
EquivalentFlutter equivalent_flutter(const CaseSpec& spec, double pitch_stiffness,
                                     double plunge_stiffness = 1.0);

} // namespace wakesweep::model
