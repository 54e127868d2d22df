#pragma once
// Frozen gust fields and their action on the plate (docs/model.md, "Gusts").
//
// A gust is a field of normal velocity w(xi) frozen in the free stream: xi is the distance
// behind the gust front measured along the free stream, the front moving at u_inf and
// `front` upstream of the initial midchord H0 at t = 0:
//   xi(x, t) = u_inf t - front - Re((x - H0) e^{-i beta}),   u_g(x, t) = i e^{i beta} w(xi).
//   sharp_edged        w = w0 for xi >= 0
//   one_minus_cosine   w = (w0/2)(1 - cos(2 pi xi / L)) for 0 <= xi <= L
//   harmonic           w = w0 sin(2 pi xi / L) for xi >= 0
// On the plate (s along conj(chi) from the midchord, s = (l/2) cos theta on the circle
// zeta = R e^{i theta}) the gust is a normal wash v_g(s) = w(xi) cos(alpha + beta) and a
// tangential velocity u_gs = -w sin(alpha + beta) along conj(chi). The wash is cancelled by
//   F_g(zeta) = sum_{k>=1} i p_k R^k / zeta^k,   k p_k = (l/pi) int_0^pi v_g sin(theta) sin(k
//   theta),
// (stream function psi_g with d psi_g / ds = v_g), which carries no circulation. It adds
//   G = 2 pi sum k p_k = l int_0^pi v_g (1 + cos theta) d theta
// to the Kutta bracket pi l U_e + Gamma_b0 + W (aerodynamics.hpp), and to the loads
//   dFn/rho = (pi l / 2) dp_1/dt - int_0^pi [2 X S + u_gs D0] d theta,
//   dM/rho  = (pi l^2 / 8) dp_2/dt - int_0^pi (l/2) cos(theta) [2 X S + u_gs D0] d theta,
//   S = sum_{k<=K} k p_k cos(k theta), X = mean tangential velocity of the rest of the flow
//   relative to the plate plus u_gs, D0 = d/d theta of the potential jump of the rest of the
//   flow (the pressure jump -rho [d(Delta phi)/dt + X gamma] of a thin plate in a frozen
//   rotational field, split into the part closed_form_loads computes and the gust's).
// A time-dependent field only: no state of its own beyond t (a checkpoint needs t only).

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/conformal_map.hpp"

#include <array>
#include <functional>
#include <vector>

namespace wakesweep::model {

struct FlowParams;
struct PlateKinematics;

class GustField {
  public:
    GustField() = default;
    GustField(const GustSpec& spec, double u_inf, double beta, cplx H0);
    bool active() const { return m_spec.type != GustType::none; }
    const GustSpec& spec() const { return m_spec; }
    double xi(cplx x, double t) const; // distance behind the front [m]
    double profile(double xi) const;   // w(xi) [m/s]
    double slope(double xi) const;     // dw/dxi away from the breakpoints [1/s]
    // One-sided limits of w at a breakpoint (xi below, xi above).
    double below(double xi) const;
    double above(double xi) const;
    // Breakpoints of w in xi (where w or a derivative jumps); at most two.
    int breakpoints(double* out) const;
    cplx velocity(cplx x, double t) const; // i e^{i beta} w(xi) [m/s]

  private:
    GustSpec m_spec;
    double m_u = 0, m_beta = 0;
    cplx m_H0{0, 0};
};

// The number of Fourier terms of the gust potential (docs/model.md: the neglected part of S is
// below 2 l w0 / (pi sqrt(K)) in L2(d theta) for a jump, O(K^-2.5) for the 1-cos gust).
inline constexpr int k_gust_terms = 32;

// The gust's terms on the plate in one state (acceleration independent).
struct GustPlateTerms {
    bool active = false;
    double kutta = 0;      // G, added to pi l U_e + Gamma_b0 + W [m^2/s]
    double kutta_rate = 0; // dG/dt [m^2/s^2]
    double kutta_le = 0;   // l int v_g (1 - cos theta): dw_g/dzeta(-R) = -i kutta_le / (2 pi R)
    std::array<double, k_gust_terms + 1> kp{}; // k p_k, k = 1..K (index k) [m^2/s]
    double p1_dot = 0, p2_dot = 0;             // rates of p_1, p_2 [m^2/s^2]
    double wash_mid = 0;                       // w at the midchord [m/s]
};

// Plate-fixed quadrature over theta in [0, pi], split at the gust breakpoints: nodes and
// weights of composite Gauss-Legendre panels.
struct PlateQuadrature {
    std::vector<double> theta, weight;
};
PlateQuadrature plate_quadrature(const GustField& g, const FlowParams& f, const PlateKinematics& k,
                                 double t, int panels = 16, int order = 12);

GustPlateTerms gust_plate_terms(const GustField& g, const FlowParams& f, const PlateKinematics& k,
                                double t);

// Load increments of the gust (Fn, M per the formulas above; Ft from the total trailing-edge
// velocity). dw0(zeta) is dw/dzeta of the rest of the flow at a circle point.
struct GustLoads {
    double Fn = 0, M = 0; // [N/m], [N] (M counter-clockwise)
};
GustLoads gust_load_increments(const GustField& g, const FlowParams& f, const PlateKinematics& k,
                               double t, const GustPlateTerms& terms,
                               const std::function<cplx(cplx)>& dw0);

} // namespace wakesweep::model
