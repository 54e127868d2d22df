#pragma once
// An independent test oracle for limit cycles: the typical section (plunge and pitch, elastic
// axis and centre of mass at the midchord, wakesweep's section) in linear unsteady
// aerodynamics, integrated in time by classical RK4. Nothing here uses wakesweep's model code.
//
// Aerodynamics (Theodorsen/Wagner, Bisplinghoff, Ashley & Halfman 1955; Hodges & Pierce 2011,
// ch. 5), plunge h = -Hz (down), pitch alpha nose up, semichord b, axis a = 0:
//   L = pi rho b^2 (h'' + U alpha') + 2 pi rho U b Q,
//   M = pi rho b^2 (-(U b / 2) alpha' - (b^2 / 8) alpha'') + pi rho U b^2 Q,
//   Q = the Wagner-weighted three-quarter-chord downwash w = h' + U alpha + (b/2) alpha'.
// The Wagner function as a sum of exponentials phi(s) = 1 - sum A_i exp(-b_i s), s = U t / b,
// gives Q = (1 - sum A_i) w + sum A_i b_i y_i with dy_i/dt = (U / b)(w - b_i y_i), y_i(0) = 0
// (the sudden start of a wake at t = 0, as in the free-wake run). The A_i are fitted at
// construction to the exact Theodorsen function (Hankel functions from <cmath>'s
// cyl_bessel_j / cyl_neumann) on 12 fixed poles b_i = geomspace(5e-4, 5): C_fit(k) =
// 1 - sum A_i ik / (ik + b_i), least squares on k = geomspace(1e-3, 20, 400) with
// sum A_i = 1/2 (phi(0) = 1/2) held; max |C_fit - C| over those k is about 1e-4 (checked
// in the tests: fit_error()).
// Structure: m h'' + c_h h' + k_h g(h) = -L, I alpha'' + c_a alpha' + k_alpha f(alpha) = M with
// the same spring laws as wakesweep's (written out again here), about alpha_e = 0, Hz_e = 0.

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <complex>
#include <vector>

namespace lco_oracle {

constexpr double k_pi = 3.14159265358979323846;
constexpr int k_poles = 12;

struct Section {
    double chord = 1.0, sigma = 0.1, mu = 0.05, f_z_hz = 2.5, f_alpha_hz = 5.0, rho = 1.225;
    double zeta_z = 0.0, zeta_alpha = 0.0;
    double cubic = 0.0, quintic = 0.0, freeplay = 0.0; // pitch spring [1/rad^2], [1/rad^4], [rad]
    double z_cubic = 0.0;                              // plunge spring [-]
};

inline std::complex<double> theodorsen(double k) {
    const std::complex<double> h0(std::cyl_bessel_j(0.0, k), -std::cyl_neumann(0.0, k));
    const std::complex<double> h1(std::cyl_bessel_j(1.0, k), -std::cyl_neumann(1.0, k));
    return h1 / (h1 + std::complex<double>(0.0, 1.0) * h0);
}

struct WagnerFit {
    std::array<double, k_poles> A{}, b{};
    double max_error = 0.0; // max |C_fit - C| on the fitting grid
    WagnerFit() {
        constexpr int nk = 400;
        for (int i = 0; i < k_poles; ++i) b[i] = 5e-4 * std::pow(5.0 / 5e-4, i / (k_poles - 1.0));
        Eigen::MatrixXd M(2 * nk + 1, k_poles);
        Eigen::VectorXd y(2 * nk + 1);
        std::vector<double> ks(nk);
        for (int j = 0; j < nk; ++j) {
            const double k = 1e-3 * std::pow(20.0 / 1e-3, j / (nk - 1.0));
            ks[j] = k;
            const std::complex<double> c = theodorsen(k);
            for (int i = 0; i < k_poles; ++i) {
                const std::complex<double> ik(0.0, k);
                const std::complex<double> t = -ik / (ik + b[i]);
                M(2 * j, i) = t.real(), M(2 * j + 1, i) = t.imag();
            }
            y(2 * j) = c.real() - 1.0, y(2 * j + 1) = c.imag();
        }
        constexpr double w = 1e3; // sum A_i = 1/2, held by a heavy row
        for (int i = 0; i < k_poles; ++i) M(2 * nk, i) = w;
        y(2 * nk) = 0.5 * w;
        const Eigen::VectorXd x = M.colPivHouseholderQr().solve(y);
        for (int i = 0; i < k_poles; ++i) A[i] = x(i);
        for (double k : ks) max_error = std::max(max_error, std::abs(c_fit(k) - theodorsen(k)));
    }
    std::complex<double> c_fit(double k) const {
        std::complex<double> c(1.0, 0.0);
        for (int i = 0; i < k_poles; ++i)
            c -= A[i] * std::complex<double>(0.0, k) / (std::complex<double>(0.0, k) + b[i]);
        return c;
    }
};

inline const WagnerFit& wagner_fit() {
    static const WagnerFit fit;
    return fit;
}

// State: Hz, alpha, Hz', alpha', y_1..y_12.
constexpr int k_states = 4 + k_poles;
using State = std::array<double, k_states>;

class Oracle {
  public:
    Oracle(const Section& s, double u) : m_s(s), m_u(u), m_fit(wagner_fit()) {
        m_b = 0.5 * s.chord;
        const double l = s.chord;
        m_m = k_pi / 4.0 * l * l * s.rho / s.sigma;
        m_I = k_pi / 128.0 * l * l * l * l * s.rho / s.mu;
        m_wz = 2.0 * k_pi * s.f_z_hz, m_wa = 2.0 * k_pi * s.f_alpha_hz;
    }

