#include "wakesweep/model/aerodynamics.hpp"

#include "wakesweep/model/gust.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace wakesweep::model {

namespace {
const cplx k_i(0.0, 1.0);
const cplx k_2pi_i(0.0, 2.0 * k_pi);
} // namespace

cplx dw_body(const FlowParams& f, const PlateKinematics& k, cplx zeta) {
    const double l = f.chord, R = f.R;
    const cplx v_inf = (l * f.u_inf / (4.0 * R)) * std::polar(1.0, k.alpha + f.beta);
    const cplx A = R * R * v_inf - k_i * (l * R * k.V_n() / 2.0);
    const cplx B = k_i * (k.alpha_dot * R * R * l * l / 16.0);
    const cplx z2 = zeta * zeta;
    return std::conj(v_inf) - A / z2 - 2.0 * B / (z2 * zeta) + f.Gamma_b0 / (k_2pi_i * zeta);
}

Loads closed_form_loads(const FlowParams& flow, const PlateKinematics& kin,
                        const WakeCoefficients& wc) {
    const double l = flow.chord, rho = flow.rho, pi = k_pi;
    const double ab = kin.alpha + flow.beta;
    const double U = flow.u_inf * std::sin(ab) - kin.V_n();
    const double uc = flow.u_inf * std::cos(ab);
    const double Vt = kin.V_tau();
    const double ad = kin.alpha_dot;
    const double Gb = wc.Gamma_b;
    const double bmr = wc.b_minus.real(), bmi = wc.b_minus.imag();
    const double bpr = wc.b_plus.real(), bpi = wc.b_plus.imag();
    const double cmr = wc.c_minus.real(), cmi = wc.c_minus.imag();
    const double cpr = wc.c_plus.real(), cpi = wc.c_plus.imag();

    // Eq. 24, normal force per unit density.
    const double Fn = -(pi / 4.0) * l * l * kin.V_n_dot() +
                      (-uc - Vt + (bmi + bpi) / (pi * l)) * Gb +
                      (pi / 4.0) * l * l * flow.u_inf * ad * std::cos(ab) -
                      (l / 2.0) * (wc.a1_dot.real() + ad * wc.a1.imag()) +
                      (2.0 * bmr * bmi - 2.0 * bpr * bpi + cpi - cmi) / (2.0 * pi * l) +
                      (ad * l / 4.0) * (bmi + bpi) + (bpi - bmi) * U;

    // Eq. 27, moment about the midchord per unit density (counter-clockwise positive).
    const double M = (pi / 128.0) * l * l * l * l * kin.alpha_ddot -
                     (pi / 4.0) * l * l * U * (uc + Vt) + (l / 2.0) * (uc + Vt) * wc.a1.real() +
                     (l / 2.0) * (bmi + bpi - wc.a1.imag()) * U -
                     (l * l / 16.0) * (wc.a2_dot.real() + 2.0 * ad * wc.a2.imag()) +
                     (Gb / (2.0 * pi) + ad * l * l / 8.0) * (bpi - bmi) +
                     (-2.0 * bmr * bmi - 2.0 * bpr * bpi + cpi + cmi - wc.d.imag()) / (4.0 * pi);

    // Eqs. 25-26, the trailing-edge suction F_tau (a magnitude acting towards the trailing edge).
    const double Ue = U + ad * l / 4.0;
    const double q1 = -pi * l * Ue + 2.0 * bpr;
    const double q2 = pi * pi * l * l * Ue * Ue - 4.0 * pi * l * bpr * Ue +
                      2.0 * (bmr * bmr + bmi * bmi + bpr * bpr - bpi * bpi + cpr - cmr);
    const double Ftau = (Gb * Gb - 2.0 * q1 * Gb + q2) / (4.0 * pi * l);

    Loads out;
    out.Fn = rho * Fn;
    out.M = rho * M;
    out.trailing_edge_suction = rho * Ftau;
    out.Ft = -out.trailing_edge_suction;
    out.leading_edge_suction = rho * pi * flow.R * flow.R * std::norm(wc.dw_le) / l;
    return out;
}

