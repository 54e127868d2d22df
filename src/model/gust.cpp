#include "wakesweep/model/gust.hpp"

#include "wakesweep/model/aerodynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wakesweep::model {

namespace {

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guess).
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
    x.assign(n, 0.0), w.assign(n, 0.0);
    for (int i = 0; i < n; ++i) {
        double z = std::cos(k_pi * (i + 0.75) / (n + 0.5)), dp = 0.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = z;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1, p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16) break;
        }
        x[i] = z, w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

struct Geometry {
    double ca, sa, xi_mid, xi_t0; // cos, sin(alpha + beta); xi at the midchord; d xi/dt at s = 0
};

Geometry geometry(const GustField& g, const FlowParams& f, const PlateKinematics& k, double t) {
    Geometry o;
    o.ca = std::cos(k.alpha + f.beta), o.sa = std::sin(k.alpha + f.beta);
    o.xi_mid = g.xi(k.H, t);
    o.xi_t0 = f.u_inf - std::real(k.H_dot * std::polar(1.0, -f.beta));
    return o;
}

} // namespace

GustField::GustField(const GustSpec& spec, double u_inf, double beta, cplx H0)
    : m_spec(spec), m_u(u_inf), m_beta(beta), m_H0(H0) {}

double GustField::xi(cplx x, double t) const {
    return m_u * t - m_spec.front - std::real((x - m_H0) * std::polar(1.0, -m_beta));
}

double GustField::profile(double xi) const {
    const double w0 = m_spec.amplitude, L = m_spec.length;
    switch (m_spec.type) {
    case GustType::none:
        return 0.0;
    case GustType::sharp_edged:
        return xi >= 0.0 ? w0 : 0.0;
    case GustType::one_minus_cosine:
        return xi >= 0.0 && xi <= L ? 0.5 * w0 * (1.0 - std::cos(2.0 * k_pi * xi / L)) : 0.0;
    case GustType::harmonic:
        return xi >= 0.0 ? w0 * std::sin(2.0 * k_pi * xi / L) : 0.0;
    }
    return 0.0;
}

double GustField::slope(double xi) const {
    const double w0 = m_spec.amplitude, L = m_spec.length;
    switch (m_spec.type) {
    case GustType::none:
    case GustType::sharp_edged:
        return 0.0;
    case GustType::one_minus_cosine:
        return xi > 0.0 && xi < L ? w0 * (k_pi / L) * std::sin(2.0 * k_pi * xi / L) : 0.0;
    case GustType::harmonic:
        return xi > 0.0 ? w0 * (2.0 * k_pi / L) * std::cos(2.0 * k_pi * xi / L) : 0.0;
    }
    return 0.0;
}

double GustField::below(double xi) const {
    return profile(std::nextafter(xi, -std::numeric_limits<double>::infinity()));
}
double GustField::above(double xi) const {
    return profile(std::nextafter(xi, std::numeric_limits<double>::infinity()));
}

int GustField::breakpoints(double* out) const {
    switch (m_spec.type) {
    case GustType::none:
        return 0;
    case GustType::one_minus_cosine:
        out[0] = 0.0, out[1] = m_spec.length;
        return 2;
    default:
        out[0] = 0.0;
        return 1;
    }
}

cplx GustField::velocity(cplx x, double t) const {
    return cplx(0.0, profile(xi(x, t))) * std::polar(1.0, m_beta);
}

namespace {

// Interior breakpoints theta_b in (0, pi) with their rates and the jump of w there
// (below - above, theta increasing with xi for cos(alpha + beta) > 0).
struct Break {
    double theta, theta_dot, jump;
};
int plate_breaks(const GustField& g, const FlowParams& f, const PlateKinematics& k, double t,
                 Break* out) {
    const Geometry geo = geometry(g, f, k, t);
    double xb[2];
    const int nb = g.breakpoints(xb);
    int n = 0;
    for (int i = 0; i < nb; ++i) {
        const double s_b = (geo.xi_mid - xb[i]) / geo.ca; // xi(s) = xi_mid - s cos(alpha+beta)
        const double c = 2.0 * s_b / f.chord;
        if (!(std::abs(c) < 1.0)) continue;
        const double th = std::acos(c);
        const double s_dot = (geo.xi_t0 + s_b * geo.sa * k.alpha_dot) / geo.ca;
        out[n++] = {th, -(2.0 / f.chord) * s_dot / std::sin(th), g.below(xb[i]) - g.above(xb[i])};
    }
    return n;
}

} // namespace

