#pragma once
// Linear flutter and divergence of the typical section in Theodorsen aerodynamics: the
// reference that wakesweep's free-wake runs are compared with at small amplitude.
//
// Section (Bisplinghoff, Ashley & Halfman, Aeroelasticity, 1955; Hodges & Pierce, Introduction
// to Structural Dynamics and Aeroelasticity, 2011, ch. 5): semichord b, plunge h of the elastic
// axis (down positive here, as in those texts), pitch alpha nose up about the elastic axis at
// a b aft of the midchord, mass m, I_alpha = m b^2 r_alpha^2 about the elastic axis, static
// unbalance S_alpha = m b x_alpha (c.g. aft of the axis), springs m omega_h^2, I_alpha
// omega_alpha^2, viscous dampers 2 zeta_h m omega_h and 2 zeta_alpha I_alpha omega_alpha
// (those of model::Simulation):
//   m h'' + S_alpha alpha'' + c_h h' + k_h h = -L,
//   S_alpha h'' + I_alpha alpha'' + c_alpha alpha' + k_alpha alpha = M_ea,
// with Theodorsen's L and M_ea (theodorsen.hpp, here for a general axis a). Nondimensional:
// xi = h/b, mu_c = m/(pi rho b^2), V = U/(b omega_alpha), w = omega_h/omega_alpha, and lambda =
// (eigenvalue [1/s]) / omega_alpha, p = lambda / V = (eigenvalue) b / U. For motion
// ~ e^{lambda omega_alpha t}, [xi, alpha] is a null vector of A(lambda; V) with C = C(p),
// Q_xi = V lambda, Q_alpha = V^2 + (1/2 - a) V lambda (three-quarter-chord downwash), mu = mu_c:
//   A11 = (1 + 1/mu) lambda^2 + 2 zeta_h w lambda + w^2                + (2/mu) C Q_xi
//   A12 = (x_alpha - a/mu) lambda^2 + V lambda / mu                    + (2/mu) C Q_alpha
//   A21 = (x_alpha - a/mu) lambda^2                                    - ((1 + 2a)/mu) C Q_xi
//   A22 = (r_alpha^2 + (1/8 + a^2)/mu) lambda^2 + (1/2 - a) V lambda / mu
//         + 2 zeta_alpha r_alpha^2 lambda + r_alpha^2                  - ((1 + 2a)/mu) C Q_alpha
// Methods:
//   - exact p method: det A(lambda; V) = 0 with C at the complex p = lambda / V (analytic
//     continuation, theodorsen.hpp), by Newton's method with dC/dp, tracked in V from the
//     structural roots (added mass included) at V -> 0. Its roots are the poles of the
//     linear system, i.e. the decay rates a time-domain run shows;
//   - p-k method: the same determinant with C frozen at the real reduced frequency
//     k = Im(p) (iterated to consistency); its damping equals the p method's only at zero;
//   - divergence: at lambda = 0, C = 1, det = w^2 (r_alpha^2 - (1 + 2a) V^2 / mu_c), so
//     V_D = sqrt(mu_c r_alpha^2 / (1 + 2a)) for a > -1/2 (independent of x_alpha and w);
//     none when the axis is at or ahead of the quarter chord, or pitch is locked.
// Flutter: the lowest V where a tracked root's real part crosses zero from below, bracketed
// on a V grid and refined by Brent's method. p and p-k give the same V_F (the crossing has
// p = ik in both).
//
// wakesweep's section (case_spec.hpp): mass and elastic centre at the midchord, so a = 0,
// x_alpha = 0, b = l/2, mu_c = 1/sigma, r_alpha^2 = sigma/(8 mu) (Eq. 29), omega_h = 2 pi f_z,
// omega_alpha = 2 pi f_alpha; plunge is H_z (up positive there: the sign of h does not change
// the eigenvalues). Lag x is aerodynamically uncoupled in linear theory and left out. Linear
// theory about alpha = 0 with the stream along x: beta_deg, alpha0 and equilibrium offsets
// are not used.

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/theodorsen.hpp"

#include <complex>
#include <limits>
#include <vector>

