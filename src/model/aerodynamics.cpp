#include "wakesweep/model/aerodynamics.hpp"

#include "wakesweep/model/gust.hpp"

#include "kernel_targets.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace wakesweep::model {

namespace {
const cplx k_i(0.0, 1.0);
const cplx k_2pi_i(0.0, 2.0 * k_pi);

// c = a b on pairs of doubles: GCC vectorises the per-vortex loops written with these but not
// with std::complex values ("no vectype" for a complex double) or small structs.
WAKESWEEP_INLINE void cmul(double ar, double ai, double br, double bi, double& cr, double& ci) {
    cr = ar * br - ai * bi;
    ci = ar * bi + ai * br;
}
} // namespace

namespace {
// dw_body(zeta) = conj(v_inf) - A / zeta^2 - 2 B / zeta^3 + G0 / (2 pi i zeta): its constants,
// computed once per evaluation (a sincos).
struct DwBodyTerms {
    cplx cv, A, B2, G0; // conj(v_inf), A, 2 B, Gamma_b0 / (2 pi i)
};
DwBodyTerms dw_body_terms(const FlowParams& f, const PlateKinematics& k) {
    const double l = f.chord, R = f.R;
    const cplx v_inf = (l * f.u_inf / (4.0 * R)) * std::polar(1.0, k.alpha + f.beta);
    return {std::conj(v_inf), R * R * v_inf - k_i * (l * R * k.V_n() / 2.0),
            2.0 * k_i * (k.alpha_dot * R * R * l * l / 16.0), f.Gamma_b0 / k_2pi_i};
}
} // namespace

