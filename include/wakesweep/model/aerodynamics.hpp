#pragma once
// Complex potential, Kutta condition, wake velocities and aerodynamic loads of the flat plate
// with a point-vortex wake (paper Secs. III.B-C; symbols restored in docs/model.md).
//
// Complex potential in the circle plane (Eqs. 15-19, Kelvin's theorem applied):
//   w(zeta) = conj(v_inf) zeta + A / zeta + B / zeta^2 + Gamma_b0 / (2 pi i) log zeta
//           + sum_j Gamma_j / (2 pi i) [log(zeta - zeta_j) - log(zeta - R^2 / conj(zeta_j))],
//   v_inf = (l u_inf / 4R) e^{i(alpha+beta)}, A = R^2 v_inf - i l R V_n / 2,
//   B = i alpha_dot R^2 l^2 / 16, Gamma_b = Gamma_b0 - sum_j Gamma_j.
// Kutta condition dw/dzeta(+R) = 0 (Eq. 20 in Kelvin-consistent form):
// clang-format off
//   pi l U_e + Gamma_b0 + sum_j Gamma_j kappa(zeta_j) = 0,
//   kappa(zeta) = (R^2 - |zeta|^2) / |R - zeta|^2,
//   U_e = u_inf sin(alpha+beta) - V_n + alpha_dot l/4.
// clang-format on

#include "wakesweep/model/conformal_map.hpp"
#include "wakesweep/model/fmm.hpp"
#include "wakesweep/model/vortex_sums.hpp"
#include "wakesweep/model/wake_sums.hpp"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace wakesweep::model {

class GustField;

struct FlowParams {
    double chord = 1.0;    // l [m]
    double R = 0.25;       // circle radius of the map [m]
    double u_inf = 0.0;    // [m/s]
    double beta = 0.0;     // free-stream direction [rad]
    double rho = 1.225;    // [kg/m^3]
    double Gamma_b0 = 0.0; // initial body circulation [m^2/s]
};

struct PlateKinematics {
    cplx H{0, 0};          // midchord [m]
    cplx H_dot{0, 0};      // [m/s]
    cplx H_ddot{0, 0};     // [m/s^2]
    double alpha = 0;      // clockwise positive [rad]
    double alpha_dot = 0;  // [rad/s]
    double alpha_ddot = 0; // [rad/s^2]

    ConformalMap map(const FlowParams& f) const { return ConformalMap{f.chord, f.R, H, alpha}; }
    // V_tau = Re(H_dot conj(tau)), V_n = Re(H_dot conj(n)) (Eq. 12)
    double V_tau() const { return std::real(H_dot * std::conj(plate_tau(alpha))); }
    double V_n() const { return std::real(H_dot * std::conj(plate_normal(alpha))); }
    // dV_n/dt = Re(H_ddot conj(n)) - alpha_dot V_tau
    double V_n_dot() const {
        return std::real(H_ddot * std::conj(plate_normal(alpha))) - alpha_dot * V_tau();
    }
};

// Wake coefficients of Eq. 23 (no conjugate in b-+; a_dot follows the vortices at frozen
// strengths).
struct WakeCoefficients {
    cplx a1{0, 0}, a2{0, 0};          // a^(k) = R^k sum Gamma_j / zeta_j^k
    cplx a1_dot{0, 0}, a2_dot{0, 0};  // their rates following the vortices
    cplx b_minus{0, 0}, b_plus{0, 0}; // R sum Gamma_j / (zeta_j -+ R)
    cplx c_minus{0, 0}, c_plus{0, 0}; // 2R^2 sum_jk G_j G_k / ((conj z_j -+ R)(z_k - R^2/conj z_j))
    cplx d{0, 0};                     // 2R^2 sum_jk G_j G_k / (conj z_j (z_k - R^2/conj z_j))
    double Gamma_b = 0;               // body circulation [m^2/s]
    cplx dw_te{0, 0};                 // dw/dzeta at zeta = +R (zero when Kutta holds)
    cplx dw_le{0, 0};                 // dw/dzeta at zeta = -R
};

// Loads per unit span. Fn, Ft: pressure force components along n and tau (Ft = -F_tau of
// Eq. 25); M: moment about the midchord, counter-clockwise positive (the paper's sign).
struct Loads {
    double Fn = 0;                    // [N/m]
    double Ft = 0;                    // [N/m]
    double M = 0;                     // counter-clockwise positive [N]
    double leading_edge_suction = 0;  // pi rho R^2 |w'(-R)|^2 / l along +tau [N/m]
    double trailing_edge_suction = 0; // pi rho R^2 |w'(+R)|^2 / l, = F_tau of Eq. 25 [N/m]
    double tangential_total = 0; // total force along tau, suction included (impulse route) [N/m]