Loads impulse_loads(const FlowParams& flow, const PlateKinematics& kin, const VortexArrays& v) {
    const double l = flow.chord, R = flow.R, pi = k_pi;
    const ConformalMap map = kin.map(flow);
    const cplx n = plate_normal(kin.alpha);
    const cplx u_inf = flow.u_inf * std::polar(1.0, flow.beta);
    // S = sum G (z - R^2/conj z), S_dot = sum G (z_dot + R^2 conj(z_dot) / conj(z)^2)
    cplx S(0, 0), S_dot(0, 0), corr_force(0, 0);
    double ang = 0, corr_moment = 0;
    for (std::size_t j = 0; j < v.n; ++j) {
        const cplx z(v.zeta_re[j], v.zeta_im[j]);
        const cplx zd(v.zdot_re[j], v.zdot_im[j]);
        const cplx xd(v.xdot_re[j], v.xdot_im[j]);
        const double g = v.gamma[j];
        const cplx zc = std::conj(z);
        S += g * (z - R * R / zc);
        S_dot += g * (zd + R * R * std::conj(zd) / (zc * zc));
        const cplx r = map.to_physical(z) - kin.H;
        ang += g * (std::real(std::conj(r) * (xd - kin.H_dot)) +
                    (l * l * R * R / 8.0) * std::real(zd / (z * z * z)));
        if (v.uloc_re != nullptr) {
            const cplx ul(v.uloc_re[j], v.uloc_im[j]);
            corr_force += k_i * g * (ul - xd);
            corr_moment += g * std::real(std::conj(r) * (ul - xd));
        }
    }
    const double U = flow.u_inf * std::sin(kin.alpha + flow.beta) - kin.V_n();
    const double U_dot =
        flow.u_inf * std::cos(kin.alpha + flow.beta) * kin.alpha_dot - kin.V_n_dot();
    const cplx Q = (pi / 4.0) * l * l * U + (l / (4.0 * R)) * S;
    const cplx Q_dot = (pi / 4.0) * l * l * U_dot + (l / (4.0 * R)) * S_dot;
    const cplx P = -n * Q; // impulse per unit density
    // F = -dP/dt, plus the lift of the initial body circulation.
    const cplx F = n * (Q_dot - k_i * kin.alpha_dot * Q) +
                   k_i * flow.Gamma_b0 * (kin.H_dot - u_inf) + corr_force;
    const double M = (pi / 128.0) * l * l * l * l * kin.alpha_ddot + ang -
                     std::imag(std::conj(kin.H_dot - u_inf) * P) + corr_moment;
    Loads out;
    out.Fn = flow.rho * std::real(F * std::conj(n));
    // Total tangential force (leading-edge suction included) along tau.
    out.tangential_total = flow.rho * std::real(F * std::conj(plate_tau(kin.alpha)));
    out.M = flow.rho * M;
    return out;
}

Loads nascent_vortex_loads(const FlowParams& flow, const PlateKinematics& kin, cplx zeta_n,
                           double gamma_n, double gamma_n_dot, cplx u_local, cplx x_dot) {
    const double l = flow.chord, R = flow.R;
    const ConformalMap map = kin.map(flow);
    const cplx n = plate_normal(kin.alpha);
    const cplx r = map.to_physical(zeta_n) - kin.H;
    const cplx slip = u_local - x_dot;
    const cplx dF = n * (l / (4.0 * R)) * gamma_n_dot * (zeta_n - R * R / std::conj(zeta_n)) -
                    k_i * gamma_n * slip;
    const double g =
        0.5 * std::norm(r) - (l * l * R * R / 16.0) * std::real(1.0 / (zeta_n * zeta_n));
    const double dM = gamma_n_dot * (g - l * l / 16.0) - gamma_n * std::real(std::conj(r) * slip);
    Loads out;
    out.Fn = flow.rho * std::real(dF * std::conj(n));
    out.Ft = flow.rho * std::real(dF * std::conj(plate_tau(kin.alpha)));
    out.tangential_total = out.Ft;
    out.M = flow.rho * dM;
    return out;
}