cplx dw_body(const FlowParams& f, const PlateKinematics& k, cplx zeta) {
    const DwBodyTerms t = dw_body_terms(f, k);
    const cplx z2 = zeta * zeta;
    return t.cv - t.A / z2 - t.B2 / (z2 * zeta) + t.G0 / zeta;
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

namespace {

// ---- The per-vortex loops of a wake evaluation, compiled per ISA (kernel_targets.hpp) like
// the vortex sums: each body below is one always-inline function, built for the baseline,
// x86-64-v3 and x86-64-v4 and run in the build of kernel_isa(). Plain pointers, pairs of
// doubles (cmul) and selects only, so that the loops vectorise; serial, so every thread count
// gives the same bits (each ISA its own, at round-off: the reductions' lanes differ). ----

// The inverse map (ConformalMap::to_circle, Eq. 11) of the nm moving vortices, then the three
// inverses of every vortex and its image.
struct LocateLoop {
    const double *x, *z;
    std::size_t nm, n;
    double sr, si, Hr, Hi, R; // s = 2 chi / l; H
    double *zr, *zi, *izr, *izi, *imr, *imi, *ipr, *ipi, *gr, *gi;
};
WAKESWEEP_INLINE void locate_body(const LocateLoop& a) {
    const double sr = a.sr, si = a.si, Hr = a.Hr, Hi = a.Hi, R = a.R, R2 = R * R;
    const double *x = a.x, *z = a.z;
    double *zr = a.zr, *zi = a.zi;
#pragma omp simd
    for (std::size_t j = 0; j < a.nm; ++j) {
        // X = 2 chi (x - H) / l, zeta = R (X +- sqrt(X^2 - 1)), the root with |zeta| >= R.
        const double dx = x[j] - Hr, dz = z[j] - Hi;
        const double Xr = sr * dx - si * dz, Xi = sr * dz + si * dx;
        // s = sqrt(X^2 - 1), the principal root (std::sqrt's branch) by the cancellation-free
        // half-angle formulas: t = sqrt((|w| + |Re w|) / 2), then (t, Im w / 2t) for
        // Re w >= 0, else (|Im w| / 2t, t sign(Im w)); no scaling needed at these |w|.
        const double wa = Xr * Xr - Xi * Xi - 1.0, wb = 2.0 * Xr * Xi;
        const double t = std::sqrt(0.5 * (std::sqrt(wa * wa + wb * wb) + std::abs(wa)));
        const double h = 0.5 / std::max(t, 1e-300); // t = 0 only at X = +-1 (the edges)
        // every candidate computed, then selected (if-conversion of the loop)
        const double bh = wb * h, abh = std::abs(wb) * h, ct = std::copysign(t, wb);
        const bool right = wa >= 0.0;
        const double s_r = right ? t : abh, s_i = right ? bh : ct;
        // the root with |zeta| >= R: X + s when Re(conj(X) s) >= 0
        const bool plus = Xr * s_r + Xi * s_i >= 0.0;
        const double pr = R * (Xr + s_r), pi = R * (Xi + s_i);
        const double mr = R * (Xr - s_r), mi = R * (Xi - s_i);
        zr[j] = plus ? pr : mr;
        zi[j] = plus ? pi : mi;
    }
    double *izr = a.izr, *izi = a.izi, *imr = a.imr, *imi = a.imi, *ipr = a.ipr, *ipi = a.ipi;
    double *gr = a.gr, *gi = a.gi;
#pragma omp simd
    for (std::size_t j = 0; j < a.n; ++j) {
        // 1/w = conj(w) / |w|^2: |w| is far from the limits of double here.
        const double p = zr[j], q = zi[j];
        const double q0 = 1.0 / (p * p + q * q);
        const double q1 = 1.0 / ((p - R) * (p - R) + q * q);
        const double q2 = 1.0 / ((p + R) * (p + R) + q * q);
        izr[j] = p * q0, izi[j] = -q * q0;
        imr[j] = (p - R) * q1, imi[j] = -q * q1;
        ipr[j] = (p + R) * q2, ipi[j] = -q * q2;
        gr[j] = R2 * p * q0, gi[j] = R2 * q * q0; // R^2 / conj(zeta)
    }
}

// The local velocities of the targets [t0, n), less each vortex's own singular part, with the
// Routh correction (see WakeEvaluator::local_velocities).
struct VelocityLoop {
    std::size_t t0, n;
    const double *zr, *zi, *izr, *izi, *imr, *imi, *ipr, *ipi, *kr, *ki, *gamma;
    cplx cv, A, B2, G0, inv_2pi_i, routh_f, R_over_c;
    double *lx, *lz;
};
WAKESWEEP_INLINE void velocity_body(const VelocityLoop& a) {
    const double cvr = a.cv.real(), cvi = a.cv.imag(), Ar = a.A.real(), Ai = a.A.imag();
    const double B2r = a.B2.real(), B2i = a.B2.imag(), G0r = a.G0.real(), G0i = a.G0.imag();
    const double i2r = a.inv_2pi_i.real(), i2i = a.inv_2pi_i.imag();
    const double rfr = a.routh_f.real(), rfi = a.routh_f.imag();
    const double Rcr = a.R_over_c.real(), Rci = a.R_over_c.imag();
    const double *zr = a.zr, *zi = a.zi, *izr = a.izr, *izi = a.izi, *imr = a.imr, *imi = a.imi;
    const double *ipr = a.ipr, *ipi = a.ipi, *kr = a.kr, *ki = a.ki, *gam = a.gamma;
    double *lx = a.lx, *lz = a.lz;
#pragma omp simd
    for (std::size_t j = a.t0; j < a.n; ++j) {
        const double ar = izr[j], ai = izi[j];
        double a2r, a2i, a3r, a3i, qr, qi, t1r, t1i, t2r, t2i, t3r, t3i, t4r, t4i, t5r, t5i;
        cmul(ar, ai, ar, ai, a2r, a2i);               // iz^2
        cmul(a2r, a2i, ar, ai, a3r, a3i);             // iz^3
        cmul(imr[j], imi[j], ipr[j], ipi[j], qr, qi); // 1 / (zeta^2 - R^2)
        cmul(Ar, Ai, a2r, a2i, t1r, t1i);             // A iz^2
        cmul(B2r, B2i, a3r, a3i, t2r, t2i);           // 2 B iz^3
        cmul(G0r, G0i, ar, ai, t3r, t3i);             // G0 / (2 pi i) iz
        cmul(kr[j], ki[j], i2r, i2i, t4r, t4i);       // K / (2 pi i)
        cmul(ar, ai, qr, qi, t5r, t5i);               // iz q
        double rr, ri;                                // the Routh term
        cmul(gam[j] * rfr, gam[j] * rfi, t5r, t5i, rr, ri);
        const double wr = cvr - t1r - t2r + t3r + t4r - rr;
        const double wi = cvi - t1i - t2i + t3i + t4i - ri;
        double z2r, z2i, dr, di, ur, ui;
        cmul(zr[j], zi[j], zr[j], zi[j], z2r, z2i);
        cmul(z2r, z2i, qr, qi, dr, di);
        cmul(Rcr, Rci, dr, di, dr, di); // 1 / x'(zeta)
        cmul(wr, wi, dr, di, ur, ui);
        lx[j] = ur, lz[j] = -ui;
    }
}

// The zeta rates of the nm moving vortices from their convection velocities (ux, uz):
// zeta_dot = (x_dot - point_velocity) / x'(zeta), point_velocity = H_dot + rot (zeta/R + R iz).
struct ConvectionLoop {
    std::size_t nm;
    const double *zr, *zi, *izr, *izi, *imr, *imi, *ipr, *ipi, *ux, *uz;
    double R;
    cplx H_dot, rot, R_over_c;
    double *zdr, *zdi;
};
WAKESWEEP_INLINE void convection_body(const ConvectionLoop& a) {
    const double R = a.R, inv_R = 1.0 / R;
    const double Rcr = a.R_over_c.real(), Rci = a.R_over_c.imag();
    const double Hdr = a.H_dot.real(), Hdi = a.H_dot.imag();
    const double rotr = a.rot.real(), roti = a.rot.imag();
    const double *zr = a.zr, *zi = a.zi, *izr = a.izr, *izi = a.izi, *imr = a.imr, *imi = a.imi;
    const double *ipr = a.ipr, *ipi = a.ipi, *ux = a.ux, *uz = a.uz;
    double *zdr = a.zdr, *zdi = a.zdi;
#pragma omp simd
    for (std::size_t j = 0; j < a.nm; ++j) {
        double pvr, pvi, z2r, z2i, qr, qi, dr, di, zdr_, zdi_;
        cmul(rotr, roti, inv_R * zr[j] + R * izr[j], inv_R * zi[j] + R * izi[j], pvr, pvi);
        pvr += Hdr, pvi += Hdi; // point_velocity
        cmul(zr[j], zi[j], zr[j], zi[j], z2r, z2i);
        cmul(imr[j], imi[j], ipr[j], ipi[j], qr, qi);
        cmul(z2r, z2i, qr, qi, dr, di);
        cmul(Rcr, Rci, dr, di, dr, di); // 1 / x'(zeta)
        cmul(ux[j] - pvr, uz[j] - pvi, dr, di, zdr_, zdi_);
        zdr[j] = zdr_, zdi[j] = zdi_;
    }
}

// The sums of Eq. 23's coefficients (see WakeEvaluator::wake_coefficients), in the order
// gsum, a1, a2, a1_dot, a2_dot, b_minus, b_plus, c_minus, c_plus, d, te, le (real, imaginary).
struct CoefficientLoop {
    std::size_t n;
    const double *gamma, *zr, *zi, *zdr, *zdi, *izr, *izi, *imr, *imi, *ipr, *ipi, *tr, *ti;
    double R;
};
using CoefficientSums = std::array<double, 23>;
WAKESWEEP_INLINE CoefficientSums coefficient_body(const CoefficientLoop& a) {
    const double inv_R = 1.0 / a.R;
    const double *gam = a.gamma, *zr = a.zr, *zi = a.zi, *zdr = a.zdr, *zdi = a.zdi;
    const double *izr = a.izr, *izi = a.izi, *imr = a.imr, *imi = a.imi, *ipr = a.ipr, *ipi = a.ipi,
                 *tr = a.tr, *ti = a.ti;
    double gsum = 0, a1r = 0, a1i = 0, a2r = 0, a2i = 0, a1dr = 0, a1di = 0, a2dr = 0, a2di = 0;
    double bmr = 0, bmi = 0, bpr = 0, bpi = 0, cmr = 0, cmi = 0, cpr = 0, cpi = 0, dr = 0, di = 0;
    double ter = 0, tei = 0, ler = 0, lei = 0;
#pragma omp simd reduction(+ : gsum, a1r, a1i, a2r, a2i, a1dr, a1di, a2dr, a2di, bmr, bmi, bpr,   \
                               bpi, cmr, cmi, cpr, cpi, dr, di, ter, tei, ler, lei)
    for (std::size_t j = 0; j < a.n; ++j) {
        const double g = gam[j];
        const double ar = izr[j], ai = izi[j], mr = imr[j], mi = imi[j], pr = ipr[j], pi = ipi[j];
        const double Tr = -tr[j], Ti = -ti[j];
        double a2r_, a2i_, d2r, d2i, d3r, d3i, cmr_, cmi_, cpr_, cpi_, ddr, ddi;
        cmul(ar, ai, ar, ai, a2r_, a2i_);                       // iz^2
        cmul(zdr[j], zdi[j], a2r_, a2i_, d2r, d2i);             // zeta_dot iz^2
        cmul(d2r, d2i, ar, ai, d3r, d3i);                       // zeta_dot iz^3
        cmul(pr, -pi, Tr, Ti, cmr_, cmi_);                      // conj(1 / (zeta + R)) T
        cmul(mr, -mi, Tr, Ti, cpr_, cpi_);                      // conj(1 / (zeta - R)) T
        cmul(ar, -ai, Tr, Ti, ddr, ddi);                        // conj(iz) T
        const double zcr = zr[j] * inv_R, zci = -zi[j] * inv_R; // conj(zeta) / R
        double tmr, tmi, lmr, lmi;
        cmul(zcr, zci, mr, -mi, tmr, tmi);
        cmul(zcr, zci, pr, -pi, lmr, lmi);
        gsum += g;
        a1r += g * ar, a1i += g * ai;
        a2r += g * a2r_, a2i += g * a2i_;
        a1dr -= g * d2r, a1di -= g * d2i;
        a2dr -= g * d3r, a2di -= g * d3i;
        bmr += g * pr, bmi += g * pi;
        bpr += g * mr, bpi += g * mi;
        cmr += g * cmr_, cmi += g * cmi_;
        cpr += g * cpr_, cpi += g * cpi_;
        dr += g * ddr, di += g * ddi;
        ter -= g * (mr + tmr), tei -= g * (mi + tmi);
        ler -= g * (pr - lmr), lei -= g * (pi - lmi);
    }
    return {gsum, a1r, a1i, a2r, a2i, a1dr, a1di, a2dr, a2di, bmr, bmi, bpr,
            bpi,  cmr, cmi, cpr, cpi, dr,   di,   ter,  tei,  ler, lei};
}

#define WAKESWEEP_AERO_ENTRY(suffix, attr)                                                         \
    attr void locate_loop_##suffix(const LocateLoop& a) {                                          \
        locate_body(a);                                                                            \
    }                                                                                              \
    attr void velocity_loop_##suffix(const VelocityLoop& a) {                                      \
        velocity_body(a);                                                                          \
    }                                                                                              \
    attr void convection_loop_##suffix(const ConvectionLoop& a) {                                  \
        convection_body(a);                                                                        \
    }                                                                                              \
    attr CoefficientSums coefficient_loop_##suffix(const CoefficientLoop& a) {                     \
        return coefficient_body(a);                                                                \
    }