namespace wakesweep::model {

struct TypicalSection {
    double mu_c = 10.0;       // mass ratio m / (pi rho b^2) [-]
    double r_alpha2 = 0.25;   // squared radius of gyration about the elastic axis, I/(m b^2) [-]
    double x_alpha = 0.0;     // static unbalance, c.g. aft of the elastic axis [semichords]
    double a = 0.0;           // elastic axis aft of the midchord [semichords]
    double omega_ratio = 0.5; // uncoupled frequency ratio omega_h / omega_alpha [-]
    double zeta_h = 0.0;      // viscous structural damping ratio of plunge [-]
    double zeta_alpha = 0.0;  // viscous structural damping ratio of pitch [-]
    bool plunge_free = true;  // plunge moves (false: a pitch-only section) [-]
    bool pitch_free = true;   // pitch moves (false: a plunge-only section) [-]
    double b = 0.5;           // semichord, for dimensional results only [m]
    double omega_alpha = 31.415926535897932; // uncoupled pitch frequency, dimensional only [rad/s]
    // Equivalent (or tangent) spring stiffness over the linear one, for a section on nonlinear
    // springs (describing_function.hpp): the pitch spring is k_alpha pitch_stiffness, the
    // plunge spring k_h plunge_stiffness; damping is unchanged. 1 = the linear section. [-]
    double pitch_stiffness = 1.0;
    double plunge_stiffness = 1.0;
};

// The degree of freedom that dominates a mode at zero speed, by its share of the kinetic
// energy |xi|^2 vs r_alpha^2 |alpha|^2 (with two modes, the one with the larger plunge share
// is `plunge`).
enum class ModeKind { plunge, pitch };

struct ModeRoot {
    std::complex<double> lambda; // eigenvalue / omega_alpha, motion ~ e^{lambda omega_alpha t};
                                 // Re < 0 decays, Im > 0 is the frequency ratio [-]
    ModeKind kind;               // zero-speed identity of the mode [-]
    bool valid;                  // false if the root could not be followed to this speed [-]
};

// Roots of the exact p method at reduced speed V = U/(b omega_alpha) >= 0, one per free degree
// of freedom, ordered by zero-speed frequency. A root that becomes non-oscillatory (reaches
// the real axis, where the p method meets the branch cut of C) or is lost is returned with
// valid = false and lambda = NaN.
std::vector<ModeRoot> p_method_roots(const TypicalSection& section, double speed,
                                     LiftDeficiency lift = LiftDeficiency::theodorsen);

// The same for the p-k method (C at the real reduced frequency Im(lambda)/V).
std::vector<ModeRoot> pk_method_roots(const TypicalSection& section, double speed,
                                      LiftDeficiency lift = LiftDeficiency::theodorsen);

struct FlutterOptions {
    LiftDeficiency lift = LiftDeficiency::theodorsen; // lift-deficiency function [-]
    // Largest reduced speed scanned; <= 0 means 4 sqrt(mu_c max(r_alpha^2, (w_h/w_a)^2)) + 2 [-]
    double max_speed = 0.0;
    int scan_points = 100;    // V grid of the bracket search, from 0 to max_speed [-]
    double tolerance = 1e-12; // relative tolerance of the refined flutter speed [-]
};

struct FlutterPoint {
    double speed = 0.0;              // V_F = U_F / (b omega_alpha); NaN if none up to max_speed [-]
    double frequency = 0.0;          // Omega_F = omega_F / omega_alpha; NaN if none [-]
    double reduced_frequency = 0.0;  // k_F = omega_F b / U_F = Omega_F / V_F; NaN if none [-]
    ModeKind kind = ModeKind::pitch; // zero-speed identity of the mode that goes unstable [-]
    // |xi / alpha| = |h| / (b |alpha|) of the flutter mode (first row of A); NaN if none or
    // plunge or pitch locked [-]
    double plunge_ratio = std::numeric_limits<double>::quiet_NaN();
};

// Flutter by the exact p method and by the p-k method (root tracking, bracket, Brent).
FlutterPoint flutter_p(const TypicalSection& section, const FlutterOptions& options = {});
FlutterPoint flutter_pk(const TypicalSection& section, const FlutterOptions& options = {});

// Static divergence speed V_D = sqrt(mu_c r_alpha^2 / (1 + 2a)) [-]; NaN if none.
double divergence_speed(const TypicalSection& section);

// wakesweep's section as a typical section (see the header comment). For aeroelastic cases
// motion.free.z / motion.free.alpha lock plunge / pitch; prescribed cases keep both free.
TypicalSection typical_section(const CaseSpec& spec);

struct ModeEigenvalue {
    double decay_rate;   // -Re(eigenvalue): positive = decaying; NaN if not followed [1/s]
    double frequency_hz; // damped frequency Im(eigenvalue) / 2 pi; NaN if not followed [Hz]
    ModeKind kind;       // zero-speed identity of the mode [-]
};

// Exact p method eigenvalues of the case's section at free-stream speed u_inf [m/s]. With
// nonlinear springs (section.nonlinear), linearised about the static equilibrium at u_inf
// (describing_function.hpp: tangent stiffnesses); NaN if it has none within the guard.
std::vector<ModeEigenvalue> p_method_eigenvalues(const CaseSpec& spec, double u_inf);

struct LinearResults {
    double flutter_speed;             // exact p method, Theodorsen's C; NaN if none in range [m/s]
    double flutter_frequency_hz;      // frequency at flutter; NaN if none [Hz]
    double flutter_reduced_frequency; // k_F = omega_F l / (2 U_F); NaN if none [-]
    double divergence_speed;          // static divergence; NaN if none [m/s]
    double plunge_decay_rate;         // p method at the case's flow.u_inf, plunge mode [1/s]
    double plunge_frequency_hz;       // its damped frequency [Hz]
    double pitch_decay_rate;          // p method at the case's flow.u_inf, pitch mode [1/s]
    double pitch_frequency_hz;        // its damped frequency [Hz]
};

// Linear reference values of one case (NaN where a quantity does not exist, e.g. the plunge
// mode of a case with plunge locked). Takes about 1 ms. Flutter and divergence are those of
// the linear springs k_alpha, k_z (with nonlinear springs: the tangent at rest of a polynomial
// spring, the spring outside the gap of a freeplay); the mode eigenvalues at flow.u_inf are
// linearised about the static equilibrium there (p_method_eigenvalues).
LinearResults linear_results(const CaseSpec& spec);

} // namespace wakesweep::model
