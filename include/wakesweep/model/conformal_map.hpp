#pragma once
// The time-dependent conformal map between the circle |zeta| = R and the flat plate
// (paper Eqs. 11-14):
//
//     x(zeta) = H + (l conj(chi) / 4) (zeta / R + R / zeta),      chi = exp(i alpha),
//
// zeta = +R is the trailing edge x+ = H + (l/2) conj(chi), zeta = -R the leading edge, the
// upper half circle the upper face. alpha is clockwise positive (nose up for flow towards +x).

#include <complex>

namespace wakesweep::model {

using cplx = std::complex<double>;

inline constexpr double k_pi = 3.14159265358979323846;

struct ConformalMap {
    double l = 1.0;     // chord [m]
    double R = 0.25;    // circle radius [m] (results do not depend on it)
    cplx H{0.0, 0.0};   // midchord position [m]
    double alpha = 0.0; // angle of attack, clockwise positive [rad]

    // l conj(chi) / 4, the map's scale and rotation.
    cplx c() const { return (0.25 * l) * cplx(std::cos(alpha), -std::sin(alpha)); }

    cplx to_physical(cplx zeta) const { return H + c() * (zeta / R + R / zeta); }
    // x'(zeta) = (l conj(chi) / 4)(1/R - R/zeta^2)
    cplx dx_dzeta(cplx zeta) const { return c() * (1.0 / R - R / (zeta * zeta)); }
    // x''(zeta) / x'(zeta) = 2 R^2 / (zeta (zeta^2 - R^2)), the Routh correction's factor.
    static cplx d2x_over_dx(cplx zeta, double R) {
        return 2.0 * R * R / (zeta * (zeta * zeta - R * R));
    }

    // Inverse (Eq. 11): X = 2 chi (x - H) / l, zeta = R (X +- sqrt(X^2 - 1)) with |zeta| >= R.
    cplx to_circle(cplx x) const {
        const cplx chi(std::cos(alpha), std::sin(alpha));
        const cplx X = 2.0 * chi * (x - H) / l;
        const cplx s = std::sqrt(X * X - 1.0);
        const cplx a = X + s, b = X - s;
        return R * (std::norm(a) >= std::norm(b) ? a : b);
    }

    // Velocity of the physical point attached to a fixed zeta: dx/dt at fixed zeta.
    cplx point_velocity(cplx zeta, cplx H_dot, double alpha_dot) const {
        return H_dot - cplx(0.0, alpha_dot) * c() * (zeta / R + R / zeta);
    }

    // zeta_dot of a point moving with physical velocity x_dot under the moving map.
    cplx zeta_rate(cplx zeta, cplx x_dot, cplx H_dot, double alpha_dot) const {
        return (x_dot - point_velocity(zeta, H_dot, alpha_dot)) / dx_dzeta(zeta);
    }

    cplx trailing_edge() const { return to_physical(cplx(R, 0.0)); }
    cplx leading_edge() const { return to_physical(cplx(-R, 0.0)); }
};

// Plate axes (Eq. 12): tau = -conj(chi) towards the leading edge, n = i conj(chi) the upper
// normal.
inline cplx plate_tau(double alpha) {
    return -cplx(std::cos(alpha), -std::sin(alpha));
}
inline cplx plate_normal(double alpha) {
    return cplx(0.0, 1.0) * cplx(std::cos(alpha), -std::sin(alpha));
}

} // namespace wakesweep::model