WAKESWEEP_AERO_ENTRY(v0, )
WAKESWEEP_AERO_ENTRY(v3, WAKESWEEP_TARGET_V3)
WAKESWEEP_AERO_ENTRY(v4, WAKESWEEP_TARGET_V4)
#undef WAKESWEEP_AERO_ENTRY

// The build of kernel_isa() of each loop.
#define WAKESWEEP_AERO_DISPATCH(name, Args, Result)                                                \
    Result name(const Args& a) {                                                                   \
        switch (kernel_isa()) {                                                                    \
        case KernelIsa::x86_64_v4:                                                                 \
            return name##_v4(a);                                                                   \
        case KernelIsa::x86_64_v3:                                                                 \
            return name##_v3(a);                                                                   \
        case KernelIsa::baseline:                                                                  \
            break;                                                                                 \
        }                                                                                          \
        return name##_v0(a);                                                                       \
    }
WAKESWEEP_AERO_DISPATCH(locate_loop, LocateLoop, void)
WAKESWEEP_AERO_DISPATCH(velocity_loop, VelocityLoop, void)
WAKESWEEP_AERO_DISPATCH(convection_loop, ConvectionLoop, void)
WAKESWEEP_AERO_DISPATCH(coefficient_loop, CoefficientLoop, CoefficientSums)
#undef WAKESWEEP_AERO_DISPATCH

} // namespace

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
    // The held vortices first (the loop maps the moving ones, then inverts all).
    for (std::size_t j = nm; j < n; ++j)
        m_zr[j] = in.fixed_zeta[j - nm].real(), m_zi[j] = in.fixed_zeta[j - nm].imag();
    const cplx s_map = (2.0 / flow.chord) * std::polar(1.0, kin.alpha);
    locate_loop(LocateLoop{in.x, in.z, nm, n, s_map.real(), s_map.imag(), kin.H.real(),
                           kin.H.imag(), R, m_zr.data(), m_zi.data(), m_izr.data(), m_izi.data(),
                           m_imr.data(), m_imi.data(), m_ipr.data(), m_ipi.data(), m_img_r.data(),
                           m_img_i.data()});
    const double *zr = m_zr.data(), *zi = m_zi.data(), *imr = m_imr.data(), *imi = m_imi.data();
    // kutta_kappa: (R^2 - |zeta|^2) / |R - zeta|^2
    double W = 0.0;
    for (std::size_t j = 0; j < kutta_count; ++j)
        W += in.gamma[j] * (R2 - (zr[j] * zr[j] + zi[j] * zi[j])) *
             (imr[j] * imr[j] + imi[j] * imi[j]);
    return W;
}

