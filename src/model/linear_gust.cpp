#include "wakesweep/model/linear_gust.hpp"

#include "wakesweep/model/conformal_map.hpp"
#include "wakesweep/model/gust.hpp"
#include "wakesweep/model/sears.hpp"
#include "wakesweep/model/wagner.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <utility>
#include <vector>

namespace wakesweep::model {

std::vector<double> kussner_table(double ds, int n) {
    std::vector<double> out(static_cast<std::size_t>(n), 0.0);
    if (n <= 1) return out;
    const double s_max = ds * (n - 1);
    const double per = 2.0 * k_pi / (24.0 * std::max(s_max, 1.0));
    // Simpson nodes and weights of sears.hpp's integral, shared by every s.
    std::vector<double> k, w;
    auto add = [&](double a, double b, double h) {
        int m = std::max(2, static_cast<int>(std::ceil((b - a) / h)));
        if (m % 2 != 0) ++m;
        const double d = (b - a) / m;
        for (int j = 0; j <= m; ++j) {
            const double wj = (j == 0 || j == m ? 1.0 : (j % 2 != 0 ? 4.0 : 2.0)) * d / 3.0;
            k.push_back(a + j * d), w.push_back(wj);
        }
    };
    const double K = 400.0;
    add(0.0, 0.05, std::min(2e-5, per));
    add(0.05, 2.0, std::min(1e-3, per));
    add(2.0, K, std::min(0.05, per));
    std::vector<double> g(k.size());
    double w0 = 0; // weight of the k = 0 node(s): integrand there is s
    for (std::size_t j = 0; j < k.size(); ++j) {
        if (k[j] == 0.0) {
            w0 += w[j], g[j] = 0.0;
            continue;
        }
        g[j] = w[j] * std::real(sears_s(k[j]) * std::polar(1.0, -k[j])) / k[j];
    }
    for (int i = 1; i < n; ++i) {
        const double s = ds * i;
        double sum = w0 * s;
        for (std::size_t j = 0; j < k.size(); ++j) sum += g[j] * std::sin(k[j] * s);
        const double tail = (std::pow(K, -1.5) * std::cos(K * s) / s -
                             1.5 * std::pow(K, -2.5) * std::sin(K * s) / (s * s)) /
                            (2.0 * std::sqrt(k_pi));
        out[static_cast<std::size_t>(i)] = (2.0 / k_pi) * (sum + tail);
    }
    return out;
}

namespace {

// The indicial functions at every half step (ds/2 = hs) up to nt half steps: Kussner's psi
// and Wagner's phi, exact at every half step up to s = 2 (the square-root start), beyond on a
// grid of 0.1 interpolated linearly (|psi''|, |phi''| < 0.05 there: error < 1e-4).
struct IndicialTables {
    std::vector<double> psi, phi;
};

IndicialTables indicial_tables(double hs, int nt) {
    const int n_fine = std::min(nt, static_cast<int>(std::ceil(2.0 / hs)) + 2);
    std::vector<double> psi = kussner_table(hs, n_fine), phi(static_cast<std::size_t>(nt));
    psi.resize(static_cast<std::size_t>(nt));
    const double s_max = hs * (nt - 1), dc = 0.1;
    const int n_coarse = static_cast<int>(std::ceil(s_max / dc)) + 2;
    const std::vector<double> psi_c =
        nt > n_fine ? kussner_table(dc, n_coarse) : std::vector<double>{};
    std::vector<double> phi_c(psi_c.size());
    for (std::size_t i = 0; i < phi_c.size(); ++i)
        phi_c[i] = wagner_phi(dc * static_cast<double>(i));
    for (int i = 0; i < nt; ++i) {
        const double si = hs * i;
        if (i < n_fine) {
            phi[static_cast<std::size_t>(i)] = wagner_phi(si);
            continue;
        }
        const auto j = static_cast<std::size_t>(si / dc);
        const double f = si / dc - static_cast<double>(j);
        psi[static_cast<std::size_t>(i)] = (1.0 - f) * psi_c[j] + f * psi_c[j + 1];
        phi[static_cast<std::size_t>(i)] = (1.0 - f) * phi_c[j] + f * phi_c[j + 1];
    }
    return {std::move(psi), std::move(phi)};
}

// Plunge and pitch about the equilibrium (Z = Hz - Hz_e, a = alpha - alpha_e) and their rates.
struct Y {
    double Z, Zd, a, ad;
};

// The section's linear equations with Wagner's circulatory lift and Kussner's gust lift as
// Duhamel sums over the step increments of the downwash w and the gust at the leading edge.
class GustMarch {
  public:
    GustMarch(const CaseSpec& spec, IndicialTables tables)
        : m_tables(std::move(tables)),
          m_gust(spec.gust, spec.flow.u_inf, spec.flow.beta_deg * (k_pi / 180.0),
                 cplx(spec.motion.initial.Hx, spec.motion.initial.Hz)),
          // Leading edge of the undeflected plate (small motion: the gust seen at its rest place).
          m_le(spec.motion.initial.Hx - 0.5 * spec.section.chord, spec.motion.initial.Hz) {
        const double l = spec.section.chord;
        m_b = 0.5 * l, m_rho = spec.flow.rho, m_u = spec.flow.u_inf;
        m_m = (k_pi / 4.0) * l * l * m_rho / spec.section.sigma;
        m_J = (k_pi / 128.0) * l * l * l * l * m_rho / spec.section.mu;
        m_wz = 2.0 * k_pi * spec.section.f_z_hz, m_wa = 2.0 * k_pi * spec.section.f_alpha_hz;
        m_cz = 2.0 * spec.section.damping.z * m_m * m_wz;
        m_ca = 2.0 * spec.section.damping.alpha * m_J * m_wa;
        m_fz = spec.motion.free.z, m_fa = spec.motion.free.alpha;
    }

