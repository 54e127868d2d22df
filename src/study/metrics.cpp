#include "wakesweep/study/metrics.hpp"

#include "wakesweep/model/flutter.hpp"
#include "wakesweep/study/signal_analysis.hpp"

#include <array>
#include <cmath>
#include <exception>
#include <limits>

namespace wakesweep::study {

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

constexpr std::array<MetricInfo, 20> k_metrics{{
    {"Hx_final", "m", "last stored midchord position along x"},
    {"Hx_steady", "m", "steady Hx: c0 of a c0 + c1/t least-squares fit over the last third"},
    {"Hx_peak", "m", "largest |Hx| over the record"},
    {"Hz_final", "m", "last stored midchord position along z (up)"},
    {"Hz_steady", "m", "steady Hz: c0 of a c0 + c1/t least-squares fit over the last third"},
    {"Hz_peak", "m", "largest |Hz| over the record"},
    {"alpha_final", "rad", "last stored angle of attack, nose up positive"},
    {"alpha_steady", "rad",
     "steady alpha: c0 of a c0 + c1/t least-squares fit over the last third"},
    {"alpha_peak", "rad", "largest |alpha| over the record"},
    {"Hx_frequency_hz", "Hz", "frequency of the dominant damped-sinusoid mode of Hx (lag free)"},
    {"Hx_damping_ratio", "1", "damping ratio of the dominant mode of Hx (negative grows)"},
    {"Hz_frequency_hz", "Hz", "frequency of the dominant damped-sinusoid mode of Hz (plunge free)"},
    {"Hz_damping_ratio", "1", "damping ratio of the dominant mode of Hz (negative grows)"},
    {"alpha_frequency_hz", "Hz",
     "frequency of the dominant damped-sinusoid mode of alpha (pitch free)"},
    {"alpha_damping_ratio", "1", "damping ratio of the dominant mode of alpha (negative grows)"},
    {"response_decay_rate", "1/s",
     "decay rate of the least-damped mode of plunge and pitch over the second half of the "
     "record (negative grows)"},
    {"response_frequency_hz", "Hz",
     "frequency of the least-damped mode of plunge and pitch (0: aperiodic, a static drift)"},
    {"linear_flutter_speed", "m/s",
     "flutter speed of the section, exact p method with Theodorsen's C (linear theory)"},
    {"linear_flutter_frequency_hz", "Hz", "frequency at the linear flutter speed"},
    {"linear_divergence_speed", "m/s", "static divergence speed of the section (linear theory)"},
}};

// The three histories (Hx, Hz, alpha) on a uniform grid, each resampled once for every metric
// that needs it; status invalid_argument for a history whose length is not the time's.
using Uniform = std::array<ResampledSignal, 3>;

Uniform resample_all(const Histories& h) {
    const std::span<const double> series[3] = {h.Hx, h.Hz, h.alpha};
    Uniform out;
    for (std::size_t d = 0; d < 3; ++d)
        if (series[d].size() == h.time.size()) out[d] = resample_uniform(h.time, series[d]);
    return out;
}

void history_metrics(std::span<const double> q, const ResampledSignal& r, double* out) {
    out[0] = out[1] = out[2] = k_nan;
    if (q.empty()) return;
    out[0] = q.back();
    if (r.status != FitStatus::ok) return;
    const UniformSignal s = r.view();
    const double t_last = s.t0 + s.dt * static_cast<double>(s.values.size() - 1);
    InverseTailOptions tail;
    tail.t_start = t_last - (t_last - s.t0) / 3.0;
    tail.time_origin = 0.0;
    tail.inverse_powers = 1;
    const InverseTailFit fit = fit_inverse_tail(s, tail);
    if (fit.status == FitStatus::ok || fit.status == FitStatus::constant_signal)
        out[1] = fit.steady_value;
    out[2] = peak_deviation(s, 0.0).value;
}

void mode_metrics(const ResampledSignal& r, double* out) {
    out[0] = out[1] = k_nan;
    if (r.status != FitStatus::ok) return;
    ModeFitOptions options;
    options.non_finite = NonFinitePolicy::truncate;
    const ModeFit fit = fit_damped_modes(r.view(), options);
    if (const std::optional<DampedMode> mode = dominant_mode(fit)) {
        out[0] = mode->frequency_hz;
        out[1] = mode->damping_ratio;
    }
}

std::optional<DampedMode> least_damped(const model::CaseSpec& spec, const Uniform& r) {
    // Lag is left out when plunge or pitch moves: linear theory uncouples it, and an undamped
    // lag spring rings at a decay rate of zero that would read as "not decaying".
    const bool z = spec.motion.free.z, alpha = spec.motion.free.alpha;
    const bool x = spec.motion.free.x && !z && !alpha;
    const bool use[3] = {x, z, alpha};
    std::optional<DampedMode> least;
    for (std::size_t d = 0; d < 3; ++d) {
        if (!use[d] || r[d].status != FitStatus::ok) continue;
        // The second half of the finite part of the record: the initial transient (the
        // well-damped plunge mode, the wake's start-up) has died out there.
        std::size_t finite = 0;
        while (finite < r[d].values.size() && std::isfinite(r[d].values[finite])) ++finite;
        if (finite < 2 * k_min_fit_samples) continue;
        ModeFitOptions options;
        options.t_start = r[d].t0 + 0.5 * r[d].dt * static_cast<double>(finite - 1);
        options.non_finite = NonFinitePolicy::truncate;
        const ModeFit fit = fit_damped_modes(r[d].view(), options);
        ModeBand band;
        band.include_aperiodic = true;
        const std::optional<DampedMode> mode = least_damped_mode(fit, band, 0.01);
        if (mode && (!least || mode->decay_rate < least->decay_rate)) least = mode;
    }
    return least;
}

} // namespace