double WakeEvaluator::kutta_rate_sum(const double* gamma, std::size_t count, double R) const {
    // kutta_kappa_rate: 2 Re(R zeta_dot / (R - zeta)^2), (R - zeta)^-2 = (1 / (zeta - R))^2.
    double s = 0.0;
    for (std::size_t j = 0; j < count; ++j) {
        const cplx im(m_imr[j], m_imi[j]);
        s += gamma[j] * 2.0 * std::real(R * cplx(m_zdr[j], m_zdi[j]) * (im * im));
    }
    return s;
}

void WakeEvaluator::finish(const FlowParams& flow, const PlateKinematics& kin, const Input& in) {
    m_gamma = in.gamma;
    // Local velocities at every vortex (held ones too: the loads need them).
    const std::size_t t0 = in.local_velocities ? 0 : in.n_moving; // first velocity target
    cauchy_sums(flow, in, t0);
    local_velocities(flow, kin, in, t0);
    convection_velocities(flow, kin, in);
    m_coef = wake_coefficients(flow, kin, in);
}

void WakeEvaluator::cauchy_sums(const FlowParams& flow, const Input& in, std::size_t t0) {
    const std::size_t n = in.n;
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
        wake_sums(vortices, in.gamma, flow.R, m_kr.data(), m_ki.data(), m_tr.data(), m_ti.data(),
                  kernel.threads, &m_wake_ws);
        return;
    }
    for (std::size_t j = 0; j < n; ++j) {
        m_src_r[j] = m_zr[j], m_src_i[j] = m_zi[j], m_src_g[j] = in.gamma[j];
        m_src_r[n + j] = m_img_r[j], m_src_i[n + j] = m_img_i[j];
        m_src_g[n + j] = -in.gamma[j];
    }
    vortex_sum(targets, sources, m_src_g.data(), m_kr.data() + t0, m_ki.data() + t0, kernel);
    vortex_sum(images, vortices, in.gamma, m_tr.data(), m_ti.data(), kernel);
}

