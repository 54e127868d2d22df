#pragma once
// Theodorsen's lift-deficiency function and the harmonic loads of a flat plate in
// incompressible potential flow with a flat wake (linear thin-airfoil theory): the reference
// that the free-wake model must approach at small amplitude.
//
// Reduced frequency k = omega b / U (b = l/2 the semichord). Time dependence e^{i omega t}.
//   C(k) = H1^(2)(k) / (H1^(2)(k) + i H0^(2)(k)) = K1(ik) / (K0(ik) + K1(ik))
// (Theodorsen, NACA Report 496, 1935; the K form by A&S 9.6.4). Its analytic continuation to
// a complex reduced Laplace variable p = g + ik (motion ~ e^{p U t / b}) is
//   C(p) = K1(p) / (K0(p) + K1(p)),
// principal branch, cut along the negative real p axis; C(ik) is the harmonic value, and
// Re p < 0 (decaying motion) is reached by continuation across the imaginary axis. This is
// what the exact p method (flutter.hpp) evaluates. C(0) = 1, C -> 1/2 as |p| -> infinity.
//
// R. T. Jones' approximation (from his two-exponential Wagner function, wagner.hpp):
//   C_J(p) = 1 - 0.165 p / (p + 0.0455) - 0.335 p / (p + 0.3),  C_J(k) = C_J(ik).

#include <complex>

namespace wakesweep::model {

// C(k) for real k (k < 0 gives conj C(|k|), k = 0 gives 1).
std::complex<double> theodorsen_c(double k);

// C(p) at complex p (p = 0 gives 1). Accurate to ~1e-14 for |arg p| <= 3 pi / 4 (bessel.hpp).
std::complex<double> theodorsen_c_p(std::complex<double> p);

struct ValueAndDerivative {
    std::complex<double> value;      // C(p) [-]
    std::complex<double> derivative; // dC/dp [-]
};

// C(p) and dC/dp = (K1^2 - K0^2 - K0 K1 / p) / (K0 + K1)^2 (from K0' = -K1,
// K1' = -K0 - K1/p, A&S 9.6.27), for Newton iterations in the p method. p != 0.
ValueAndDerivative theodorsen_c_p_derivative(std::complex<double> p);

// R. T. Jones' approximation C_J at real k and at complex p, and with its derivative.
std::complex<double> jones_c(double k);
std::complex<double> jones_c_p(std::complex<double> p);
ValueAndDerivative jones_c_p_derivative(std::complex<double> p);

// Which lift-deficiency function a linear computation uses.
enum class LiftDeficiency { theodorsen, jones };

// C(p) and dC/dp of the chosen function.
ValueAndDerivative lift_deficiency(LiftDeficiency kind, std::complex<double> p);

// Complex amplitudes of the loads of a harmonically moving flat plate (per unit span).
struct HarmonicLoads {
    std::complex<double> lift;   // force normal to the free stream, up positive [N/m]
    std::complex<double> moment; // moment about the midchord, nose up positive [N]
};

// Theodorsen's loads for plunge h(t) = Re(h e^{i omega t}) (midchord displacement, up positive,
// wakesweep's H_z) and pitch alpha(t) = Re(alpha e^{i omega t}) about the midchord (nose up
// positive), in a stream U along +x. With b = l/2, k = omega b / U and a = 0 in Theodorsen's
// formula (NACA 496; Bisplinghoff, Ashley & Halfman, Aeroelasticity, 1955, ch. 5, whose
// plunge is down positive, h_BAH = -h):
//   L = pi rho b^2 (-h'' + U alpha') + 2 pi rho U b C(k) Q,
//   M = -pi rho b^2 (U b/2 alpha' + b^2/8 alpha'') + pi rho U b^2 C(k) Q,
//   Q = -h' + U alpha + (b/2) alpha'  (downwash at the three-quarter chord point, sign up),
// with ' = d/dt = i omega. The first terms are the added mass pi rho b^2 = pi rho l^2/4 and
// added inertia pi rho b^4/8 = pi rho l^4/128 (model.md, Eq. 28); the circulatory lift
// 2 pi rho U b C Q acts at the quarter chord, hence M_circ = L_circ b/2.
HarmonicLoads theodorsen_loads(std::complex<double> h, std::complex<double> alpha, double omega,
                               double u_inf, double chord, double rho);

// The same formula with a given value c of C (e.g. jones_c(k), or C = 1 for quasi-steady).
HarmonicLoads theodorsen_loads(std::complex<double> h, std::complex<double> alpha, double omega,
                               double u_inf, double chord, double rho, std::complex<double> c);

} // namespace wakesweep::model
