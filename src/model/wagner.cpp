#include "wakesweep/model/wagner.hpp"

#include "wakesweep/model/bessel.hpp"
#include "wakesweep/model/theodorsen.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

namespace wakesweep::model {

namespace {

constexpr double k_pi = std::numbers::pi;

// Gauss-Kronrod 7/15 nodes and weights on [-1, 1] (QUADPACK qk15; Piessens et al. 1983).
constexpr std::array<double, 8> k_xgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr std::array<double, 8> k_wgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
// Gauss 7-point weights at the Kronrod nodes 1, 3, 5, 7
constexpr std::array<double, 4> k_wg = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Panel {
    double a, b;  // interval
    double value; // Kronrod estimate
    double error; // |Kronrod - Gauss|, a conservative error estimate
};

template <class F>
Panel gauss_kronrod(F& f, double a, double b) {
    const double centre = 0.5 * (a + b);
    const double half = 0.5 * (b - a);
    const double fc = f(centre);
    double kronrod = fc * k_wgk[7];
    double gauss = fc * k_wg[3];
    for (int j = 0; j < 7; ++j) {
        const double dx = half * k_xgk[j];
        const double pair = f(centre - dx) + f(centre + dx);
        kronrod += k_wgk[j] * pair;
        if (j % 2 == 1) gauss += k_wg[j / 2] * pair;
    }
    return {a, b, kronrod * half, std::abs(kronrod - gauss) * half};
}

// Globally adaptive integration over consecutive panels given by `breaks`: bisect the
// panel of largest error until the summed error is below abs_tol (QUADPACK qag strategy).
template <class F>
double integrate(F&& f, const std::vector<double>& breaks, double abs_tol, int max_panels) {
    std::vector<Panel> heap;
    heap.reserve(breaks.size() + 64);
    auto by_error = [](const Panel& x, const Panel& y) { return x.error < y.error; };
    double error = 0.0;
    for (std::size_t j = 0; j + 1 < breaks.size(); ++j) {
        heap.push_back(gauss_kronrod(f, breaks[j], breaks[j + 1]));
        error += heap.back().error;
    }
    std::make_heap(heap.begin(), heap.end(), by_error);
    int panels = static_cast<int>(heap.size());
    while (error > abs_tol && panels < max_panels) {
        std::pop_heap(heap.begin(), heap.end(), by_error);
        const Panel worst = heap.back();
        heap.pop_back();
        const double mid = 0.5 * (worst.a + worst.b);
        const Panel left = gauss_kronrod(f, worst.a, mid);
        const Panel right = gauss_kronrod(f, mid, worst.b);
        error += left.error + right.error - worst.error;
        heap.push_back(left);
        std::push_heap(heap.begin(), heap.end(), by_error);
        heap.push_back(right);
        std::push_heap(heap.begin(), heap.end(), by_error);
        ++panels;
    }
    double sum = 0.0;
    for (const Panel& p : heap) sum += p.value;
    return sum;
}

// w(x) = 1 / (x^2 [(K0 - K1)^2 + pi^2 (I0 + I1)^2]) = -Im C(x e^{i pi}) / (pi x): the jump of
// C(p)/p across the cut at p = -x, divided by 2 pi i (see wagner.hpp). w(0) = 1.
double branch_cut_weight(double x) {
    const BesselK01 k = bessel_k01(std::complex<double>(x, 0.0));
    const BesselI01 i = bessel_i01(std::complex<double>(x, 0.0));
    const double dk = k.k0.real() - k.k1.real();
    const double si = i.i0.real() + i.i1.real();
    return 1.0 / (x * x * (dk * dk + k_pi * k_pi * si * si));
}

// Coefficients d_m of F(k) - 1/2 = sum_{m>=1} d_m k^{-2m}, from C(p) = sum c_n p^{-n}, the
// quotient of the asymptotic series of K1 and K0 + K1 (A&S 9.7.2); F(k) = Re C(ik) keeps the
// even powers, d_m = (-1)^m c_{2m}.
constexpr int k_tail_terms = 8;

std::array<double, k_tail_terms + 1> tail_coefficients() {
    constexpr int n_max = 2 * k_tail_terms;
    std::array<double, n_max + 1> a0{}, a1{}, c{};
    a0[0] = a1[0] = 1.0;
    for (int n = 1; n <= n_max; ++n) {
        const double odd2 = (2.0 * n - 1.0) * (2.0 * n - 1.0);
        a0[n] = a0[n - 1] * (-odd2) / (8.0 * n);
        a1[n] = a1[n - 1] * (4.0 - odd2) / (8.0 * n);
    }
    // c = a1 / (a0 + a1) as power series in 1/p
    for (int n = 0; n <= n_max; ++n) {
        double acc = a1[n];
        for (int j = 1; j <= n; ++j) acc -= (a0[j] + a1[j]) * c[n - j];
        c[n] = acc / 2.0;
    }
    std::array<double, k_tail_terms + 1> d{};
    for (int m = 1; m <= k_tail_terms; ++m) d[m] = (m % 2 == 0 ? 1.0 : -1.0) * c[2 * m];
    return d;
}

// int_K^inf f(k) sin(ks) dk for f(k) = (F(k) - 1/2)/k = sum_m d_m k^{-2m-1}, by repeated
// integration by parts: int_K^inf f e^{iks} dk = -e^{iKs} sum_n (-1)^n f^(n)(K) / (is)^(n+1).
// An asymptotic series in 1/(Ks); K s >= 60 makes its terms fall fast.
double fourier_tail(double big_k, double s) {
    static const std::array<double, k_tail_terms + 1> d = tail_coefficients();
    const std::complex<double> is(0.0, s);
    std::complex<double> sum(0.0, 0.0);
    std::complex<double> inv_is_power = 1.0 / is; // 1/(is)^(n+1)
    double previous = std::numeric_limits<double>::infinity();
    for (int n = 0; n < 60; ++n) {
        // (-1)^n f^(n)(K) = sum_m d_m (2m+1)(2m+2)...(2m+n) K^{-(2m+1+n)}
        double derivative = 0.0;
        for (int m = 1; m <= k_tail_terms; ++m) {
            double rising = 1.0;
            for (int j = 1; j <= n; ++j) rising *= 2.0 * m + j;
            derivative += d[m] * rising * std::pow(big_k, -(2.0 * m + 1.0 + n));
        }
        const std::complex<double> term = derivative * inv_is_power;
        const double size = std::abs(term);
        if (size > previous) break; // the asymptotic series starts to diverge
        sum += term;
        previous = size;
        if (size < 1e-20) break;
        inv_is_power /= is;
    }
    return (-std::exp(std::complex<double>(0.0, big_k * s)) * sum).imag();
}

} // namespace

double wagner_phi(double s) {
    if (s < 0.0) return 0.0;
    // x = y / (s + 2): the integrand e^{-xs} w(x) ~ e^{-(s+2)x}/x at large x becomes ~e^{-y}
    // for every s, so one fixed set of panels serves all s; y = 46 leaves < 1e-20.
    const double scale = 1.0 / (s + 2.0);
    auto integrand = [&](double y) {
        const double x = y * scale;
        return std::exp(-x * s) * branch_cut_weight(x);
    };
    static const std::vector<double> breaks = {0.0, 0.25, 0.5,  1.0,  2.0,
                                               4.0, 8.0,  16.0, 32.0, 46.0};
    return 1.0 - scale * integrate(integrand, breaks, 1e-14, 2000);
}

double wagner_phi_fourier(double s) {
    if (s < 0.0) return 0.0;
    if (s == 0.0) return 0.5;
    const double big_k = std::max(20.0, 60.0 / s);
    auto integrand = [&](double k) { return (theodorsen_c(k).real() - 0.5) * std::sin(k * s) / k; };
    // half-periods of sin(ks) as initial panels, with a finer start where F changes fastest
    std::vector<double> breaks = {0.0};
    const double half_period = k_pi / s;
    for (double k : {0.01, 0.1, 1.0})
        if (k < std::min(half_period, big_k)) breaks.push_back(k);
    for (int j = 1; j * half_period < big_k; ++j) breaks.push_back(j * half_period);
    breaks.push_back(big_k);
    const double body = integrate(integrand, breaks, 1e-14, 50000);
    return 0.5 + (2.0 / k_pi) * (body + fourier_tail(big_k, s));
}

double wagner_phi_jones(double s) {
    if (s < 0.0) return 0.0;
    return 1.0 - 0.165 * std::exp(-0.0455 * s) - 0.335 * std::exp(-0.3 * s);
}

} // namespace wakesweep::model