// The per-vortex quotients from the three stored inverses (locate), the constants out of the
// loops:
//   dw_body(zeta) = conj(v_inf) - A iz^2 - 2 B iz^3 + G0 / (2 pi i) iz,
//   x''/x' = 2 R^2 iz / ((zeta - R)(zeta + R)),
//   1 / x'(zeta) = (R / c) zeta^2 / ((zeta - R)(zeta + R)),   1 / c = 4 chi / l.
// The loop is velocity_loop (per ISA).
void WakeEvaluator::local_velocities(const FlowParams& flow, const PlateKinematics& kin,
                                     const Input& in, std::size_t t0) {
    const std::size_t n = in.n, nm = in.n_moving;
    const double R = flow.R, R2 = R * R;
    const cplx u_free = flow.u_inf * std::polar(1.0, flow.beta);
    for (std::size_t j = 0; j < t0; ++j) m_lx[j] = u_free.real(), m_lz[j] = u_free.imag();
    const DwBodyTerms body = dw_body_terms(flow, kin);
    const cplx inv_2pi_i = 1.0 / k_2pi_i;
    const cplx routh_f = R2 * inv_2pi_i;         // Gamma / (4 pi i) * 2 R^2
    const cplx R_over_c = R / kin.map(flow).c(); // 1 / x'(zeta) = (R / c) zeta^2 q
    velocity_loop(VelocityLoop{t0,           n,
                               m_zr.data(),  m_zi.data(),
                               m_izr.data(), m_izi.data(),
                               m_imr.data(), m_imi.data(),
                               m_ipr.data(), m_ipi.data(),
                               m_kr.data(),  m_ki.data(),
                               in.gamma,     body.cv,
                               body.A,       body.B2,
                               body.G0,      inv_2pi_i,
                               routh_f,      R_over_c,
                               m_lx.data(),  m_lz.data()});
    if (in.vortex_core > 0.0) core_correction(in, t0);
    if (in.gust != nullptr) {
        const ConformalMap map = kin.map(flow);
        for (std::size_t j = t0; j < n; ++j) {
            const cplx xp =
                j < nm ? cplx(in.x[j], in.z[j]) : map.to_physical(cplx(m_zr[j], m_zi[j]));
            const cplx ug = in.gust->velocity(xp, in.time);
            m_lx[j] += ug.real(), m_lz[j] += ug.imag();
        }
    }
}