    cplx pressure_force(double alpha) const {
        return Fn * plate_normal(alpha) + Ft * plate_tau(alpha);
    }
};

// The paper's closed form (Eqs. 24-27) with its time-derivative terms restored.
Loads closed_form_loads(const FlowParams& flow, const PlateKinematics& kin,
                        const WakeCoefficients& wc);

// A vortex of the wake as the impulse route needs it.
struct VortexArrays {
    const double* zeta_re;
    const double* zeta_im; // circle-plane positions
    const double* zdot_re;
    const double* zdot_im; // circle-plane rates
    const double* xdot_re;
    const double* xdot_im; // physical velocities [m/s]
    const double* uloc_re;
    const double* uloc_im; // local (force-free) velocities, may be null
    const double* gamma;   // circulations [m^2/s]
    std::size_t n;
};

// The vorticity-impulse route (docs/model.md): force and moment from the rate of change of
// the linear and angular impulse of body and wake. With uloc given, the Kutta-Joukowski
// force of vortices that do not move with the fluid is added, so the result is the pressure
// load on the plate and must equal closed_form_loads for any vortex velocities.
Loads impulse_loads(const FlowParams& flow, const PlateKinematics& kin, const VortexArrays& v);

// Load increments of a vortex held at a fixed circle point zeta_n while its strength grows at
// the rate Gamma_dot (the nascent vortex of the stage_kutta scheme, docs/numerics.md). The
// loads are those of the vorticity-impulse theorem with every vortex taken as force free:
//   dF / rho = n (l / 4R) Gamma_dot (zeta_n - R^2 / conj zeta_n) - i Gamma (u_loc - x_dot),
//   dM / rho = Gamma_dot (g_n - l^2/16) - Gamma Re(conj(x_n - H)(u_loc - x_dot)),
//   g = |x - H|^2 / 2 - (l^2 R^2 / 16) Re(zeta^-2)  (angular impulse per unit circulation; the
//   bound circulation it displaces sits at mean square distance l^2/8 from the midchord).
// The second terms remove the Kutta-Joukowski force of a vortex that does not move with the
// fluid, which closed_form_loads (a pressure integral) would otherwise leave in.
Loads nascent_vortex_loads(const FlowParams& flow, const PlateKinematics& kin, cplx zeta_n,
                           double gamma_n, double gamma_n_dot, cplx u_local, cplx x_dot);

// Kutta factor kappa(zeta) and its rate along a path.
inline double kutta_kappa(cplx zeta, double R) {
    return (R * R - std::norm(zeta)) / std::norm(cplx(R, 0.0) - zeta);
}
inline double kutta_kappa_rate(cplx zeta, cplx zeta_dot, double R) {
    const cplx d = cplx(R, 0.0) - zeta;
    return 2.0 * std::real(R * zeta_dot / (d * d));
}
inline double kutta_Ue(const FlowParams& f, const PlateKinematics& k) {
    return f.u_inf * std::sin(k.alpha + f.beta) - k.V_n() + k.alpha_dot * f.chord / 4.0;
}
inline double kutta_Ue_rate(const FlowParams& f, const PlateKinematics& k) {
    return f.u_inf * std::cos(k.alpha + f.beta) * k.alpha_dot - k.V_n_dot() +
           k.alpha_ddot * f.chord / 4.0;
}

// Derivative of the complex potential without the wake: conj(v) - A/z^2 - 2B/z^3 + G0/(2 pi i z).
cplx dw_body(const FlowParams& f, const PlateKinematics& k, cplx zeta);

// Evaluates the wake in one state: circle-plane positions, vortex velocities (Routh
// correction, optional Lamb-Oseen core), load coefficients. Owns its buffers, sized once.
class WakeEvaluator {
  public:
    explicit WakeEvaluator(std::size_t capacity = 0);
    void reserve(std::size_t capacity);
    // Sizes the wake_sums buffers for every count up to n (wake_sums_capacity).
    void reserve_wake_sums(std::size_t n) { m_wake_ws.reserve(n); }