    double pitch_spring(double a) const { // f(alpha)
        double lin = a;
        if (m_s.freeplay > 0.0)
            lin =
                a > m_s.freeplay ? a - m_s.freeplay : (a < -m_s.freeplay ? a + m_s.freeplay : 0.0);
        return lin + m_s.cubic * a * a * a + m_s.quintic * a * a * a * a * a;
    }

    State derivative(const State& x) const {
        const double rho = m_s.rho, b = m_b, U = m_u;
        const double h = -x[0], hd = -x[2], a = x[1], ad = x[3];
        const double w = hd + U * a + 0.5 * b * ad;
        double suma = 0.0, q = 0.0;
        for (int i = 0; i < k_poles; ++i) {
            suma += m_fit.A[i];
            q += m_fit.A[i] * m_fit.b[i] * x[4 + i];
        }
        q += (1.0 - suma) * w;
        const double ma = k_pi * rho * b * b;
        const double gh = h + m_s.z_cubic * h * h * h / (m_s.chord * m_s.chord); // g odd: g(-Hz)
        const double hdd = (-2.0 * m_s.zeta_z * m_m * m_wz * hd - m_m * m_wz * m_wz * gh -
                            ma * U * ad - 2.0 * k_pi * rho * U * b * q) /
                           (m_m + ma);
        const double add =
            (-2.0 * m_s.zeta_alpha * m_I * m_wa * ad - m_I * m_wa * m_wa * pitch_spring(a) -
             ma * U * b * 0.5 * ad + k_pi * rho * U * b * b * q) /
            (m_I + ma * b * b / 8.0);
        State d{};
        d[0] = x[2], d[1] = x[3], d[2] = -hdd, d[3] = add;
        for (int i = 0; i < k_poles; ++i) d[4 + i] = (U / b) * (w - m_fit.b[i] * x[4 + i]);
        return d;
    }

    void step(State& x, double dt) const {
        const State k1 = derivative(x);
        const State k2 = derivative(axpy(x, 0.5 * dt, k1));
        const State k3 = derivative(axpy(x, 0.5 * dt, k2));
        const State k4 = derivative(axpy(x, dt, k3));
        for (int i = 0; i < k_states; ++i)
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }

