#include "wakesweep/model/simulation.hpp"

#include "wakesweep/model/describing_function.hpp"
#include "wakesweep/model/far_wake.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace wakesweep::model {

namespace {

constexpr double k_deg = k_pi / 180.0;

// Distance of the nascent vortex behind the trailing edge, in steps' travel u_inf dt: the root
// a of the Hurwitz zeta function zeta(1/2, a) = 0. With it the Kutta sum of the discrete wake
// near the edge, where kappa ~ distance^(-1/2), equals that of a continuous sheet at the step
// ends, which removes the O(dt^1/2) error of the bound circulation (docs/numerics.md).
constexpr double k_shed_fraction = 0.3027218285983679;

bool finite(double v) {
    return std::isfinite(v);
}

// delta of zeta* = R (1 + delta) that puts the nascent vortex a distance eps behind the
// trailing edge: l delta^2 / (4 (1 + delta)) = eps.
double offset_for_distance(double eps, double l) {
    const double q = 4.0 * eps / l;
    return 0.5 * (q + std::sqrt(q * q + 4.0 * q));
}

std::string fmt_double(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
    return std::string(buf, res.ptr);
}

} // namespace

Simulation::Simulation(const CaseSpec& spec) : m_spec(spec) {
    const auto& sec = spec.section;
    const auto& ini = spec.motion.initial;
    m_flow.chord = sec.chord;
    m_flow.R = sec.chord / 4.0;
    m_flow.u_inf = spec.flow.u_inf;
    m_flow.beta = spec.flow.beta_deg * k_deg;
    m_flow.rho = spec.flow.rho;
    m_flow.Gamma_b0 = ini.Gamma_b;
    m_aeroelastic = spec.motion.type == MotionType::aeroelastic;
    m_stage_kutta = spec.solver.shedding == SheddingScheme::stage_kutta;
    m_dt = spec.solver.dt;
    m_steps = static_cast<std::int64_t>(std::llround(spec.solver.t_end / m_dt));
    if (spec.solver.shed_offset) {
        m_delta = *spec.solver.shed_offset;
    } else if (m_flow.u_inf > 0.0) {
        // Tied to the step: half the step's travel behind the edge (docs/numerics.md).
        m_delta = offset_for_distance(k_shed_fraction * m_flow.u_inf * m_dt, sec.chord);
    } else {
        m_delta = 0.1; // no free stream: nothing sets a travel, use the paper's value
    }
    m_zeta_star = cplx(m_flow.R * (1.0 + m_delta), 0.0);
    m_kappa_star = kutta_kappa(m_zeta_star, m_flow.R);

    const double l = sec.chord, rho = spec.flow.rho;
    m_mass = (k_pi / 4.0) * l * l * rho / sec.sigma;
    m_inertia = (k_pi / 128.0) * l * l * l * l * rho / sec.mu;
    m_wx = 2.0 * k_pi * sec.f_x_hz;
    m_wz = 2.0 * k_pi * sec.f_z_hz;
    m_wa = 2.0 * k_pi * sec.f_alpha_hz;
    m_cx = 2.0 * sec.damping.x * m_mass * m_wx;
    m_cz = 2.0 * sec.damping.z * m_mass * m_wz;
    m_ca = 2.0 * sec.damping.alpha * m_inertia * m_wa;
    m_Hx_e = sec.equilibrium.Hx.value_or(ini.Hx);
    m_Hz_e = sec.equilibrium.Hz.value_or(ini.Hz);
    m_alpha_e = sec.equilibrium.alpha_deg.value_or(ini.alpha_deg) * k_deg;

    // Everything the time loop touches is sized once: one vortex per step plus the nascent.
    const std::size_t cap = static_cast<std::size_t>(m_steps) + 3;
    for (auto* v : {&m_x, &m_z, &m_g, &m_x0, &m_z0, &m_xs, &m_zs, &m_ax, &m_az})
        v->assign(cap, 0.0);
    m_eval.reserve(cap);
    if (spec.solver.wake != WakeModel::flat) // the fused direct sums (wake_sums.hpp)
        m_eval.reserve_wake_sums(wake_sums_capacity(spec.solver.kernel, cap));
    m_input.flat_wake = spec.solver.wake == WakeModel::flat;
    m_input.local_velocities = !m_input.flat_wake;
    m_input.vortex_core = spec.solver.vortex_core;
    m_input.use_reference_kernel = spec.solver.kernel == KernelKind::reference;
    m_input.kernel.threads = spec.solver.threads;
    m_input.kernel.kind = spec.solver.kernel;
    m_input.kernel.fmm_tolerance = spec.solver.fmm_tolerance;
    m_input.fixed_zeta = &m_zeta_star;
    m_gust = GustField(spec.gust, m_flow.u_inf, m_flow.beta, cplx(ini.Hx, ini.Hz));
    if (m_gust.active()) m_input.gust = &m_gust;
}