    double w_of(const Y& q) const { return -q.Zd + m_u * q.a + 0.5 * m_b * q.ad; }
    double gust_at(double t) const { return m_gust.profile(m_gust.xi(m_le, t)); }

    // The step starting from w = 0, g = 0 before t = 0 (a start from a nonzero state).
    void start(const Y& y) {
        m_w_prev = w_of(y), m_g_prev = gust_at(0.0);
        m_dw.push_back(m_w_prev), m_dg.push_back(m_g_prev);
    }

    // Commits the step's increments of w and g (the state at the end of the step).
    void commit(const Y& y, double t1) {
        const double w_new = w_of(y), g_new = gust_at(t1);
        m_dw.push_back(w_new - m_w_prev), m_dg.push_back(g_new - m_g_prev);
        m_w_prev = w_new, m_g_prev = g_new;
    }

    // Accelerations with the added mass on the left: (m + pi rho b^2) Z'' = ..., (J + pi rho
    // b^4 / 8) alpha'' = ...; `lift` the total lift at step n1, time t, state q.
    Y rates(int n1, double t, const Y& q, double& lift) const {
        const double b = m_b, rho = m_rho, u = m_u, m = m_m, J = m_J;
        const double g = gust_at(t);
        const auto [Lc, Lg] = lift_cg(n1, w_of(q), g);
        const double mz = m + k_pi * rho * b * b, ja = J + k_pi * rho * b * b * b * b / 8.0;
        const double Zdd =
            m_fz ? (k_pi * rho * b * b * u * q.ad + Lc + Lg - m * m_wz * m_wz * q.Z - m_cz * q.Zd) /
                       mz
                 : 0.0;
        const double add = m_fa ? (-k_pi * rho * b * b * (0.5 * u * b * q.ad) +
                                   0.5 * b * (Lc + Lg) - J * m_wa * m_wa * q.a - m_ca * q.ad) /
                                      ja
                                : 0.0;
        lift = k_pi * rho * b * b * (-Zdd + u * q.ad) + Lc + Lg;
        return Y{q.Zd, Zdd, q.ad, add};
    }