WakeEvaluator::WakeEvaluator(std::size_t capacity) {
    reserve(capacity);
}

void WakeEvaluator::reserve(std::size_t cap) {
    for (auto* v : {&m_zr, &m_zi, &m_img_r, &m_img_i, &m_kr, &m_ki, &m_tr, &m_ti, &m_ux, &m_uz,
                    &m_lx, &m_lz, &m_zdr, &m_zdi})
        if (v->size() < cap) v->resize(cap);
    for (auto* v : {&m_src_r, &m_src_i, &m_src_g})
        if (v->size() < 2 * cap) v->resize(2 * cap);
    if (m_cells.capacity() < cap) m_cells.reserve(cap);
}

double WakeEvaluator::locate(const FlowParams& flow, const PlateKinematics& kin, const Input& in,
                             std::size_t kutta_count) {
    const std::size_t n = in.n, nm = in.n_moving;
    reserve(n); // no-op once sized to the case's final vortex count
    m_n = n;
    const double R = flow.R;
    const ConformalMap map = kin.map(flow);
    double W = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
        const cplx z = j < nm ? map.to_circle(cplx(in.x[j], in.z[j])) : in.fixed_zeta[j - nm];
        const cplx img = R * R / std::conj(z);
        m_zr[j] = z.real(), m_zi[j] = z.imag();
        m_img_r[j] = img.real(), m_img_i[j] = img.imag();
        if (j < kutta_count) W += in.gamma[j] * kutta_kappa(z, R);
    }
    return W;
}