PlateKinematics Simulation::prescribed(double t) const {
    const auto& m = m_spec.motion;
    PlateKinematics k;
    const double wa = 2.0 * k_pi * m.pitch.frequency_hz, pa = m.pitch.phase_deg * k_deg;
    const double Aa = m.pitch.amplitude_deg * k_deg;
    const double wh = 2.0 * k_pi * m.plunge.frequency_hz, ph = m.plunge.phase_deg * k_deg;
    const double Ah = m.plunge.amplitude;
    k.alpha = m.initial.alpha_deg * k_deg + Aa * std::sin(wa * t + pa);
    k.alpha_dot = Aa * wa * std::cos(wa * t + pa);
    k.alpha_ddot = -Aa * wa * wa * std::sin(wa * t + pa);
    k.H = cplx(m.initial.Hx, m.initial.Hz + Ah * std::sin(wh * t + ph));
    k.H_dot = cplx(0.0, Ah * wh * std::cos(wh * t + ph));
    k.H_ddot = cplx(0.0, -Ah * wh * wh * std::sin(wh * t + ph));
    return k;
}

PlateKinematics Simulation::kinematics(double t, const SectionState& s) const {
    if (!m_aeroelastic) return prescribed(t);
    PlateKinematics k;
    k.H = cplx(s.Hx, s.Hz), k.H_dot = cplx(s.Hx_dot, s.Hz_dot);
    k.alpha = s.alpha, k.alpha_dot = s.alpha_dot;
    return k;
}

double Simulation::kutta_strength(const PlateKinematics& k, double W,
                                  const GustPlateTerms& g) const {
    if (g.active)
        return -(k_pi * m_flow.chord * kutta_Ue(m_flow, k) + m_flow.Gamma_b0 + W + g.kutta) /
               m_kappa_star;
    return -(k_pi * m_flow.chord * kutta_Ue(m_flow, k) + m_flow.Gamma_b0 + W) / m_kappa_star;
}

// What the loads of one stage need besides the accelerations.
struct Simulation::StageContext {
    const WakeCoefficients* wc = nullptr;
    double Gamma_n = 0;        // nascent strength at this stage
    double kappa_rate_sum = 0; // sum_j Gamma_j d kappa(zeta_j)/dt over the convected vortices
    GustPlateTerms gust;       // the gust's wash on the plate (inactive without a gust)
    GustLoads gust_loads;      // and its load increments (acceleration independent)
};

