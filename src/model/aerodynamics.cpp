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
    for (auto* v :
         {&m_zr, &m_zi, &m_img_r, &m_img_i, &m_kr,  &m_ki,  &m_tr,  &m_ti,  &m_ux,  &m_uz,
          &m_lx, &m_lz, &m_zdr,   &m_zdi,   &m_izr, &m_izi, &m_imr, &m_imi, &m_ipr, &m_ipi})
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
    const double R = flow.R, R2 = R * R;
    // The inverse map (ConformalMap::to_circle, Eq. 11) with its constants out of the loop:
    // X = 2 chi (x - H) / l, zeta = R (X +- sqrt(X^2 - 1)), the root with |zeta| >= R.
    const cplx s_map = (2.0 / flow.chord) * std::polar(1.0, kin.alpha);
    const double sr = s_map.real(), si = s_map.imag(), Hr = kin.H.real(), Hi = kin.H.imag();
    double* __restrict zr = m_zr.data();
    double* __restrict zi = m_zi.data();
    // Real arithmetic and selects only, so that the loops vectorise.
#pragma omp simd
    for (std::size_t j = 0; j < nm; ++j) {
        const double dx = in.x[j] - Hr, dz = in.z[j] - Hi;
        const double Xr = sr * dx - si * dz, Xi = sr * dz + si * dx;
        // s = sqrt(X^2 - 1), the principal root (std::sqrt's branch) by the cancellation-free
        // half-angle formulas: t = sqrt((|w| + |Re w|) / 2), then (t, Im w / 2t) for
        // Re w >= 0, else (|Im w| / 2t, t sign(Im w)); no scaling needed at these |w|.
        const double a = Xr * Xr - Xi * Xi - 1.0, b = 2.0 * Xr * Xi;
        const double t = std::sqrt(0.5 * (std::sqrt(a * a + b * b) + std::abs(a)));
        const double h = t > 0.0 ? 0.5 / t : 0.0;
        const double s_r = a >= 0.0 ? t : std::abs(b) * h;
        const double s_i = a >= 0.0 ? b * h : std::copysign(t, b);
        // the root with |zeta| >= R: X + s when Re(conj(X) s) >= 0
        const bool plus = Xr * s_r + Xi * s_i >= 0.0;
        zr[j] = R * (plus ? Xr + s_r : Xr - s_r);
        zi[j] = R * (plus ? Xi + s_i : Xi - s_i);
    }
    for (std::size_t j = nm; j < n; ++j)
        zr[j] = in.fixed_zeta[j - nm].real(), zi[j] = in.fixed_zeta[j - nm].imag();
    double* __restrict izr = m_izr.data();
    double* __restrict izi = m_izi.data();
    double* __restrict imr = m_imr.data();
    double* __restrict imi = m_imi.data();
    double* __restrict ipr = m_ipr.data();
    double* __restrict ipi = m_ipi.data();
    double* __restrict gr = m_img_r.data();
    double* __restrict gi = m_img_i.data();
#pragma omp simd
    for (std::size_t j = 0; j < n; ++j) {
        // 1/w = conj(w) / |w|^2: |w| is far from the limits of double here.
        const double a = zr[j], b = zi[j];
        const double q0 = 1.0 / (a * a + b * b);
        const double q1 = 1.0 / ((a - R) * (a - R) + b * b);
        const double q2 = 1.0 / ((a + R) * (a + R) + b * b);
        izr[j] = a * q0, izi[j] = -b * q0;
        imr[j] = (a - R) * q1, imi[j] = -b * q1;
        ipr[j] = (a + R) * q2, ipi[j] = -b * q2;
        gr[j] = R2 * a * q0, gi[j] = R2 * b * q0; // R^2 / conj(zeta)
    }
    // kutta_kappa: (R^2 - |zeta|^2) / |R - zeta|^2
    double W = 0.0;
    for (std::size_t j = 0; j < kutta_count; ++j)
        W += in.gamma[j] * (R2 - (zr[j] * zr[j] + zi[j] * zi[j])) *
             (imr[j] * imr[j] + imi[j] * imi[j]);
    return W;
}

double WakeEvaluator::kutta_rate_sum(const double* gamma, std::size_t count) const {
    // kutta_kappa_rate: 2 Re(R zeta_dot / (R - zeta)^2), (R - zeta)^-2 = (1 / (zeta - R))^2.
    double s = 0.0;
    for (std::size_t j = 0; j < count; ++j) {
        const cplx im(m_imr[j], m_imi[j]);
        s += gamma[j] * 2.0 * std::real(m_flow_R * cplx(m_zdr[j], m_zdi[j]) * (im * im));
    }
    return s;
}