void WakeEvaluator::finish(const FlowParams& flow, const PlateKinematics& kin, const Input& in) {
    const std::size_t n = in.n, nm = in.n_moving;
    m_gamma = in.gamma;
    const double R = flow.R;
    const ConformalMap map = kin.map(flow);
    for (std::size_t j = 0; j < n; ++j) {
        m_src_r[j] = m_zr[j], m_src_i[j] = m_zi[j], m_src_g[j] = in.gamma[j];
        m_src_r[n + j] = m_img_r[j], m_src_i[n + j] = m_img_i[j], m_src_g[n + j] = -in.gamma[j];
    }
    // Local velocities at every vortex (held ones too: the loads need them).
    const std::size_t t0 = in.local_velocities ? 0 : nm; // first target of the velocity sum
    const PointsView vortices{m_zr.data(), m_zi.data(), n};
    const PointsView targets{m_zr.data() + t0, m_zi.data() + t0, n - t0};
    const PointsView sources{m_src_r.data(), m_src_i.data(), 2 * n};
    const PointsView images{m_img_r.data(), m_img_i.data(), n};
    // One dispatch for both sums (direct, reference, fmm or auto; vortex_sums.hpp).
    KernelOptions kernel = in.kernel;
    if (in.use_reference_kernel) kernel.kind = KernelKind::reference;
    if (kernel.fmm_workspace == nullptr) kernel.fmm_workspace = &m_fmm;
    const bool fused =
        t0 == 0 && (kernel.kind == KernelKind::direct ||
                    (kernel.kind == KernelKind::automatic && !wake_fmm_preferred(n)));
    if (fused) {
        // Both sums in one pass, one division per pair of vortices (wake_sums.hpp).
        wake_sums(vortices, in.gamma, R, m_kr.data(), m_ki.data(), m_tr.data(), m_ti.data(),
                  kernel.threads, &m_wake_ws);
    } else {
        vortex_sum(targets, sources, m_src_g.data(), m_kr.data() + t0, m_ki.data() + t0, kernel);
        vortex_sum(images, vortices, in.gamma, m_tr.data(), m_ti.data(), kernel);
    }
    const cplx u_free = flow.u_inf * std::polar(1.0, flow.beta);
    if (t0 > 0)
        for (std::size_t j = 0; j < t0; ++j) m_lx[j] = u_free.real(), m_lz[j] = u_free.imag();

    for (std::size_t j = t0; j < n; ++j) {
        const cplx z(m_zr[j], m_zi[j]);
        // Local velocity less the vortex's own singular part, with the Routh correction.
        const cplx w_tilde = dw_body(flow, kin, z) + cplx(m_kr[j], m_ki[j]) / k_2pi_i;
        const cplx routh = in.gamma[j] / (2.0 * k_2pi_i) * ConformalMap::d2x_over_dx(z, R);
        const cplx u = std::conj((w_tilde - routh) / map.dx_dzeta(z));
        m_lx[j] = u.real(), m_lz[j] = u.imag();
    }
    if (in.vortex_core > 0.0) core_correction(in, t0);
    if (in.gust != nullptr)
        for (std::size_t j = t0; j < n; ++j) {
            const cplx xp =
                j < nm ? cplx(in.x[j], in.z[j]) : map.to_physical(cplx(m_zr[j], m_zi[j]));
            const cplx ug = in.gust->velocity(xp, in.time);
            m_lx[j] += ug.real(), m_lz[j] += ug.imag();
        }
    for (std::size_t j = 0; j < n; ++j) {
        const cplx z(m_zr[j], m_zi[j]);
        cplx xd;
        if (j < nm) {
            xd = in.flat_wake ? u_free : cplx(m_lx[j], m_lz[j]);
        } else {
            xd = map.point_velocity(z, kin.H_dot, kin.alpha_dot);
        }
        m_ux[j] = xd.real(), m_uz[j] = xd.imag();
        const cplx zd = j < nm ? map.zeta_rate(z, xd, kin.H_dot, kin.alpha_dot) : cplx(0, 0);
        m_zdr[j] = zd.real(), m_zdi[j] = zd.imag();
    }

    // Coefficients of Eq. 23, O(N) given the image sums T_j = sum_k G_k / (z_k - R^2/conj z_j).
    WakeCoefficients c;
    double gsum = 0;
    cplx te(0, 0), le(0, 0);
    const cplx Rc(R, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
        const double g = in.gamma[j];
        const cplx z(m_zr[j], m_zi[j]), zd(m_zdr[j], m_zdi[j]), img(m_img_r[j], m_img_i[j]);
        const cplx zc = std::conj(z), iz = 1.0 / z, iz2 = iz * iz;
        gsum += g;
        c.a1 += g * iz;
        c.a2 += g * iz2;
        c.a1_dot -= g * zd * iz2;
        c.a2_dot -= g * zd * iz2 * iz;
        c.b_minus += g / (z + Rc);
        c.b_plus += g / (z - Rc);
        const cplx T = -cplx(m_tr[j], m_ti[j]);
        c.c_minus += g / (zc + Rc) * T;
        c.c_plus += g / (zc - Rc) * T;
        c.d += g / zc * T;
        te += g * (1.0 / (Rc - z) - 1.0 / (Rc - img));
        le += g * (1.0 / (-Rc - z) - 1.0 / (-Rc - img));
    }
    c.a1 *= R;
    c.a2 *= R * R;
    c.a1_dot *= R;
    c.a2_dot *= 2.0 * R * R;
    c.b_minus *= R;
    c.b_plus *= R;
    c.c_minus *= 2.0 * R * R;
    c.c_plus *= 2.0 * R * R;
    c.d *= 2.0 * R * R;
    c.Gamma_b = flow.Gamma_b0 - gsum;
    c.dw_te = dw_body(flow, kin, Rc) + te / k_2pi_i;
    c.dw_le = dw_body(flow, kin, -Rc) + le / k_2pi_i;
    m_coef = c;
}