Loads Simulation::stage_loads(const StageContext& c, const PlateKinematics& k,
                              double& gamma_dot) const {
    Loads L = closed_form_loads(m_flow, k, *c.wc);
    gamma_dot = 0.0;
    if (m_stage_kutta) {
        // Rate of the Kutta condition: d/dt (pi l U_e + W) + kappa* dGamma*/dt = 0.
        gamma_dot = c.gust.active
                        ? -(k_pi * m_flow.chord * kutta_Ue_rate(m_flow, k) + c.kappa_rate_sum +
                            c.gust.kutta_rate) /
                              m_kappa_star
                        : -(k_pi * m_flow.chord * kutta_Ue_rate(m_flow, k) + c.kappa_rate_sum) /
                              m_kappa_star;
        const std::size_t nf = m_n_free;
        const Loads d = nascent_vortex_loads(m_flow, k, m_zeta_star, c.Gamma_n, gamma_dot,
                                             m_eval.local_velocity(nf), m_eval.velocity(nf));
        // A flat plate carries pressure normal to itself only: the increment's tau part
        // (from the slip of a held vortex, O(Gamma_n)) is not a load on the plate.
        L.Fn += d.Fn, L.M += d.M;
    }
    if (c.gust.active) {
        L.Fn += c.gust_loads.Fn, L.M += c.gust_loads.M;
        // Trailing-edge suction of the whole flow: dw/dzeta(+R) with the gust's -i G / (2 pi R).
        const cplx te = c.wc->dw_te - cplx(0.0, c.gust.kutta / (2.0 * k_pi * m_flow.R));
        L.trailing_edge_suction =
            m_flow.rho * k_pi * m_flow.R * m_flow.R * std::norm(te) / m_flow.chord;
        L.Ft = -L.trailing_edge_suction;
    }
    return L;
}

void Simulation::solve_accelerations(const StageContext& c, const SectionState& s,
                                     PlateKinematics& kin) const {
    // The loads are affine in the accelerations (added mass, and the nascent strength's
    // rate): evaluate them at zero acceleration and at a unit normal acceleration and a unit
    // pitch acceleration, then solve the free degrees of freedom's equations together.
    const cplx nrm = plate_normal(kin.alpha), tau = plate_tau(kin.alpha);
    double g0, g1, g2;
    const Loads L0 = stage_loads(c, kin, g0);
    PlateKinematics k1 = kin;
    k1.H_ddot = nrm;
    const Loads L1 = stage_loads(c, k1, g1);
    PlateKinematics k2 = kin;
    k2.alpha_ddot = 1.0;
    const Loads L2 = stage_loads(c, k2, g2);
    // Fn = L0.Fn + aF (Hx'' n_x + Hz'' n_z) + bF alpha'', the same for Ft and M
    // (dV_n/dt = Hx'' n_x + Hz'' n_z - alpha_dot V_tau; the last part is in L0).
    const double aF = L1.Fn - L0.Fn, bF = L2.Fn - L0.Fn;
    const double aT = L1.Ft - L0.Ft, bT = L2.Ft - L0.Ft;
    const double aM = L1.M - L0.M, bM = L2.M - L0.M;
    const double nx = nrm.real(), nz = nrm.imag(), tx = tau.real(), tz = tau.imag();
    // Spring deflections; nonlinear springs (describing_function.hpp) only when asked, so
    // that linear springs give exactly the linear expressions.
    const NonlinearSpec& nl = m_spec.section.nonlinear;
    const double dz =
        is_linear(nl.z) ? s.Hz - m_Hz_e : plunge_restoring(nl.z, s.Hz - m_Hz_e, m_flow.chord);
    const double da =
        is_linear(nl.alpha) ? s.alpha - m_alpha_e : pitch_restoring(nl.alpha, s.alpha - m_alpha_e);
    // Unknowns (Hx'', Hz'', alpha''). The aerodynamic parts that depend on them move to the
    // left-hand side; the paper's Eqs. 30-32 are these rows with the added mass and inertia
    // written out (docs/model.md, "The typical section").
    Eigen::Matrix3d A;
    Eigen::Vector3d b;
    // Eq. 30, x component: m Hx'' = Re(Fn n + Ft tau) - m omega_x^2 (Hx - Hx_e) - c_x Hx_dot
    A.row(0) << m_mass - (nx * aF * nx + tx * aT * nx), -(nx * aF * nz + tx * aT * nz),
        -(nx * bF + tx * bT);
    b(0) = nx * L0.Fn + tx * L0.Ft - m_mass * m_wx * m_wx * (s.Hx - m_Hx_e) - m_cx * s.Hx_dot;
    // Eq. 30, z component: m Hz'' = Im(Fn n + Ft tau) - k_z g(dz) - c_z Hz_dot
    A.row(1) << -(nz * aF * nx + tz * aT * nx), m_mass - (nz * aF * nz + tz * aT * nz),
        -(nz * bF + tz * bT);
    b(1) = nz * L0.Fn + tz * L0.Ft - m_mass * m_wz * m_wz * dz - m_cz * s.Hz_dot;
    // Eq. 32: J alpha'' = -M_H - k_alpha f(da) - c_alpha alpha_dot  (M_H counter-clockwise)
    A.row(2) << aM * nx, aM * nz, m_inertia + bM;
    b(2) = -L0.M - m_inertia * m_wa * m_wa * da - m_ca * s.alpha_dot;
    // A locked coordinate's row and column drop out (the constrained equation, Eq. 31 form).
    const auto& fr = m_spec.motion.free;
    const bool is_free[3] = {fr.x, fr.z, fr.alpha};
    int idx[3], nfree = 0;
    for (int i = 0; i < 3; ++i)
        if (is_free[i]) idx[nfree++] = i;
    double acc[3] = {0, 0, 0};
    if (nfree > 0) {
        Eigen::MatrixXd Ar(nfree, nfree);
        Eigen::VectorXd br(nfree);
        for (int i = 0; i < nfree; ++i) {
            br(i) = b(idx[i]);
            for (int j = 0; j < nfree; ++j) Ar(i, j) = A(idx[i], idx[j]);
        }
        const Eigen::VectorXd q = Ar.partialPivLu().solve(br);
        for (int i = 0; i < nfree; ++i) acc[idx[i]] = q(i);
    }
    kin.H_ddot = cplx(acc[0], acc[1]);
    kin.alpha_ddot = acc[2];
}