PlateQuadrature plate_quadrature(const GustField& g, const FlowParams& f, const PlateKinematics& k,
                                 double t, int panels, int order) {
    static thread_local std::vector<double> gx, gw;
    if (static_cast<int>(gx.size()) != order) gauss_legendre(order, gx, gw);
    Break br[2];
    const int nb = plate_breaks(g, f, k, t, br);
    std::vector<double> edges{0.0, k_pi};
    for (int i = 0; i < nb; ++i) edges.push_back(br[i].theta);
    std::sort(edges.begin(), edges.end());
    PlateQuadrature q;
    const double h_max = k_pi / panels;
    for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
        const double a = edges[e], b = edges[e + 1];
        if (b <= a) continue;
        const int np = std::max(1, static_cast<int>(std::ceil((b - a) / h_max - 1e-12)));
        const double h = (b - a) / np;
        for (int p = 0; p < np; ++p)
            for (int i = 0; i < order; ++i) {
                q.theta.push_back(a + h * (p + 0.5 * (gx[i] + 1.0)));
                q.weight.push_back(0.5 * h * gw[i]);
            }
    }
    return q;
}

GustPlateTerms gust_plate_terms(const GustField& g, const FlowParams& f, const PlateKinematics& k,
                                double t) {
    GustPlateTerms o;
    if (!g.active()) return o;
    o.active = true;
    const double l = f.chord;
    const Geometry geo = geometry(g, f, k, t);
    o.wash_mid = g.profile(geo.xi_mid);
    const PlateQuadrature q = plate_quadrature(g, f, k, t);
    double p1r = 0, p2r = 0;
    for (std::size_t i = 0; i < q.theta.size(); ++i) {
        const double th = q.theta[i], wq = q.weight[i];
        const double s = 0.5 * l * std::cos(th), xi = geo.xi_mid - s * geo.ca;
        const double w = g.profile(xi);
        const double vg = w * geo.ca;
        // d v_g / dt at a plate point: the field passing it and the plate's rotation.
        const double xi_t = geo.xi_t0 + s * geo.sa * k.alpha_dot;
        const double vg_t = g.slope(xi) * xi_t * geo.ca - w * geo.sa * k.alpha_dot;
        const double st = std::sin(th), ct = std::cos(th);
        o.kutta += wq * vg * (1.0 + ct);
        o.kutta_le += wq * vg * (1.0 - ct);
        o.kutta_rate += wq * vg_t * (1.0 + ct);
        for (int kk = 1; kk <= k_gust_terms; ++kk) o.kp[kk] += wq * vg * st * std::sin(kk * th);
        p1r += wq * vg_t * st * st;
        p2r += wq * vg_t * st * std::sin(2.0 * th);
    }
    // Leibniz: the breakpoints move along the plate (a jump of w carries a boundary term).
    Break br[2];
    const int nb = plate_breaks(g, f, k, t, br);
    for (int i = 0; i < nb; ++i) {
        const double th = br[i].theta, d = br[i].jump * geo.ca * br[i].theta_dot;
        o.kutta_rate += d * (1.0 + std::cos(th));
        p1r += d * std::sin(th) * std::sin(th);
        p2r += d * std::sin(th) * std::sin(2.0 * th);
    }
    o.kutta *= l, o.kutta_le *= l, o.kutta_rate *= l;
    for (int kk = 1; kk <= k_gust_terms; ++kk) o.kp[kk] *= l / k_pi;
    o.p1_dot = (l / k_pi) * p1r;
    o.p2_dot = 0.5 * (l / k_pi) * p2r;
    return o;
}

GustLoads gust_load_increments(const GustField& g, const FlowParams& f, const PlateKinematics& k,
                               double t, const GustPlateTerms& terms,
                               const std::function<cplx(cplx)>& dw0) {
    GustLoads o;
    if (!terms.active) return o;
    const double l = f.chord, R = f.R;
    const Geometry geo = geometry(g, f, k, t);
    const double Vt = k.V_tau();
    const PlateQuadrature q = plate_quadrature(g, f, k, t);
    double I = 0, Im = 0;
    for (std::size_t i = 0; i < q.theta.size(); ++i) {
        const double th = q.theta[i], wq = q.weight[i];
        const double ct = std::cos(th), st = std::sin(th);
        const double s = 0.5 * l * ct;
        const double ugs = -g.profile(geo.xi_mid - s * geo.ca) * geo.sa;
        const cplx zu = std::polar(R, th), zl = std::conj(zu);
        const double a = std::imag(zu * dw0(zu)), b = std::imag(zl * dw0(zl));
        const double u_mean = (a - b) / (l * st); // mean tangential velocity along conj(chi)
        const double D0 = -(a + b);               // d(Delta phi_0)/d theta
        double S = 0;
        for (int kk = 1; kk <= k_gust_terms; ++kk) S += terms.kp[kk] * std::cos(kk * th);
        const double X = u_mean + Vt + ugs;
        const double integrand = 2.0 * X * S + ugs * D0;
        I += wq * integrand;
        Im += wq * s * integrand;
    }
    o.Fn = f.rho * ((k_pi * l / 2.0) * terms.p1_dot - I);
    o.M = f.rho * ((k_pi * l * l / 8.0) * terms.p2_dot - Im);
    return o;
}

} // namespace wakesweep::model
