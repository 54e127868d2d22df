// Steady values of a history (study/tail_fit.hpp): the inverse-power tail fit, the final
// value, the tail mean and the peak deviation.

#include "wakesweep/study/tail_fit.hpp"

#include "signal_detail.hpp"

#include <algorithm>
#include <cmath>

namespace wakesweep::study {

using detail::idx;
using detail::to_d;

InverseTailFit fit_inverse_tail(const UniformSignal& signal, const InverseTailOptions& options) {
    InverseTailFit out;
    const bool options_ok = options.inverse_powers >= 1 && options.inverse_powers <= 3 &&
                            std::isfinite(options.time_origin);
    detail::FitWindow fw =
        detail::fit_window(signal, options_ok, options.t_start, options.t_end, options.non_finite);
    out.status = fw.status;
    if (fw.status != FitStatus::ok) return out;
    detail::Window& w = fw.window;
    // Only tau > 0.
    while (w.begin < w.end && signal.t0 + signal.dt * to_d(w.begin) - options.time_origin <= 0.0)
        ++w.begin;
    const std::size_t n = w.size();
    const auto p = static_cast<std::size_t>(options.inverse_powers);
    out.samples = n;
    if (n < p + 2) {
        out.status = FitStatus::too_few_samples;
        return out;
    }
    const std::span<const double> y = signal.values.subspan(w.begin, n);
    const auto [lo_it, hi_it] = std::minmax_element(y.begin(), y.end());
    if (*lo_it == *hi_it) {
        out.status = FitStatus::constant_signal;
        out.steady_value = *lo_it;
        out.coefficients.assign(p, 0.0);
        out.residual_rms = 0.0;
        return out;
    }
    Eigen::MatrixXd a(idx(n), idx(p + 1));
    Eigen::VectorXd b(idx(n));
    for (std::size_t i = 0; i < n; ++i) {
        const double tau = signal.t0 + signal.dt * to_d(w.begin + i) - options.time_origin;
        double v = 1.0;
        for (std::size_t k = 0; k <= p; ++k) {
            a(idx(i), idx(k)) = v;
            v /= tau;
        }
        b(idx(i)) = y[i];
    }
    const Eigen::VectorXd coef = detail::solve_least_squares(a, b);
    out.steady_value = coef(0);
    out.coefficients.assign(coef.data() + 1, coef.data() + coef.size());
    out.residual_rms = std::sqrt((a * coef - b).squaredNorm() / to_d(n));
    out.status = FitStatus::ok;
    return out;
}

double final_value(const UniformSignal& signal) {
    return signal.values.empty() ? k_signal_nan : signal.values.back();
}

double tail_mean(const UniformSignal& signal, double window_length) {
    const std::size_t n = signal.values.size();
    if (n == 0 || !(window_length >= 0.0) || !detail::valid_signal(signal)) return k_signal_nan;
    const double t_last = signal.t0 + signal.dt * to_d(n - 1);
    const detail::Window w = detail::select_window(signal, t_last - window_length, t_last);
    if (w.size() == 0) return k_signal_nan;
    double sum = 0.0;
    for (std::size_t i = w.begin; i < w.end; ++i) {
        if (!std::isfinite(signal.values[i])) return k_signal_nan;
        sum += signal.values[i];
    }
    return sum / to_d(w.size());
}

PeakDeviation peak_deviation(const UniformSignal& signal, double y_ref) {
    PeakDeviation out;
    if (signal.values.empty() || std::isnan(y_ref)) return out;
    double best = -1.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < signal.values.size(); ++i) {
        const double d = std::abs(signal.values[i] - y_ref);
        if (std::isnan(d)) return PeakDeviation{};
        if (d > best) {
            best = d;
            at = i;
        }
    }
    out.value = best;
    out.time = signal.t0 + signal.dt * to_d(at);
    return out;
}

} // namespace wakesweep::study