StageResult Simulation::evaluate(double t, const SectionState& s, double* x, double* z,
                                 bool nascent_zero) {
    StageResult r;
    PlateKinematics kin = kinematics(t, s);
    const ConformalMap map = kin.map(m_flow);
    const std::size_t nf = m_n_free, n = n_all();
    // The stage buffers hold the nascent vortex in slot nf, at its circle point.
    m_input.x = x, m_input.z = z, m_input.gamma = m_g.data();
    m_input.n = n, m_input.n_moving = nf;
    if (m_stage_kutta) {
        const cplx xs = map.to_physical(m_zeta_star);
        x[nf] = xs.real(), z[nf] = xs.imag();
    }
    m_input.time = t;
    StageContext c;
    c.gust = gust_plate_terms(m_gust, m_flow, kin, t);
    const double W = m_eval.locate(m_flow, kin, m_input, nf);
    if (m_stage_kutta) {
        // Kutta condition at this stage: the nascent strength follows the state inside the
        // step. It starts each step from zero, which the Kutta condition of the previous
        // step's end already gives (set exactly, not to round-off, because the vortex released
        // then sits on the same circle point).
        r.Gamma_n = nascent_zero ? 0.0 : kutta_strength(kin, W, c.gust);
        m_g[nf] = r.Gamma_n;
    }
    m_eval.finish(m_flow, kin, m_input);
    const WakeCoefficients& wc = m_eval.coefficients();
    r.Gamma_b = wc.Gamma_b;

    c.wc = &wc;
    if (c.gust.active)
        c.gust_loads = gust_load_increments(m_gust, m_flow, kin, t, c.gust, [&](cplx zeta) {
            return m_eval.conj_velocity_circle(m_flow, kin, zeta);
        });
    c.Gamma_n = r.Gamma_n;
    // Rate of the Kutta sum over the convected vortices (independent of accelerations).
    if (m_stage_kutta) c.kappa_rate_sum = m_eval.kutta_rate_sum(m_g.data(), nf, m_flow.R);

    if (m_aeroelastic) solve_accelerations(c, s, kin);
    r.kin = kin;
    r.loads = stage_loads(c, kin, r.Gamma_n_dot);
    r.loads.leading_edge_suction = closed_form_loads(m_flow, kin, wc).leading_edge_suction;
    if (c.gust.active) {
        const cplx le = wc.dw_le - cplx(0.0, c.gust.kutta_le / (2.0 * k_pi * m_flow.R));
        r.loads.leading_edge_suction =
            m_flow.rho * k_pi * m_flow.R * m_flow.R * std::norm(le) / m_flow.chord;
    }
    return r;
}

