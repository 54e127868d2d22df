#include "wakesweep/study/metrics.hpp"

#include "wakesweep/study/signal_analysis.hpp"

#include <array>
#include <cmath>
#include <exception>
#include <limits>

namespace wakesweep::study {

namespace {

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

// The fields of one degree of freedom (in resample_all's order: Hx, Hz, alpha).
struct DofFields {
    double Metrics::*final_value;
    double Metrics::*steady;
    double Metrics::*peak;
    double Metrics::*peak_time;
    double Metrics::*frequency_hz;
    double Metrics::*damping_ratio;
};
constexpr std::array<DofFields, 3> k_dof_fields{{
    {&Metrics::Hx_final, &Metrics::Hx_steady, &Metrics::Hx_peak, &Metrics::Hx_peak_time,
     &Metrics::Hx_frequency_hz, &Metrics::Hx_damping_ratio},
    {&Metrics::Hz_final, &Metrics::Hz_steady, &Metrics::Hz_peak, &Metrics::Hz_peak_time,
     &Metrics::Hz_frequency_hz, &Metrics::Hz_damping_ratio},
    {&Metrics::alpha_final, &Metrics::alpha_steady, &Metrics::alpha_peak, &Metrics::alpha_peak_time,
     &Metrics::alpha_frequency_hz, &Metrics::alpha_damping_ratio},
}};

// q_final, q_steady, q_peak of one history.
void history_metrics(std::span<const double> q, const ResampledSignal& r, const DofFields& f,
                     Metrics& out) {
    if (q.empty()) return;
    out.*f.final_value = q.back();
    if (r.status != FitStatus::ok) return;
    const UniformSignal s = r.view();
    const double t_last = s.t0 + s.dt * static_cast<double>(s.values.size() - 1);
    InverseTailOptions tail;
    tail.t_start = t_last - (t_last - s.t0) / 3.0;
    tail.time_origin = 0.0;
    tail.inverse_powers = 1;
    const InverseTailFit fit = fit_inverse_tail(s, tail);
    if (fit.status == FitStatus::ok || fit.status == FitStatus::constant_signal)
        out.*f.steady = fit.steady_value;
    const PeakDeviation peak = peak_deviation(s, 0.0);
    out.*f.peak = peak.value;
    out.*f.peak_time = peak.time;
}

// Fn_peak, Fn_peak_time: largest |Fn| of the stored samples (first occurrence); NaN if a
// sample is not finite or the history is missing.
void load_metrics(const Histories& h, Metrics& out) {
    if (h.Fn.empty() || h.Fn.size() != h.time.size()) return;
    double peak = -1.0, time = Metrics::nan;
    for (std::size_t i = 0; i < h.Fn.size(); ++i) {
        if (!std::isfinite(h.Fn[i])) return;
        if (std::abs(h.Fn[i]) > peak) peak = std::abs(h.Fn[i]), time = h.time[i];
    }
    out.Fn_peak = peak, out.Fn_peak_time = time;
}

// q_frequency_hz, q_damping_ratio of one history.
void mode_metrics(const ResampledSignal& r, const DofFields& f, Metrics& out) {
    if (r.status != FitStatus::ok) return;
    ModeFitOptions options;
    options.non_finite = NonFinitePolicy::truncate;
    const ModeFit fit = fit_damped_modes(r.view(), options);
    if (const std::optional<DampedMode> mode = dominant_mode(fit)) {
        out.*f.frequency_hz = mode->frequency_hz;
        out.*f.damping_ratio = mode->damping_ratio;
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
    static const std::vector<MetricInfo> info = [] {
        std::vector<MetricInfo> out;
        const Metrics none;
        visit_metrics(none, [&](const MetricInfo& m, double) { out.push_back(m); });
        return out;
    }();
    return info;
}

void HistoryRecorder::history(const model::HistorySample& sample) {
    m_histories.time.push_back(sample.time);
    m_histories.Hx.push_back(sample.Hx);
    m_histories.Hz.push_back(sample.Hz);
    m_histories.alpha.push_back(sample.alpha);
    m_histories.Fn.push_back(sample.Fn);
}

Metrics compute_metrics(const model::CaseSpec& spec, const Histories& h,
                        const model::LinearReference& linear) {
    Metrics out;
    try {
        const std::span<const double> series[3] = {h.Hx, h.Hz, h.alpha};
        const bool aeroelastic = spec.motion.type == model::MotionType::aeroelastic;
        const bool free[3] = {spec.motion.free.x, spec.motion.free.z, spec.motion.free.alpha};
        const Uniform uniform = resample_all(h);
        for (std::size_t d = 0; d < 3; ++d) {
            if (series[d].size() != h.time.size()) continue;
            history_metrics(series[d], uniform[d], k_dof_fields[d], out);
            if (aeroelastic && free[d]) mode_metrics(uniform[d], k_dof_fields[d], out);
        }
        load_metrics(h, out);
        if (aeroelastic) {
            if (const std::optional<DampedMode> mode = least_damped(spec, uniform)) {
                out.response_decay_rate = mode->decay_rate;
                out.response_frequency_hz = mode->frequency_hz;
            }
        }
        out.linear_flutter_speed_p = linear.flutter_speed_p;
        out.linear_flutter_frequency_hz_p = linear.flutter_frequency_hz_p;
        out.linear_divergence_speed = linear.divergence_speed;
    } catch (const std::exception&) {
        // A metric that cannot be computed stays NaN; the case's own status is what counts.
    }
    return out;
}

} // namespace wakesweep::study
