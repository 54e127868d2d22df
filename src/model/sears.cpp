#include "wakesweep/model/sears.hpp"

#include "wakesweep/model/conformal_map.hpp"
#include "wakesweep/model/theodorsen.hpp"

#include <cmath>

namespace wakesweep::model {

std::complex<double> sears_s(double k) {
    const double j0 = std::cyl_bessel_j(0.0, k), j1 = std::cyl_bessel_j(1.0, k);
    const std::complex<double> i(0.0, 1.0);
    return (j0 - i * j1) * theodorsen_c(k) + i * j1;
}

namespace {

// int_K^inf sin(k s) / k^{3/2} dk by parts to a remainder O(K^-7/2 / s^3).
double tail_integral(double K, double s) {
    const double a = std::pow(K, -1.5);
    return a * std::cos(K * s) / s - 1.5 * std::pow(K, -2.5) * std::sin(K * s) / (s * s) -
           3.75 * std::pow(K, -3.5) * std::cos(K * s) / (s * s * s);
}

} // namespace

double kussner_psi(double s) {
    if (s <= 0.0) return 0.0;
    auto f = [s](double k) {
        if (k == 0.0) return s; // Re S(0) e^0 = 1, sin(k s)/k -> s
        return std::real(sears_s(k) * std::polar(1.0, -k)) * std::sin(k * s) / k;
    };
    // Simpson on [a, b] with steps of at most h.
    auto simpson = [&f](double a, double b, double h) {
        int n = std::max(2, static_cast<int>(std::ceil((b - a) / h)));
        if (n % 2 != 0) ++n;
        const double d = (b - a) / n;
        double sum = f(a) + f(b);
        for (int j = 1; j < n; ++j) sum += (j % 2 != 0 ? 4.0 : 2.0) * f(a + j * d);
        return sum * d / 3.0;
    };
    const double K = 400.0, per = 2.0 * k_pi / (24.0 * s); // 24 points per period of sin(k s)
    // C(k) has a k log k term at the origin: small steps there.
    const double body = simpson(0.0, 0.05, std::min(2e-5, per)) +
                        simpson(0.05, 2.0, std::min(1e-3, per)) +
                        simpson(2.0, K, std::min(0.05, per));
    const double tail = tail_integral(K, s) / (2.0 * std::sqrt(k_pi));
    return (2.0 / k_pi) * (body + tail);
}

} // namespace wakesweep::model