void Simulation::shed(double t, const SectionState& s) {
    const PlateKinematics k = kinematics(t, s);
    const ConformalMap map = k.map(m_flow);
    m_input.x = m_x.data(), m_input.z = m_z.data(), m_input.gamma = m_g.data();
    m_input.n = m_n_free, m_input.n_moving = m_n_free;
    const double W = m_eval.locate(m_flow, k, m_input, m_n_free);
    const cplx xs = map.to_physical(m_zeta_star);
    m_x[m_n_free] = xs.real(), m_z[m_n_free] = xs.imag();
    m_g[m_n_free] = kutta_strength(k, W, gust_plate_terms(m_gust, m_flow, k, t));
    ++m_n_free;
}

namespace {

SectionState derivative(const StageResult& r) {
    SectionState d;
    d.Hx = r.kin.H_dot.real(), d.Hz = r.kin.H_dot.imag(), d.alpha = r.kin.alpha_dot;
    d.Hx_dot = r.kin.H_ddot.real(), d.Hz_dot = r.kin.H_ddot.imag(), d.alpha_dot = r.kin.alpha_ddot;
    return d;
}

SectionState axpy(const SectionState& a, double h, const SectionState& d) {
    SectionState o;
    o.Hx = a.Hx + h * d.Hx, o.Hz = a.Hz + h * d.Hz, o.alpha = a.alpha + h * d.alpha;
    o.Hx_dot = a.Hx_dot + h * d.Hx_dot, o.Hz_dot = a.Hz_dot + h * d.Hz_dot;
    o.alpha_dot = a.alpha_dot + h * d.alpha_dot;
    return o;
}

} // namespace

Simulation::StepLoads Simulation::rk4_step(double t, SectionState& s, const StageResult& r1) {
    const double dt = m_dt;
    const std::size_t nf = m_n_free;
    std::copy_n(m_x.begin(), nf, m_x0.begin());
    std::copy_n(m_z.begin(), nf, m_z0.begin());
    const SectionState s0 = s;
    SectionState acc = derivative(r1);
    for (std::size_t j = 0; j < nf; ++j) {
        const cplx u = m_eval.velocity(j);
        m_ax[j] = u.real(), m_az[j] = u.imag();
        m_xs[j] = m_x0[j] + 0.5 * dt * u.real(), m_zs[j] = m_z0[j] + 0.5 * dt * u.imag();
    }
    StepLoads after;
    auto add_loads = [&after](double w, const Loads& L) {
        after.Fn += w * L.Fn, after.Ft += w * L.Ft, after.M += w * L.M;
        after.leading_edge_suction += w * L.leading_edge_suction;
    };
    add_loads(1.0 / 6.0, r1.loads);
    SectionState ss = axpy(s0, 0.5 * dt, derivative(r1));
    const double stage_t[3] = {t + 0.5 * dt, t + 0.5 * dt, t + dt};
    const double stage_w[3] = {2.0, 2.0, 1.0};
    const double next_h[3] = {0.5 * dt, dt, 0.0};
    for (int k = 0; k < 3; ++k) {
        const StageResult rk = evaluate(stage_t[k], ss, m_xs.data(), m_zs.data(), false);
        const SectionState dk = derivative(rk);
        add_loads(stage_w[k] / 6.0, rk.loads);
        acc = axpy(acc, stage_w[k], dk);
        for (std::size_t j = 0; j < nf; ++j) {
            const cplx u = m_eval.velocity(j);
            m_ax[j] += stage_w[k] * u.real(), m_az[j] += stage_w[k] * u.imag();
            if (k < 2)
                m_xs[j] = m_x0[j] + next_h[k] * u.real(), m_zs[j] = m_z0[j] + next_h[k] * u.imag();
        }
        if (k < 2) ss = axpy(s0, next_h[k], dk);
    }
    for (std::size_t j = 0; j < nf; ++j) {
        m_x[j] = m_x0[j] + dt / 6.0 * m_ax[j];
        m_z[j] = m_z0[j] + dt / 6.0 * m_az[j];
    }
    s = axpy(s0, dt / 6.0, acc);
    if (!m_aeroelastic) s = SectionState{};
    after.valid = true;
    return after;
}

