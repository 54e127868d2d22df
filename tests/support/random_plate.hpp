#pragma once
// A random flow and plate motion for the load tests (closed form against independent
// formulations on random states): chord 1-1.5 m, R = R_over_l chord, u_inf 10-20 m/s, any
// stream angle, bound circulation, position, velocity and acceleration within the ranges
// below. Draws from rng in a fixed order, so a seed gives the same state in every test.

#include "wakesweep/model/aerodynamics.hpp"

#include <cmath>
#include <random>

namespace wakesweep::test {

inline void random_plate(std::mt19937& rng, double R_over_l, model::FlowParams& flow,
                         model::PlateKinematics& kin) {
    using model::cplx;
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    flow.chord = 1.0 + 0.5 * std::abs(u(rng));
    flow.R = R_over_l * flow.chord;
    flow.u_inf = 10.0 + 10.0 * std::abs(u(rng));
    flow.beta = 0.2 * u(rng);
    flow.rho = 1.1 + 0.2 * std::abs(u(rng));
    flow.Gamma_b0 = 0.5 * u(rng);
    kin.H = cplx(u(rng), 0.3 * u(rng));
    kin.H_dot = cplx(2.0 * u(rng), 3.0 * u(rng));
    kin.H_ddot = cplx(10.0 * u(rng), 10.0 * u(rng));
    kin.alpha = 0.4 * u(rng);
    kin.alpha_dot = 3.0 * u(rng);
    kin.alpha_ddot = 20.0 * u(rng);
}

} // namespace wakesweep::test