    // Largest real part of the linearised system's eigenvalues about rest (springs' linear
    // parts only): the oracle's own flutter test [1/s].
    double max_growth_rate() const {
        Eigen::MatrixXd J(k_states, k_states);
        const State zero{};
        const State f0 = derivative(zero);
        for (int j = 0; j < k_states; ++j) {
            State e{};
            e[j] = 1e-7;
            const State f = derivative(e);
            for (int i = 0; i < k_states; ++i) J(i, j) = (f[i] - f0[i]) / 1e-7;
        }
        const Eigen::VectorXcd ev = J.eigenvalues();
        double best = -1e300;
        for (int i = 0; i < ev.size(); ++i) best = std::max(best, ev(i).real());
        return best;
    }

  private:
    static State axpy(const State& x, double h, const State& d) {
        State o;
        for (int i = 0; i < k_states; ++i) o[i] = x[i] + h * d[i];
        return o;
    }
    Section m_s;
    double m_u, m_b, m_m, m_I, m_wz, m_wa;
    const WagnerFit& m_fit;
};

// A settled cycle measured from a record of alpha: amplitude = half peak-to-peak over the last
// `cycles` periods, frequency from the mean period between the first and last upward crossings
// of the mean (linear interpolation) in that window, mean of alpha.
struct Cycle {
    double amplitude = 0.0, frequency_hz = 0.0, mean = 0.0;
    bool ok = false;
};

inline Cycle measure_cycle(const std::vector<double>& t, const std::vector<double>& a,
                           double t_from) {
    Cycle c;
    std::size_t i0 = 0;
    while (i0 < t.size() && t[i0] < t_from) ++i0;
    if (t.size() - i0 < 10) return c;
    double lo = 1e300, hi = -1e300, sum = 0.0;
    for (std::size_t i = i0; i < a.size(); ++i)
        lo = std::min(lo, a[i]), hi = std::max(hi, a[i]), sum += a[i];
    const double mid = 0.5 * (lo + hi);
    std::vector<double> up;
    for (std::size_t i = i0 + 1; i < a.size(); ++i)
        if (a[i - 1] < mid && a[i] >= mid)
            up.push_back(t[i - 1] + (mid - a[i - 1]) / (a[i] - a[i - 1]) * (t[i] - t[i - 1]));
    if (up.size() < 3) return c;
    // amplitude and mean over whole periods only
    std::size_t j0 = i0, j1 = a.size();
    while (j0 < t.size() && t[j0] < up.front()) ++j0;
    while (j1 > j0 && t[j1 - 1] > up.back()) --j1;
    lo = 1e300, hi = -1e300, sum = 0.0;
    for (std::size_t i = j0; i < j1; ++i)
        lo = std::min(lo, a[i]), hi = std::max(hi, a[i]), sum += a[i];
    c.amplitude = 0.5 * (hi - lo);
    c.mean = sum / static_cast<double>(j1 - j0);
    c.frequency_hz = static_cast<double>(up.size() - 1) / (up.back() - up.front());
    c.ok = true;
    return c;
}

// Integrates from (Hz, alpha, Hz', alpha') with a wake at rest for t_end, recording alpha and Hz.
struct Record {
    std::vector<double> t, alpha, Hz;
    State final{};
};

inline Record integrate(const Oracle& o, const std::array<double, 4>& q0, double t_end, double dt) {
    Record r;
    State x{};
    for (int i = 0; i < 4; ++i) x[i] = q0[i];
    const long n = std::lround(t_end / dt);
    r.t.reserve(n + 1), r.alpha.reserve(n + 1), r.Hz.reserve(n + 1);
    for (long k = 0; k <= n; ++k) {
        r.t.push_back(static_cast<double>(k) * dt), r.alpha.push_back(x[1]), r.Hz.push_back(x[0]);
        if (k < n) o.step(x, dt);
    }
    r.final = x;
    return r;
}

} // namespace lco_oracle
