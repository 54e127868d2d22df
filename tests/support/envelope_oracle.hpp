#pragma once
// An independent test oracle for the decay rate of one dominant oscillation: the logarithmic
// decrement of its envelope. It shares no code with study::fit_damped_modes (matrix pencil),
// which the tests check against it (tests/unit/test_signal_analysis.cpp).
//
// Method: extrema of y - c between crossings of c +- h, h = 3 x the noise level estimated from
// second differences (so noise does not create extrema), the first and last half cycles
// dropped, each refined by a local quadratic; then the weighted least-squares line
// ln|y_i - c| = a - sigma t_i (logarithmic decrement delta = sigma T per period) and the
// half period from the line t_i = t_0 + cycle_i T/2.

#include "wakesweep/study/signal.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <numeric>
#include <span>
#include <vector>

namespace envelope_oracle {

using wakesweep::study::FitStatus;
using wakesweep::study::k_signal_inf;
using wakesweep::study::k_signal_nan;
using wakesweep::study::UniformSignal;

inline constexpr std::size_t k_min_samples = 16; // fewest samples in a window

struct EnvelopeOptions {
    double t_start = -k_signal_inf; // analysis window start [s]
    double t_end = k_signal_inf;    // analysis window end (inclusive) [s]
    double offset = k_signal_nan;   // centre line c; NaN: estimated from the extrema [signal unit]
    std::size_t min_extrema = 4;    // fewest peaks + troughs for a fit (>= 3) [-]
};

struct EnvelopeDecay {
    FitStatus status = FitStatus::invalid_argument; // no_mode: fewer than min_extrema extrema;
                                                    // non_finite: a NaN or infinity in the window
    double decay_rate = k_signal_nan;               // sigma from the slope of ln|y_i - c| [1/s]
    double decay_rate_std_error = k_signal_nan;     // standard error of sigma from the fit [1/s]
    double frequency_hz = k_signal_nan;             // 1 / (2 x mean spacing of the extrema) [Hz]
    double damping_ratio = k_signal_nan;            // sigma / sqrt(sigma^2 + omega^2) [-]
    double log_decrement = k_signal_nan;            // delta = sigma / f [-]
    double offset = k_signal_nan;                   // centre line c used [signal unit]
    std::size_t extrema = 0;                        // peaks and troughs used [-]
};

struct Extremum {
    double t;     // [s] from the window start
    double value; // y at the extremum
};

inline double median_of(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// Noise level from second differences (var(d2 n) = 6 var(n); smooth oversampled signals
// contribute little): sigma_n = median|d2 y| / (0.6745 sqrt 6).
inline double noise_level(std::span<const double> y) {
    std::vector<double> d2(y.size() - 2);
    for (std::size_t i = 0; i + 2 < y.size(); ++i)
        d2[i] = std::abs(y[i + 2] - 2.0 * y[i + 1] + y[i]);
    return median_of(d2) / (0.6745 * std::sqrt(6.0));
}

// The vertex of the quadratic fitted over i +- half (u = (k - i) / half), if within the span.
inline Extremum refine(std::span<const double> y, double dt, std::size_t i, std::size_t half) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (std::size_t k = i - half; k <= i + half; ++k) {
        const double u =
            (static_cast<double>(k) - static_cast<double>(i)) / static_cast<double>(half);
        const Eigen::Vector3d row(1.0, u, u * u);
        ata += row * row.transpose();
        atb += row * y[k];
    }
    const Eigen::Vector3d p = ata.ldlt().solve(atb);
    double u = 0.0, v = y[i];
    if (p(2) != 0.0 && std::abs(-p(1) / (2.0 * p(2))) <= 1.0) {
        u = -p(1) / (2.0 * p(2));
        v = p(0) + p(1) * u + p(2) * u * u;
    }
    return {dt * (static_cast<double>(i) + u * static_cast<double>(half)), v};
}

// Extrema between alternating excursions beyond centre +- h, refined by a quadratic over +-P/8
// (P = 2 spacing): cos(x) ~ 1 - x^2/2 to 1.6 % at x = pi/4, the same relative bias at every
// extremum, so it cancels in the slope of ln|y - c|.
inline std::vector<Extremum> find_extrema(std::span<const double> y, double dt, double centre,
                                          double h) {
    const std::size_t n = y.size();
    std::vector<std::size_t> at;
    int state = 0;
    std::size_t best = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double d = y[i] - centre;
        const int side = d > h ? 1 : (d < -h ? -1 : 0);
        if (side != 0 && side != state) {
            if (state != 0) at.push_back(best);
            state = side;
            best = i;
        } else if (state != 0 && ((state > 0 && y[i] > y[best]) || (state < 0 && y[i] < y[best]))) {
            best = i;
        }
    }
    // The first excursion may start mid-lobe and the last is unfinished: drop both.
    if (!at.empty()) at.erase(at.begin());
    std::vector<Extremum> ex;
    if (at.size() < 2) return ex;
    const double spacing =
        static_cast<double>(at.back() - at.front()) / static_cast<double>(at.size() - 1);
    const std::size_t half = std::max<std::size_t>(1, static_cast<std::size_t>(spacing / 4.0));
    for (std::size_t i : at)
        if (i >= half && i + half < n) ex.push_back(refine(y, dt, i, half));
    return ex;
}

