#include "wakesweep/model/bessel.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace wakesweep::model {

namespace {

using cd = std::complex<double>;

constexpr double k_euler_gamma = 0.57721566490153286061;
constexpr double k_series_eps = 1e-17; // stop when the next term is this small, relative
constexpr double k_cf2_eps = 1e-16;    // CF2 stops when the correction is this small
constexpr int k_cf2_max_iterations = 2000;
constexpr double k_asymptotic_radius = 17.0;  // |z| from which A&S 9.7.2 is exact to 1e-16
constexpr double k_series_radius = 2.0;       // |z| up to which the series is always used
constexpr double k_series_cancellation = 3.5; // series also where |z| + Re z <= this

// The four power series of A&S 9.6.10, 9.6.11 (n = 1) and 9.6.13, summed together:
// i0 = sum t^k/(k!)^2, i1s = sum t^k/(k!(k+1)!) (I1 = z/2 * i1s),
// s0 = sum H_k t^k/(k!)^2, s1 = sum (psi(k+1) + psi(k+2)) t^k/(k!(k+1)!), t = z^2/4,
// H_k = 1 + 1/2 + ... + 1/k and psi(k+1) = H_k - gamma.
struct Series {
    cd i0, i1s, s0, s1;
};

Series power_series(cd z, bool with_k) {
    const cd t = 0.25 * z * z;
    cd a(1.0, 0.0);
    cd b(1.0, 0.0);
    Series r{cd(0.0), cd(0.0), cd(0.0), cd(0.0)};
    double harmonic = 0.0;
    for (int k = 0; k < 500; ++k) {
        r.i0 += a;
        r.i1s += b;
        if (with_k) {
            r.s0 += harmonic * a;
            r.s1 += (2.0 * (harmonic - k_euler_gamma) + 1.0 / (k + 1.0)) * b;
        }
        if (std::abs(a) <= k_series_eps * std::abs(r.i0) &&
            std::abs(b) <= k_series_eps * std::abs(r.i1s))
            break;
        const double kp1 = k + 1.0;
        harmonic += 1.0 / kp1;
        a *= t / (kp1 * kp1);
        b *= t / (kp1 * (kp1 + 1.0));
    }
    return r;
}

BesselK01 k01_series(cd z) {
    const Series s = power_series(z, true);
    const cd log_half_z = std::log(0.5 * z);
    const cd i0 = s.i0;
    const cd i1 = 0.5 * z * s.i1s;
    // A&S 9.6.13: K0 = -(ln(z/2) + gamma) I0 + sum H_k t^k/(k!)^2
    const cd k0 = -(log_half_z + k_euler_gamma) * i0 + s.s0;
    // A&S 9.6.11, n = 1: K1 = 1/z + ln(z/2) I1 - (z/4) sum (psi(k+1)+psi(k+2)) t^k/(k!(k+1)!)
    const cd k1 = 1.0 / z + log_half_z * i1 - 0.25 * z * s.s1;
    return {k0, k1};
}

// Steed's CF2 for K_nu, nu = 0, with Temme's normalisation sum (NR3 bessik, complex z).
// Returns false when it has not converged (it does not in part of the left half plane,
// which the region choice avoids).
bool k01_cf2(cd z, BesselK01& out) {
    cd b = 2.0 * (1.0 + z);
    cd d = 1.0 / b;
    cd h = d;
    cd delh = d;
    cd q1(0.0, 0.0);
    cd q2(1.0, 0.0);
    const double a1 = 0.25; // 1/4 - nu^2
    cd q(a1, 0.0);
    double c = a1;
    double a = -a1;
    cd s = 1.0 + q * delh;
    bool converged = false;
    for (int i = 2; i <= k_cf2_max_iterations; ++i) {
        a -= 2.0 * (i - 1);
        c = -a * c / i;
        const cd qnew = (q1 - b * q2) / a;
        q1 = q2;
        q2 = qnew;
        q += c * qnew;
        b += 2.0;
        d = 1.0 / (b + a * d);
        delh = (b * d - 1.0) * delh;
        h += delh;
        const cd dels = q * delh;
        s += dels;
        if (std::abs(dels) < k_cf2_eps * std::abs(s)) {
            converged = true;
            break;
        }
    }
    if (!converged || !std::isfinite(std::abs(s))) return false;
    h *= a1;
    const cd k0 = std::sqrt(0.5 * std::numbers::pi) / std::sqrt(z) * std::exp(-z) / s;
    // K1 = K0 (nu + z + 1/2 - h)/z with nu = 0 (NR3 Eq. 6.6.52)
    out = {k0, k0 * (z + 0.5 - h) / z};
    return true;
}

// A&S 9.7.2: K_nu(z) ~ sqrt(pi/(2z)) e^{-z} sum_k a_k(nu) / z^k,
// a_k = a_{k-1} (4 nu^2 - (2k-1)^2) / (8k).
BesselK01 k01_asymptotic(cd z) {
    const cd u = 1.0 / (8.0 * z);
    cd t0(1.0, 0.0);
    cd t1(1.0, 0.0);
    cd sum0 = t0;
    cd sum1 = t1;
    bool done0 = false;
    bool done1 = false;
    for (int k = 1; k < 200 && !(done0 && done1); ++k) {
        const double odd2 = (2.0 * k - 1.0) * (2.0 * k - 1.0);
        if (!done0) {
            const cd next = t0 * (-odd2 / k) * u;
            if (std::abs(next) >= std::abs(t0)) { // divergent from here on: stop at the least term
                done0 = true;
            } else {
                t0 = next;
                sum0 += t0;
                done0 = std::abs(t0) < 1e-17 * std::abs(sum0);
            }
        }
        if (!done1) {
            const cd next = t1 * ((4.0 - odd2) / k) * u;
            if (std::abs(next) >= std::abs(t1)) {
                done1 = true;
            } else {
                t1 = next;
                sum1 += t1;
                done1 = std::abs(t1) < 1e-17 * std::abs(sum1);
            }
        }
    }
    const cd prefactor = std::sqrt(0.5 * std::numbers::pi) / std::sqrt(z) * std::exp(-z);
    return {prefactor * sum0, prefactor * sum1};
}

} // namespace

BesselK01 bessel_k01(std::complex<double> z) {
    const double r = std::abs(z);
    if (r == 0.0) {
        const double inf = std::numeric_limits<double>::infinity();
        return {cd(inf, 0.0), cd(inf, 0.0)};
    }
    if (r >= k_asymptotic_radius) return k01_asymptotic(z);
    if (r <= k_series_radius || r + z.real() <= k_series_cancellation) return k01_series(z);
    BesselK01 out;
    if (k01_cf2(z, out)) return out;
    return k01_series(z); // not reached on the documented domain; the series is the safe fallback
}

std::complex<double> bessel_k0(std::complex<double> z) {
    return bessel_k01(z).k0;
}

std::complex<double> bessel_k1(std::complex<double> z) {
    return bessel_k01(z).k1;
}

BesselI01 bessel_i01(std::complex<double> z) {
    const Series s = power_series(z, false);
    return {s.i0, 0.5 * z * s.i1s};
}

} // namespace wakesweep::model