std::optional<DampedMode> least_damped_response(const model::CaseSpec& spec, const Histories& h) {
    return least_damped(spec, resample_all(h));
}

std::span<const MetricInfo> metric_info() {
    return k_metrics;
}

std::size_t metric_position(std::string_view name) {
    for (std::size_t i = 0; i < k_metrics.size(); ++i)
        if (name == k_metrics[i].name) return i;
    return k_metrics.size();
}

void HistoryRecorder::history(const model::HistorySample& sample) {
    m_histories.time.push_back(sample.time);
    m_histories.Hx.push_back(sample.Hx);
    m_histories.Hz.push_back(sample.Hz);
    m_histories.alpha.push_back(sample.alpha);
}

LinearSpeeds linear_speeds(const model::CaseSpec& spec) {
    LinearSpeeds out;
    if (spec.motion.type != model::MotionType::aeroelastic) return out;
    try {
        const model::LinearResults linear = model::linear_results(spec);
        out.flutter_speed = linear.flutter_speed;
        out.flutter_frequency_hz = linear.flutter_frequency_hz;
        out.divergence_speed = linear.divergence_speed;
    } catch (const std::exception&) {
        // no linear reference for this section: NaN
    }
    return out;
}

std::vector<double> compute_metrics(const model::CaseSpec& spec, const Histories& h,
                                    const LinearSpeeds& linear) {
    std::vector<double> out(k_metrics.size(), k_nan);
    try {
        const std::span<const double> series[3] = {h.Hx, h.Hz, h.alpha};
        const bool aeroelastic = spec.motion.type == model::MotionType::aeroelastic;
        const bool free[3] = {spec.motion.free.x, spec.motion.free.z, spec.motion.free.alpha};
        const Uniform uniform = resample_all(h);
        for (std::size_t d = 0; d < 3; ++d) {
            if (series[d].size() != h.time.size()) continue;
            history_metrics(series[d], uniform[d], &out[3 * d]);
            if (aeroelastic && free[d]) mode_metrics(uniform[d], &out[9 + 2 * d]);
        }
        if (aeroelastic) {
            if (const std::optional<DampedMode> mode = least_damped(spec, uniform)) {
                out[15] = mode->decay_rate;
                out[16] = mode->frequency_hz;
            }
        }
        out[17] = linear.flutter_speed;
        out[18] = linear.flutter_frequency_hz;
        out[19] = linear.divergence_speed;
    } catch (const std::exception&) {
        // A metric that cannot be computed stays NaN; the case's own status is what counts.
    }
    return out;
}

} // namespace wakesweep::study
