#pragma once
// Linear gust response of the typical section (docs/model.md, "Linear gust response"):
// Theodorsen's aerodynamics in the time domain by Duhamel integrals of Wagner's function
// (the section's own motion) and Kussner's function (the gust), b = l/2, s = u t / b,
// midchord elastic axis and centre of mass (a = x_alpha = 0), h = -(Hz - Hz_e):
//   L = pi rho b^2 (h'' ... ) written with Z = Hz - Hz_e (up):
//   L   = pi rho b^2 (-Z'' + u alpha') + L_c + L_g,
//   L_c = 2 pi rho u b int phi(s - sigma) dw(sigma),  w = -Z' + u (alpha - alpha_e) + b alpha'/2,
//   L_g = 2 pi rho u b int psi(s - sigma) dw_le(sigma), w_le the gust at the leading edge,
//   M   = pi rho b^2 (-u b alpha'/2 - b^2 alpha''/8) + (b/2)(L_c + L_g)  (nose up, midchord),
// (Bisplinghoff, Ashley & Halfman, Aeroelasticity, 1955, Secs. 5-6 and 5-7: the circulatory and
// the gust lift act at the quarter chord), with m Z'' = L - k_z Z, J alpha'' = M - k_a (alpha -
// alpha_e), the structural damping of the spec, lag not modelled (uncoupled in linear theory).
// Stieltjes sums at mid-steps, Heun's method in time (second order), the spec's step; the
// indicial functions exact at every half step to s = 2, beyond interpolated from a 0.1 grid.

#include "wakesweep/model/case_spec.hpp"

#include <vector>

namespace wakesweep::model {

// psi(j ds), j = 0 .. n-1, by the Fourier integral of sears.hpp with S(k) evaluated once.
std::vector<double> kussner_table(double ds, int n);

struct LinearGustResponse {
    std::vector<double> time, Hz, alpha, lift;  // [s], [m], [rad], [N/m]
    double peak_lift = 0, peak_lift_time = 0;   // max |L| [N/m], [s]
    double peak_Hz = 0, peak_Hz_time = 0;       // max |Hz - Hz_e| [m], [s]
    double peak_alpha = 0, peak_alpha_time = 0; // max |alpha - alpha_e| [rad], [s]
};

// The spec's section, flow, free degrees of freedom (z, alpha), initial state and gust, to
// the spec's t_end. Requires u_inf > 0 and motion.type aeroelastic.
LinearGustResponse linear_gust_response(const CaseSpec& spec);

} // namespace wakesweep::model
