// Uniform signals: statuses, the analysis window and its preamble, the least squares that the
// fits share, resampling (study/signal.hpp).

#include "wakesweep/study/signal.hpp"

#include "signal_detail.hpp"

#include <algorithm>
#include <cmath>

namespace wakesweep::study {

namespace detail {

bool valid_signal(const UniformSignal& s) {
    return std::isfinite(s.t0) && std::isfinite(s.dt) && s.dt > 0.0;
}

Window select_window(const UniformSignal& s, double t_start, double t_end) {
    const std::size_t n = s.values.size();
    Window w{0, n};
    if (n == 0 || std::isnan(t_start) || std::isnan(t_end) || t_end < t_start) return {0, 0};
    const double slack = 1e-9; // in samples: a window edge on a sample includes it
    if (t_start > s.t0) {
        const double first = std::ceil((t_start - s.t0) / s.dt - slack);
        w.begin = first >= to_d(n) ? n : static_cast<std::size_t>(first);
    }
    const double t_last = s.t0 + s.dt * to_d(n - 1);
    if (t_end < t_last) {
        const double last = std::floor((t_end - s.t0) / s.dt + slack);
        w.end = last < 0.0 ? 0 : std::min(n, static_cast<std::size_t>(last) + 1);
    }
    if (w.end < w.begin) w.end = w.begin;
    return w;
}

FitWindow fit_window(const UniformSignal& s, bool options_ok, double t_start, double t_end,
                     NonFinitePolicy policy) {
    FitWindow out;
    if (!valid_signal(s) || !options_ok) return out;
    out.window = select_window(s, t_start, t_end);
    out.status = FitStatus::ok;
    for (std::size_t i = out.window.begin; i < out.window.end; ++i) {
        if (!std::isfinite(s.values[i])) {
            if (policy == NonFinitePolicy::reject) out.status = FitStatus::non_finite;
            out.window.end = i;
            break;
        }
    }
    return out;
}

Eigen::VectorXd solve_least_squares(Eigen::MatrixXd a, const Eigen::VectorXd& b) {
    Eigen::VectorXd scale(a.cols());
    for (Index c = 0; c < a.cols(); ++c) {
        const double s = a.col(c).cwiseAbs().maxCoeff();
        scale(c) = (s > 0.0 && std::isfinite(s)) ? 1.0 / s : 0.0;
        a.col(c) *= scale(c);
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    qr.setThreshold(1e-12);
    Eigen::VectorXd x = qr.solve(b);
    return x.cwiseProduct(scale);
}

} // namespace detail

using detail::to_d;

const char* to_string(FitStatus status) {
    switch (status) {
    case FitStatus::ok:
        return "ok";
    case FitStatus::no_mode:
        return "no_mode";
    case FitStatus::constant_signal:
        return "constant_signal";
    case FitStatus::too_few_samples:
        return "too_few_samples";
    case FitStatus::non_finite:
        return "non_finite";
    case FitStatus::invalid_argument:
        return "invalid_argument";
    }
    return "invalid_argument";
}

namespace {

// The Lagrange cubic through the (up to) four samples around [times[j], times[j+1]] at t.
double cubic_at(std::span<const double> times, std::span<const double> values, std::size_t j,
                double t) {
    const std::size_t n = times.size();
    const std::size_t first = j == 0 ? 0 : std::min(j - 1, n >= 4 ? n - 4 : 0);
    const std::size_t count = std::min<std::size_t>(4, n);
    double v = 0.0;
    for (std::size_t a = first; a < first + count; ++a) {
        double basis = 1.0;
        for (std::size_t b = first; b < first + count; ++b) {
            if (b != a) basis *= (t - times[b]) / (times[a] - times[b]);
        }
        v += basis * values[a];
    }
    return v;
}

} // namespace

ResampledSignal resample_uniform(std::span<const double> times, std::span<const double> values) {
    ResampledSignal out;
    const std::size_t n = times.size();
    if (n != values.size()) return out;
    if (n < 2) {
        out.status = FitStatus::too_few_samples;
        return out;
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(times[i]) || (i > 0 && !(times[i] > times[i - 1]))) return out;
    }
    const double t0 = times.front();
    const double dt = (times.back() - t0) / to_d(n - 1);
    bool uniform = true;
    for (std::size_t i = 0; i < n && uniform; ++i)
        uniform = std::abs(times[i] - (t0 + dt * to_d(i))) <= 1e-9 * dt;
    out.t0 = t0;
    out.dt = dt;
    out.status = FitStatus::ok;
    if (uniform) {
        out.values.assign(values.begin(), values.end());
        return out;
    }
    out.values.resize(n);
    std::size_t j = 0; // times[j] <= t < times[j + 1]
    for (std::size_t i = 0; i < n; ++i) {
        const double t = i + 1 == n ? times.back() : t0 + dt * to_d(i);
        while (j + 2 < n && times[j + 1] <= t) ++j;
        out.values[i] = cubic_at(times, values, j, t);
    }
    return out;
}

} // namespace wakesweep::study