  private:
    // Circulatory and gust lift at step n + 1 given the history up to n and the new w, g.
    std::pair<double, double> lift_cg(int n1, double w_new, double g_new) const {
        const std::vector<double>& phi = m_tables.phi;
        const std::vector<double>& psi = m_tables.psi;
        double Lc = 0, Lg = 0;
        // Increment j happened at t = 0 (j = 0) or mid-step j - 1/2: the indicial argument is
        // 2 n1 - (2j - 1) half steps after it.
        for (std::size_t jj = 0; jj < m_dw.size(); ++jj) {
            const int j = static_cast<int>(jj);
            const int idx = 2 * n1 - (j == 0 ? 0 : 2 * j - 1);
            Lc += phi[static_cast<std::size_t>(idx)] * m_dw[static_cast<std::size_t>(j)];
            Lg += psi[static_cast<std::size_t>(idx)] * m_dg[static_cast<std::size_t>(j)];
        }
        Lc += phi[1] * (w_new - m_w_prev), Lg += psi[1] * (g_new - m_g_prev);
        return std::pair<double, double>{2.0 * k_pi * m_rho * m_u * m_b * Lc,
                                         2.0 * k_pi * m_rho * m_u * m_b * Lg};
    }

    IndicialTables m_tables;
    GustField m_gust;
    cplx m_le;
    double m_b = 0, m_rho = 0, m_u = 0, m_m = 0, m_J = 0, m_wz = 0, m_wa = 0, m_cz = 0, m_ca = 0;
    bool m_fz = true, m_fa = true;
    std::vector<double> m_dw, m_dg; // increments of w and of the gust at the leading edge
    double m_w_prev = 0, m_g_prev = 0;
};

} // namespace

LinearGustResponse linear_gust_response(const CaseSpec& spec) {
    LinearGustResponse r;
    const double b = 0.5 * spec.section.chord, u = spec.flow.u_inf;
    const double dt = spec.solver.dt;
    const auto steps = static_cast<int>(std::llround(spec.solver.t_end / dt));
    const double deg = k_pi / 180.0;
    const auto& ini = spec.motion.initial;
    const double Hz_e = spec.section.equilibrium.Hz.value_or(ini.Hz);
    const double a_e = spec.section.equilibrium.alpha_deg.value_or(ini.alpha_deg) * deg;
    const bool fz = spec.motion.free.z, fa = spec.motion.free.alpha;
    // Indicial functions at half steps: ds/2 = u dt / (2b).
    const double hs = 0.5 * u * dt / b;
    const int nt = 2 * steps + 4;
    GustMarch march(spec, indicial_tables(hs, nt));

    Y y{ini.Hz - Hz_e, fz ? ini.Hz_dot : 0.0, ini.alpha_deg * deg - a_e,
        fa ? ini.alpha_dot_deg * deg : 0.0};
    march.start(y);
    auto record = [&](double t, const Y& q, double lift) {
        r.time.push_back(t), r.Hz.push_back(q.Z + Hz_e), r.alpha.push_back(q.a + a_e);
        r.lift.push_back(lift);
        if (std::abs(lift) > r.peak_lift) r.peak_lift = std::abs(lift), r.peak_lift_time = t;
        if (std::abs(q.Z) > r.peak_Hz) r.peak_Hz = std::abs(q.Z), r.peak_Hz_time = t;
        if (std::abs(q.a) > r.peak_alpha) r.peak_alpha = std::abs(q.a), r.peak_alpha_time = t;
    };
    // Heun's method (predictor-corrector), the increments committed once per step.
    double lift0 = 0;
    Y d0 = march.rates(0, 0.0, y, lift0);
    record(0.0, y, lift0);
    for (int n = 0; n < steps; ++n) {
        const double t = n * dt, t1 = t + dt;
        const Y p{y.Z + dt * d0.Z, y.Zd + dt * d0.Zd, y.a + dt * d0.a, y.ad + dt * d0.ad};
        double lift1 = 0;
        const Y d1 = march.rates(n + 1, t1, p, lift1);
        y = Y{y.Z + 0.5 * dt * (d0.Z + d1.Z), y.Zd + 0.5 * dt * (d0.Zd + d1.Zd),
              y.a + 0.5 * dt * (d0.a + d1.a), y.ad + 0.5 * dt * (d0.ad + d1.ad)};
        // Commit the step's increments, then the rates at the new state.
        march.commit(y, t1);
        d0 = march.rates(n + 1, t1, y, lift1);
        record(t1, y, lift1);
    }
    return r;
}

} // namespace wakesweep::model