void WakeEvaluator::finish(const FlowParams& flow, const PlateKinematics& kin, const Input& in) {
    const std::size_t n = in.n, nm = in.n_moving;
    m_gamma = in.gamma;
    const double R = flow.R, R2 = R * R, l = flow.chord;
    m_flow_R = R;
    const ConformalMap map = kin.map(flow);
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
        for (std::size_t j = 0; j < n; ++j) {
            m_src_r[j] = m_zr[j], m_src_i[j] = m_zi[j], m_src_g[j] = in.gamma[j];
            m_src_r[n + j] = m_img_r[j], m_src_i[n + j] = m_img_i[j];
            m_src_g[n + j] = -in.gamma[j];
        }
        vortex_sum(targets, sources, m_src_g.data(), m_kr.data() + t0, m_ki.data() + t0, kernel);
        vortex_sum(images, vortices, in.gamma, m_tr.data(), m_ti.data(), kernel);
    }
    const cplx u_free = flow.u_inf * std::polar(1.0, flow.beta);
    if (t0 > 0)
        for (std::size_t j = 0; j < t0; ++j) m_lx[j] = u_free.real(), m_lz[j] = u_free.imag();

    // The per-vortex quotients from the three stored inverses (locate), the map's constants
    // out of the loop:
    //   dw_body(zeta) = conj(v_inf) - A iz^2 - 2 B iz^3 + G0 / (2 pi i) iz,
    //   x''/x' = 2 R^2 iz / ((zeta - R)(zeta + R)),
    //   1 / x'(zeta) = (R / c) zeta^2 / ((zeta - R)(zeta + R)),   1 / c = 4 chi / l.
    const cplx v_inf = (l * flow.u_inf / (4.0 * R)) * std::polar(1.0, kin.alpha + flow.beta);
    const cplx cv = std::conj(v_inf);
    const cplx A = R2 * v_inf - k_i * (l * R * kin.V_n() / 2.0);
    const cplx B2 = 2.0 * k_i * (kin.alpha_dot * R2 * l * l / 16.0);
    const cplx inv_2pi_i = 1.0 / k_2pi_i;
    const cplx G0 = flow.Gamma_b0 * inv_2pi_i;
    const cplx routh_f = R2 * inv_2pi_i; // Gamma / (4 pi i) * 2 R^2
    const cplx c_map = map.c();
    const cplx R_over_c = R * (4.0 / l) * std::polar(1.0, kin.alpha);
    auto inv_dx = [&](std::size_t j) {
        const cplx z(m_zr[j], m_zi[j]);
        return R_over_c * (z * z) * (cplx(m_imr[j], m_imi[j]) * cplx(m_ipr[j], m_ipi[j]));
    };
    for (std::size_t j = t0; j < n; ++j) {
        const cplx iz(m_izr[j], m_izi[j]), iz2 = iz * iz;
        const cplx q = cplx(m_imr[j], m_imi[j]) * cplx(m_ipr[j], m_ipi[j]);
        // Local velocity less the vortex's own singular part, with the Routh correction.
        const cplx w_tilde =
            cv - A * iz2 - B2 * (iz2 * iz) + G0 * iz + cplx(m_kr[j], m_ki[j]) * inv_2pi_i;
        const cplx routh = (in.gamma[j] * routh_f) * (iz * q);
        const cplx z(m_zr[j], m_zi[j]);
        const cplx u = std::conj((w_tilde - routh) * (R_over_c * (z * z) * q));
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
    // point_velocity(zeta) = H_dot - i alpha_dot c (zeta / R + R iz); zeta_rate = (x_dot -
    // point_velocity) / x'(zeta).
    const cplx rot = -k_i * kin.alpha_dot * c_map;
    for (std::size_t j = 0; j < n; ++j) {
        const cplx z(m_zr[j], m_zi[j]), iz(m_izr[j], m_izi[j]);
        const cplx pv = kin.H_dot + rot * (z / R + R * iz);
        if (j < nm) {
            const cplx xd = in.flat_wake ? u_free : cplx(m_lx[j], m_lz[j]);
            m_ux[j] = xd.real(), m_uz[j] = xd.imag();
            const cplx zd = (xd - pv) * inv_dx(j);
            m_zdr[j] = zd.real(), m_zdi[j] = zd.imag();
        } else {
            m_ux[j] = pv.real(), m_uz[j] = pv.imag();
            m_zdr[j] = 0.0, m_zdi[j] = 0.0;
        }
    }

    // Coefficients of Eq. 23, O(N) given the image sums T_j = sum_k G_k / (z_k - R^2/conj z_j),
    // with 1 / conj(zeta +- R) = conj(1 / (zeta +- R)) and, for the image R^2 / conj(zeta),
    // 1 / (+-R - R^2 / conj zeta) = +-(conj zeta / R) conj(1 / (zeta -+ R)).
    WakeCoefficients c;
    double gsum = 0;
    cplx te(0, 0), le(0, 0);
    for (std::size_t j = 0; j < n; ++j) {
        const double g = in.gamma[j];
        const cplx z(m_zr[j], m_zi[j]), zd(m_zdr[j], m_zdi[j]);
        const cplx iz(m_izr[j], m_izi[j]), im(m_imr[j], m_imi[j]), ip(m_ipr[j], m_ipi[j]);
        const cplx zc = std::conj(z), iz2 = iz * iz;
        gsum += g;
        c.a1 += g * iz;
        c.a2 += g * iz2;
        c.a1_dot -= g * zd * iz2;
        c.a2_dot -= g * zd * iz2 * iz;
        c.b_minus += g * ip;
        c.b_plus += g * im;
        const cplx T = -cplx(m_tr[j], m_ti[j]);
        c.c_minus += g * std::conj(ip) * T;
        c.c_plus += g * std::conj(im) * T;
        c.d += g * std::conj(iz) * T;
        const cplx zc_R = zc / R;
        te -= g * (im + zc_R * std::conj(im));
        le -= g * (ip - zc_R * std::conj(ip));
    }
    c.a1 *= R;
    c.a2 *= R2;
    c.a1_dot *= R;
    c.a2_dot *= 2.0 * R2;
    c.b_minus *= R;
    c.b_plus *= R;
    c.c_minus *= 2.0 * R2;
    c.c_plus *= 2.0 * R2;
    c.d *= 2.0 * R2;
    c.Gamma_b = flow.Gamma_b0 - gsum;
    const cplx Rc(R, 0.0);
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