// Half-cycle number of each extremum: where the envelope sinks into the noise some half cycles
// are missed, so each gets its number from its spacing to the previous one (median spacing,
// parity from the sides of c).
inline std::vector<double> half_cycles(const std::vector<Extremum>& kept, double c) {
    std::vector<double> gaps;
    for (std::size_t i = 1; i < kept.size(); ++i) gaps.push_back(kept[i].t - kept[i - 1].t);
    const double median_gap = median_of(gaps);
    std::vector<double> cycle(kept.size(), 0.0);
    for (std::size_t i = 1; i < kept.size(); ++i) {
        const double ratio = (kept[i].t - kept[i - 1].t) / median_gap;
        const bool same_side = (kept[i].value > c) == (kept[i - 1].value > c);
        double k = std::max(same_side ? 2.0 : 1.0, std::round(ratio));
        if ((std::fmod(k, 2.0) == 0.0) != same_side) k += (ratio > k || k < 2.0) ? 1.0 : -1.0;
        cycle[i] = cycle[i - 1] + k;
    }
    return cycle;
}

// Weighted least squares ln a_i = alpha - sigma t_i, weights a_i^2 (var(ln a) ~ (noise/a)^2):
// decay_rate and its standard error.
inline void fit_log_envelope(const std::vector<Extremum>& kept, double c, EnvelopeDecay& out) {
    double sw = 0.0, st = 0.0, sl = 0.0;
    for (const Extremum& e : kept) {
        const double amp = std::abs(e.value - c);
        sw += amp * amp;
        st += amp * amp * e.t;
        sl += amp * amp * std::log(amp);
    }
    const double tm = st / sw, lm = sl / sw;
    double stt = 0.0, stl = 0.0;
    for (const Extremum& e : kept) {
        const double amp = std::abs(e.value - c);
        stt += amp * amp * (e.t - tm) * (e.t - tm);
        stl += amp * amp * (e.t - tm) * (std::log(amp) - lm);
    }
    const double slope = stl / stt;
    double sse = 0.0;
    for (const Extremum& e : kept) {
        const double amp = std::abs(e.value - c);
        const double r = std::log(amp) - (lm + slope * (e.t - tm));
        sse += amp * amp * r * r;
    }
    out.decay_rate = -slope;
    out.decay_rate_std_error = std::sqrt(sse / (static_cast<double>(kept.size()) - 2.0) / stt);
}

// Half period from the least-squares line t_i = t_0 + cycle_i T/2.
inline double half_period(const std::vector<Extremum>& kept, const std::vector<double>& cycle) {
    const double count = static_cast<double>(kept.size());
    double im = 0.0, tmean = 0.0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
        im += cycle[i];
        tmean += kept[i].t;
    }
    im /= count;
    tmean /= count;
    double sii = 0.0, sit = 0.0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
        sii += (cycle[i] - im) * (cycle[i] - im);
        sit += (cycle[i] - im) * (kept[i].t - tmean);
    }
    return sit / sii;
}

// Centre line from triples of extrema: (y_{i-1} + 2 y_i + y_{i+1}) / 4 cancels a geometric
// envelope to second order in the decrement; the median for robustness.
inline double centre_line(const std::vector<Extremum>& ex) {
    std::vector<double> mids;
    for (std::size_t i = 1; i + 1 < ex.size(); ++i)
        mids.push_back(0.25 * (ex[i - 1].value + 2.0 * ex[i].value + ex[i + 1].value));
    return median_of(mids);
}

// Decay (growth if negative) rate of the envelope of one dominant oscillation.
inline EnvelopeDecay fit_envelope_decay(const UniformSignal& signal,
                                        const EnvelopeOptions& options = {}) {
    EnvelopeDecay out;
    if (!(std::isfinite(signal.t0) && std::isfinite(signal.dt) && signal.dt > 0.0) ||
        options.min_extrema < 3)
        return out;
    std::vector<double> window;
    for (std::size_t i = 0; i < signal.values.size(); ++i) {
        const double t = signal.t0 + signal.dt * static_cast<double>(i);
        if (t >= options.t_start && t <= options.t_end) window.push_back(signal.values[i]);
    }
    out.status =
        std::all_of(window.begin(), window.end(), [](double v) { return std::isfinite(v); })
            ? (window.size() < k_min_samples ? FitStatus::too_few_samples : FitStatus::ok)
            : FitStatus::non_finite;
    if (out.status != FitStatus::ok) return out;
    const std::span<const double> y(window);
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    const double range = *hi - *lo;
    if (range <= 1e-14 * std::max(std::abs(*hi), std::abs(*lo)) || range == 0.0) {
        out.status = FitStatus::constant_signal;
        out.offset = *lo;
        return out;
    }
    const double h = std::max(3.0 * noise_level(y), 1e-12 * range);
    double c = std::isfinite(options.offset)
                   ? options.offset
                   : std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(y.size());
    std::vector<Extremum> ex = find_extrema(y, signal.dt, c, h);
    if (!std::isfinite(options.offset) && ex.size() >= 3) {
        c = centre_line(ex);
        ex = find_extrema(y, signal.dt, c, h);
    }
    out.offset = c;
    std::vector<Extremum> kept; // standing clear of the noise: |y - c| > 2 h
    for (const Extremum& e : ex)
        if (std::abs(e.value - c) > 2.0 * h) kept.push_back(e);
    out.extrema = kept.size();
    if (kept.size() < options.min_extrema) {
        out.status = FitStatus::no_mode;
        return out;
    }
    fit_log_envelope(kept, c, out);
    out.frequency_hz = 1.0 / (2.0 * half_period(kept, half_cycles(kept, c)));
    const double omega = 2.0 * std::numbers::pi * out.frequency_hz;
    out.damping_ratio = out.decay_rate / std::hypot(out.decay_rate, omega);
    out.log_decrement = out.decay_rate / out.frequency_hz;
    out.status = FitStatus::ok;
    return out;
}

} // namespace envelope_oracle