void WakeEvaluator::core_correction(const Input& in, std::size_t t0) {
    // Lamb-Oseen core as a short-range correction in the physical plane:
    // conj(u) += Gamma_k / (2 pi i d) * (-exp(-|d|^2 / r_c^2)), cut where it is below 1e-16
    // (|d|^2 > 37 r_c^2). Only pairs closer than the cut matter, so the vortices are binned in
    // square cells of the cut length and each vortex sums over its own and the eight
    // neighbouring cells: O(N) for a wake of bounded density, and the FMM or direct sums
    // stay the only long-range work. Order of a target's sum: cells in a fixed order, vortices
    // in index order inside a cell (reproducible; serial).
    const std::size_t n = in.n;
    const double rc2 = in.vortex_core * in.vortex_core, cut2 = 37.0 * rc2, h = std::sqrt(cut2);
    auto cell = [h](double v) { return static_cast<std::int64_t>(std::floor(v / h)); };
    auto key = [](std::int64_t cx, std::int64_t cz) {
        return (static_cast<std::uint64_t>(cx + (std::int64_t{1} << 31)) << 32) |
               static_cast<std::uint64_t>((cz + (std::int64_t{1} << 31)) & 0xffffffff);
    };
    m_cells.resize(n);
    for (std::size_t k = 0; k < n; ++k)
        m_cells[k] = {key(cell(in.x[k]), cell(in.z[k])), static_cast<std::uint32_t>(k)};
    std::sort(m_cells.begin(), m_cells.end());
    for (std::size_t j = t0; j < n; ++j) {
        const std::int64_t cx = cell(in.x[j]), cz = cell(in.z[j]);
        cplx corr(0, 0);
        for (std::int64_t dx = -1; dx <= 1; ++dx)
            for (std::int64_t dz = -1; dz <= 1; ++dz) {
                const std::uint64_t kk = key(cx + dx, cz + dz);
                auto it = std::lower_bound(m_cells.begin(), m_cells.end(),
                                           std::pair<std::uint64_t, std::uint32_t>{kk, 0});
                for (; it != m_cells.end() && it->first == kk; ++it) {
                    const std::size_t k = it->second;
                    const cplx d(in.x[j] - in.x[k], in.z[j] - in.z[k]);
                    const double r2 = std::norm(d);
                    if (r2 == 0.0 || r2 > cut2) continue;
                    corr -= in.gamma[k] * std::exp(-r2 / rc2) / (k_2pi_i * d);
                }
            }
        m_lx[j] += std::conj(corr).real();
        m_lz[j] += std::conj(corr).imag();
    }
}

VortexArrays WakeEvaluator::arrays(const double* gamma, bool with_local) const {
    return VortexArrays{m_zr.data(),
                        m_zi.data(),
                        m_zdr.data(),
                        m_zdi.data(),
                        m_ux.data(),
                        m_uz.data(),
                        with_local ? m_lx.data() : nullptr,
                        with_local ? m_lz.data() : nullptr,
                        gamma,
                        m_n};
}

cplx WakeEvaluator::conj_velocity_circle(const FlowParams& flow, const PlateKinematics& kin,
                                         cplx zeta) const {
    cplx s(0, 0);
    for (std::size_t j = 0; j < 2 * m_n; ++j) {
        const std::size_t jj = j < m_n ? j : j - m_n;
        const cplx src = j < m_n ? cplx(m_zr[jj], m_zi[jj]) : cplx(m_img_r[jj], m_img_i[jj]);
        const double g = j < m_n ? m_gamma[jj] : -m_gamma[jj];
        s += g / (zeta - src);
    }
    return dw_body(flow, kin, zeta) + s / k_2pi_i;
}

} // namespace wakesweep::model