HistorySample Simulation::sample(double t, const StageResult& r, const StepLoads& before,
                                 const StepLoads& after) const {
    HistorySample h;
    h.time = t;
    h.Hx = r.kin.H.real(), h.Hz = r.kin.H.imag(), h.alpha = r.kin.alpha;
    h.Hx_dot = r.kin.H_dot.real(), h.Hz_dot = r.kin.H_dot.imag(), h.alpha_dot = r.kin.alpha_dot;
    h.Gamma_b = r.Gamma_b;
    StepLoads L;
    if (before.valid && after.valid) {
        L.Fn = 0.5 * (before.Fn + after.Fn), L.Ft = 0.5 * (before.Ft + after.Ft);
        L.M = 0.5 * (before.M + after.M);
        L.leading_edge_suction = 0.5 * (before.leading_edge_suction + after.leading_edge_suction);
    } else if (before.valid || after.valid) {
        L = before.valid ? before : after;
    } else { // a run that stopped at its first state: the stage loads of that state
        L.Fn = r.loads.Fn, L.Ft = r.loads.Ft, L.M = r.loads.M;
        L.leading_edge_suction = r.loads.leading_edge_suction;
    }
    h.Fn = L.Fn, h.Ft = L.Ft, h.leading_edge_suction = L.leading_edge_suction;
    h.M = -L.M; // nose up positive in outputs
    const cplx F = (L.Fn * plate_normal(r.kin.alpha) + L.Ft * plate_tau(r.kin.alpha)) *
                   std::polar(1.0, -m_flow.beta);
    h.drag = F.real(), h.lift = F.imag();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    h.Fn_rk = before.valid ? before.Fn : nan;
    h.M_rk = before.valid ? -before.M : nan;
    h.n_vortices = static_cast<std::int64_t>(n_all());
    h.gust_velocity = m_gust.profile(m_gust.xi(r.kin.H, t));
    return h;
}

SectionState Simulation::initial_state() const {
    const auto& ini = m_spec.motion.initial;
    const auto& fr = m_spec.motion.free;
    SectionState s;
    s.Hx = ini.Hx, s.Hz = ini.Hz, s.alpha = ini.alpha_deg * k_deg;
    s.Hx_dot = fr.x ? ini.Hx_dot : 0.0;
    s.Hz_dot = fr.z ? ini.Hz_dot : 0.0;
    s.alpha_dot = fr.alpha ? ini.alpha_dot_deg * k_deg : 0.0;
    return s;
}

