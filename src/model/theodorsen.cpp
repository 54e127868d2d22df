#include "wakesweep/model/theodorsen.hpp"

#include "wakesweep/model/bessel.hpp"

#include <numbers>

namespace wakesweep::model {

namespace {

using cd = std::complex<double>;

// Jones' coefficients: C_J(p) = 1 - sum A_j p / (p + b_j)
constexpr double k_jones_a1 = 0.165;
constexpr double k_jones_b1 = 0.0455;
constexpr double k_jones_a2 = 0.335;
constexpr double k_jones_b2 = 0.3;

} // namespace

std::complex<double> theodorsen_c_p(std::complex<double> p) {
    if (p == cd(0.0, 0.0)) return {1.0, 0.0};
    const BesselK01 k = bessel_k01(p);
    return k.k1 / (k.k0 + k.k1);
}

std::complex<double> theodorsen_c(double k) {
    if (k == 0.0) return {1.0, 0.0};
    if (k < 0.0) return std::conj(theodorsen_c_p(cd(0.0, -k)));
    return theodorsen_c_p(cd(0.0, k));
}

ValueAndDerivative theodorsen_c_p_derivative(std::complex<double> p) {
    const BesselK01 k = bessel_k01(p);
    const cd sum = k.k0 + k.k1;
    const cd value = k.k1 / sum;
    const cd derivative = (k.k1 * k.k1 - k.k0 * k.k0 - k.k0 * k.k1 / p) / (sum * sum);
    return {value, derivative};
}

std::complex<double> jones_c_p(std::complex<double> p) {
    return 1.0 - k_jones_a1 * p / (p + k_jones_b1) - k_jones_a2 * p / (p + k_jones_b2);
}

std::complex<double> jones_c(double k) {
    return jones_c_p(cd(0.0, k));
}

ValueAndDerivative jones_c_p_derivative(std::complex<double> p) {
    const cd d1 = p + k_jones_b1;
    const cd d2 = p + k_jones_b2;
    const cd value = 1.0 - k_jones_a1 * p / d1 - k_jones_a2 * p / d2;
    // d/dp [p/(p + b)] = b/(p + b)^2
    const cd derivative =
        -k_jones_a1 * k_jones_b1 / (d1 * d1) - k_jones_a2 * k_jones_b2 / (d2 * d2);
    return {value, derivative};
}

ValueAndDerivative lift_deficiency(LiftDeficiency kind, std::complex<double> p) {
    return kind == LiftDeficiency::jones ? jones_c_p_derivative(p) : theodorsen_c_p_derivative(p);
}

HarmonicLoads theodorsen_loads(std::complex<double> h, std::complex<double> alpha, double omega,
                               double u_inf, double chord, double rho, std::complex<double> c) {
    const double pi = std::numbers::pi;
    const double b = 0.5 * chord;
    const cd i_omega(0.0, omega);
    const cd h_dot = i_omega * h;
    const cd h_ddot = i_omega * h_dot;
    const cd alpha_dot = i_omega * alpha;
    const cd alpha_ddot = i_omega * alpha_dot;
    const cd q = -h_dot + u_inf * alpha + 0.5 * b * alpha_dot; // three-quarter-chord downwash
    const double added_mass = pi * rho * b * b;
    const cd lift = added_mass * (-h_ddot + u_inf * alpha_dot) + 2.0 * pi * rho * u_inf * b * c * q;
    const cd moment = -added_mass * (0.5 * u_inf * b * alpha_dot + 0.125 * b * b * alpha_ddot) +
                      pi * rho * u_inf * b * b * c * q;
    return {lift, moment};
}

HarmonicLoads theodorsen_loads(std::complex<double> h, std::complex<double> alpha, double omega,
                               double u_inf, double chord, double rho) {
    const double k = omega * 0.5 * chord / u_inf;
    return theodorsen_loads(h, alpha, omega, u_inf, chord, rho, theodorsen_c(k));
}

} // namespace wakesweep::model