// The velocity each vortex moves with (local, the free stream for a flat wake, the plate's for
// a held one) and its zeta rate:
//   point_velocity(zeta) = H_dot - i alpha_dot c (zeta / R + R iz),
//   zeta_dot = (x_dot - point_velocity) / x'(zeta).
void WakeEvaluator::convection_velocities(const FlowParams& flow, const PlateKinematics& kin,
                                          const Input& in) {
    const std::size_t n = in.n, nm = in.n_moving;
    const double R = flow.R;
    const cplx u_free = flow.u_inf * std::polar(1.0, flow.beta);
    const ConformalMap map = kin.map(flow);
    const cplx rot = -k_i * kin.alpha_dot * map.c();
    const cplx R_over_c = R / map.c(); // 1 / x'(zeta) = (R / c) zeta^2 q
    if (in.flat_wake) {
        std::fill_n(m_ux.begin(), nm, u_free.real()), std::fill_n(m_uz.begin(), nm, u_free.imag());
    } else {
        std::copy_n(m_lx.begin(), nm, m_ux.begin()), std::copy_n(m_lz.begin(), nm, m_uz.begin());
    }
    convection_loop(ConvectionLoop{nm, m_zr.data(), m_zi.data(), m_izr.data(), m_izi.data(),
                                   m_imr.data(), m_imi.data(), m_ipr.data(), m_ipi.data(),
                                   m_ux.data(), m_uz.data(), R, kin.H_dot, rot, R_over_c,
                                   m_zdr.data(), m_zdi.data()});
    for (std::size_t j = nm; j < n; ++j) { // the held vortices (a few): with the map's formula
        const cplx pv = map.point_velocity(cplx(m_zr[j], m_zi[j]), kin.H_dot, kin.alpha_dot);
        m_ux[j] = pv.real(), m_uz[j] = pv.imag();
        m_zdr[j] = 0.0, m_zdi[j] = 0.0;
    }
}

// Coefficients of Eq. 23, O(N) given the image sums T_j = sum_k G_k / (z_k - R^2/conj z_j),
// with 1 / conj(zeta +- R) = conj(1 / (zeta +- R)) and, for the image R^2 / conj(zeta),
// 1 / (+-R - R^2 / conj zeta) = +-(conj zeta / R) conj(1 / (zeta -+ R)); the sums in
// coefficient_loop (per ISA, an omp simd reduction).
WakeCoefficients WakeEvaluator::wake_coefficients(const FlowParams& flow,
                                                  const PlateKinematics& kin,
                                                  const Input& in) const {
    const std::size_t n = in.n;
    const double R = flow.R, R2 = R * R;
    const CoefficientSums S = coefficient_loop(
        CoefficientLoop{n, in.gamma, m_zr.data(), m_zi.data(), m_zdr.data(), m_zdi.data(),
                        m_izr.data(), m_izi.data(), m_imr.data(), m_imi.data(), m_ipr.data(),
                        m_ipi.data(), m_tr.data(), m_ti.data(), R});
    auto sum = [&S](int k) { return cplx(S[2 * k - 1], S[2 * k]); }; // k = 1 ... 11
    WakeCoefficients c;
    c.a1 = R * sum(1), c.a2 = R2 * sum(2);
    c.a1_dot = R * sum(3), c.a2_dot = 2.0 * R2 * sum(4);
    c.b_minus = R * sum(5), c.b_plus = R * sum(6);
    c.c_minus = 2.0 * R2 * sum(7), c.c_plus = 2.0 * R2 * sum(8);
    c.d = 2.0 * R2 * sum(9);
    c.Gamma_b = flow.Gamma_b0 - S[0];
    const cplx Rc(R, 0.0);
    c.dw_te = dw_body(flow, kin, Rc) + sum(10) / k_2pi_i;
    c.dw_le = dw_body(flow, kin, -Rc) + sum(11) / k_2pi_i;
    return c;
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