std::optional<CaseOutcome> Simulation::stage_failure(double t, const SectionState& s,
                                                     const StageResult& r1) const {
    const bool ok = finite(r1.loads.Fn) && finite(r1.loads.M) && finite(r1.kin.alpha) &&
                    finite(r1.kin.H.real()) && finite(r1.kin.H.imag()) && finite(r1.Gamma_b);
    if (!ok)
        return CaseOutcome{m_aeroelastic ? CaseStatus::diverged : CaseStatus::failed,
                           "state or loads not finite at t = " + fmt_double(t) + " s", 0};
    if (!m_aeroelastic) return std::nullopt;
    const double max_alpha = m_spec.solver.divergence.max_alpha_deg * k_deg;
    const double max_H = m_spec.solver.divergence.max_H;
    const double da = std::abs(s.alpha - m_alpha_e);
    const double dH = std::abs(cplx(s.Hx - m_Hx_e, s.Hz - m_Hz_e));
    if (da <= max_alpha && dH <= max_H) return std::nullopt;
    return CaseOutcome{CaseStatus::diverged,
                       (da > max_alpha ? "|alpha - alpha_e| = " + fmt_double(da / k_deg) + " deg"
                                       : "|H - H_e| = " + fmt_double(dH) + " m") +
                           " passed the divergence bound at t = " + fmt_double(t) + " s",
                       0};
}

void Simulation::amalgamate_far_wake_at(double t, const SectionState& s) {
    const PlateKinematics k = kinematics(t, s);
    const cplx te = k.map(m_flow).trailing_edge();
    m_n_free =
        amalgamate_far_wake(m_x.data(), m_z.data(), m_g.data(), m_n_free, te,
                            std::polar(1.0, m_flow.beta), m_flow.chord, m_spec.solver.far_wake);
}

CaseOutcome Simulation::run(Observer& observer, const std::atomic<bool>* stop) {
    CaseOutcome out;
    SectionState s = initial_state();
    m_n_free = 0;
    const double dt = m_dt;
    const int hist_every = std::max(1, m_spec.output.history_every);
    const int wake_every = m_spec.output.wake_every;
    StepLoads before; // the step that ended at the current time
    // 0, or a restart's step with its state, wake and loads in place (checkpoint.cpp).
    const std::int64_t first_step = resume(s, before);

    for (std::int64_t step = first_step; step <= m_steps; ++step) {
        const double t = static_cast<double>(step) * dt;
        if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
            out.status = CaseStatus::interrupted;
            out.message = "interrupted at t = " + fmt_double(t) + " s";
            out.steps = step;
            save_checkpoint(step, s, before, false);
            return out;
        }
        if (!m_stage_kutta) shed(t, s); // the paper's fixed-position scheme: shed, then freeze
        const StageResult r1 =
            evaluate(t, s, m_x.data(), m_z.data(), m_stage_kutta && step > m_nascent_from);
        const bool last = step == m_steps;
        const bool record = step % hist_every == 0 || last;
        if ((wake_every > 0 && step % wake_every == 0) || last) {
            const std::size_t n = n_all();
            observer.wake(WakeSnapshot{t, {m_x.data(), n}, {m_z.data(), n}, {m_g.data(), n}});
        }
        // A diverged or failed case ends here with its last sample, like a completed one.
        std::optional<CaseOutcome> failure = stage_failure(t, s, r1);
        if (failure || last) {
            observer.history(sample(t, r1, before, StepLoads{}));
            save_checkpoint(step, s, before, !m_stage_kutta);
            if (!failure) break;
            failure->steps = step;
            return *failure;
        }

        const StepLoads after = rk4_step(t, s, r1);
        if (record) observer.history(sample(t, r1, before, after));
        before = after;
        if (m_stage_kutta) shed(t + dt, s); // release the nascent vortex with its final strength
        // Far wake (far_wake.hpp): amalgamate the vortices beyond the distance.
        if (m_spec.solver.far_wake.distance > 0.0) amalgamate_far_wake_at(t + dt, s);
        out.steps = step + 1;
    }
    out.status = CaseStatus::completed;
    return out;
}

} // namespace wakesweep::model