    // Inputs: n vortices (x, z, gamma); the first n_moving get velocities (the rest are
    // held at given circle-plane positions, e.g. a nascent vortex: pass their zeta in
    // fixed_zeta). Computes everything for loads and convection.
    struct Input {
        const double* x;
        const double* z;
        const double* gamma;
        std::size_t n;          // all vortices
        std::size_t n_moving;   // the first n_moving are convected
        const cplx* fixed_zeta; // circle positions of the n - n_moving held vortices (may be null)
        bool flat_wake = false; // convect with the free stream only
        double vortex_core = 0; // Lamb-Oseen radius, vortex-vortex terms in the physical plane [m]
        bool use_reference_kernel = false;
        // Local velocities of the convected vortices: needed for a free wake; a flat wake
        // needs them only at the held vortices, which saves two thirds of the work.
        bool local_velocities = true;
        KernelOptions kernel;
        // A gust (gust.hpp) adds its velocity at time `time` to the local velocities, so free
        // vortices and held ones feel it; a flat wake still moves with the free stream.
        const GustField* gust = nullptr;
        double time = 0;
    };
    void evaluate(const FlowParams& flow, const PlateKinematics& kin, const Input& in) {
        locate(flow, kin, in);
        finish(flow, kin, in);
    }
    // Two phases, so that a caller can set a strength from the circle-plane positions (the
    // Kutta condition) between them: locate() maps the vortices to the circle plane and
    // returns sum_j Gamma_j kappa(zeta_j) over the first `kutta_count` vortices; finish()
    // reads the strengths again and computes the sums, velocities and coefficients.
    double locate(const FlowParams& flow, const PlateKinematics& kin, const Input& in,
                  std::size_t kutta_count = 0);
    void finish(const FlowParams& flow, const PlateKinematics& kin, const Input& in);

    // Results (valid until the next evaluate).
    const WakeCoefficients& coefficients() const { return m_coef; }
    std::size_t size() const { return m_n; }
    cplx zeta(std::size_t j) const { return {m_zr[j], m_zi[j]}; }
    // Physical velocity the vortex moves with (local velocity, free stream for a flat wake, the
    // plate-fixed velocity of its circle point for a held vortex).
    cplx velocity(std::size_t j) const { return {m_ux[j], m_uz[j]}; }
    // Velocity of the fluid at the vortex, its own singular part removed (Routh-corrected).
    cplx local_velocity(std::size_t j) const { return {m_lx[j], m_lz[j]}; }
    cplx physical(std::size_t j, const ConformalMap& map) const { return map.to_physical(zeta(j)); }
    cplx zeta_rate(std::size_t j) const { return {m_zdr[j], m_zdi[j]}; }
    // sum_j Gamma_j d kappa(zeta_j)/dt over the first `count` vortices (kutta_kappa_rate, from
    // the stored 1 / (zeta - R): no division); R of the last evaluation.
    double kutta_rate_sum(const double* gamma, std::size_t count, double R) const;
    VortexArrays arrays(const double* gamma, bool with_local) const;
    // The velocity of the free fluid at arbitrary circle-plane points (no vortex excluded).
    cplx conj_velocity_circle(const FlowParams& flow, const PlateKinematics& kin, cplx zeta) const;

  private:
    std::size_t m_n = 0;
    std::vector<double> m_zr, m_zi;                // zeta
    std::vector<double> m_src_r, m_src_i, m_src_g; // sources: vortices then images
    std::vector<double> m_img_r, m_img_i;          // R^2 / conj(zeta)
    // 1 / zeta, 1 / (zeta - R), 1 / (zeta + R): the three divisions per vortex from which
    // locate() and finish() form every other quotient (images, Kutta factor, Routh term,
    // 1 / x'(zeta), the coefficients of Eq. 23).
    std::vector<double> m_izr, m_izi, m_imr, m_imi, m_ipr, m_ipi;
    std::vector<double> m_kr, m_ki;             // Cauchy sums at the vortices
    std::vector<double> m_tr, m_ti;             // Cauchy sums of the vortices at the images
    std::vector<double> m_ux, m_uz, m_lx, m_lz; // convection and local velocities
    std::vector<double> m_zdr, m_zdi;           // zeta rates
    WakeCoefficients m_coef;
    const double* m_gamma = nullptr;
    FmmWorkspace m_fmm; // buffers of the fmm kernel, reused from call to call
    std::vector<std::pair<std::uint64_t, std::uint32_t>> m_cells; // core correction: cell, vortex
    // The parts of finish(): the Cauchy sums K and T (t0: first target of K), the local
    // velocities (Routh-corrected, core, gust), the convection velocities and zeta rates, the
    // coefficients of Eq. 23.
    void cauchy_sums(const FlowParams& flow, const Input& in, std::size_t t0);
    void local_velocities(const FlowParams& flow, const PlateKinematics& kin, const Input& in,
                          std::size_t t0);
    void convection_velocities(const FlowParams& flow, const PlateKinematics& kin, const Input& in);
    WakeCoefficients wake_coefficients(const FlowParams& flow, const PlateKinematics& kin,
                                       const Input& in) const;
    void core_correction(const Input& in, std::size_t t0);
    WakeSumsWorkspace m_wake_ws; // buffers of wake_sums (the direct kernel of a free wake)
};

} // namespace wakesweep::model
