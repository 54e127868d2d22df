#pragma once
// Per-case metrics of a study: one number each, stored as `metrics.<name>` root attributes of
// the case file and as variables of the study index (study.h5, summary.csv).
//
// For q in Hx [m], Hz [m], alpha [rad] (the stored time histories):
//   q_final   last stored value
//   q_steady  c0 of the least-squares fit q = c0 + c1/t over the last third of the record
//             (signal_analysis.hpp, fit_inverse_tail, p = 1): the limit the history tends to
//   q_peak    max |q| over the record; q_peak_time [s] the time it first occurs
// Fn_peak [N/m], Fn_peak_time [s]: largest |Fn| of the stored history and its time (the peak
//   normal load a gust response is judged by; NaN if a stored Fn is not finite)
// For each degree of freedom that moves (aeroelastic cases; NaN otherwise), from its history:
//   q_frequency_hz, q_damping_ratio   the dominant oscillatory mode of a damped-sinusoid fit
//             over the whole record (matrix pencil, signal_analysis.hpp: fit_damped_modes +
//             dominant_mode by amplitude); NaN when no oscillation stands above the noise
// Stability of an aeroelastic case (what the flutter search of study/flutter_search.hpp reads):
//   response_decay_rate [1/s], response_frequency_hz [Hz]   the least-damped mode
//             (least_damped_response below): positive decays, zero or negative does not; a
//             frequency of 0 is an aperiodic term (a static deflection running away when it
//             grows). NaN when nothing stands above the noise (e.g. a section at rest)
// Linear theory of the case's section, copied from its model::LinearReference (computed once
// per case, also for the case file's linear.* attributes; NaN when none, and for prescribed
// motions, which have no springs):
//   linear_flutter_speed_p [m/s], linear_flutter_frequency_hz_p [Hz] (exact p method with
//   Theodorsen's C), linear_divergence_speed [m/s]
// A case that failed before its first sample has NaN for every history metric.
//
// Metrics is a struct of named fields; visit_metrics is the one list of them (name, units,
// long_name, storage order) that the case file's metrics.* attributes, the study index's
// variables, the MPI messages and a resume's read-back all iterate. Adding a metric: a field,
// its line in visit_metrics, its computation in compute_metrics (metrics.cpp).

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/linear_reference.hpp"
#include "wakesweep/model/observer.hpp"

#include "wakesweep/study/signal_analysis.hpp"

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wakesweep::study {

struct MetricInfo {
    const char* name;      // variable name in the index, "Hz_steady"
    const char* units;     // UDUNITS string ("m", "rad", "Hz", "1", "m/s")
    const char* long_name; // one line for the `long_name` attribute
};

// The metrics of one case; NaN = not defined (or not known).
struct Metrics {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    double Hx_final = nan, Hx_steady = nan, Hx_peak = nan;                // [m]
    double Hz_final = nan, Hz_steady = nan, Hz_peak = nan;                // [m]
    double alpha_final = nan, alpha_steady = nan, alpha_peak = nan;       // [rad]
    double Hx_frequency_hz = nan, Hx_damping_ratio = nan;                 // [Hz], [-]
    double Hz_frequency_hz = nan, Hz_damping_ratio = nan;                 // [Hz], [-]
    double alpha_frequency_hz = nan, alpha_damping_ratio = nan;           // [Hz], [-]
    double response_decay_rate = nan;                                     // [1/s]
    double response_frequency_hz = nan;                                   // [Hz]
    double linear_flutter_speed_p = nan;                                  // [m/s]
    double linear_flutter_frequency_hz_p = nan;                           // [Hz]
    double linear_divergence_speed = nan;                                 // [m/s]
    double Hx_peak_time = nan, Hz_peak_time = nan, alpha_peak_time = nan; // [s]
    double Fn_peak = nan, Fn_peak_time = nan;                             // [N/m], [s]
};

// Calls v(MetricInfo, value) for every field of `m` (Metrics or const Metrics), in storage order.
template <class M, class V>
void visit_metrics(M& m, V&& v) {
    v(MetricInfo{"Hx_final", "m", "last stored midchord position along x"}, m.Hx_final);
    v(MetricInfo{"Hx_steady", "m",
                 "steady Hx: c0 of a c0 + c1/t least-squares fit over the last third"},
      m.Hx_steady);
    v(MetricInfo{"Hx_peak", "m", "largest |Hx| over the record"}, m.Hx_peak);
    v(MetricInfo{"Hz_final", "m", "last stored midchord position along z (up)"}, m.Hz_final);
    v(MetricInfo{"Hz_steady", "m",
                 "steady Hz: c0 of a c0 + c1/t least-squares fit over the last third"},
      m.Hz_steady);
    v(MetricInfo{"Hz_peak", "m", "largest |Hz| over the record"}, m.Hz_peak);
    v(MetricInfo{"alpha_final", "rad", "last stored angle of attack, nose up positive"},
      m.alpha_final);
    v(MetricInfo{"alpha_steady", "rad",
                 "steady alpha: c0 of a c0 + c1/t least-squares fit over the last third"},
      m.alpha_steady);
    v(MetricInfo{"alpha_peak", "rad", "largest |alpha| over the record"}, m.alpha_peak);
    v(MetricInfo{"Hx_frequency_hz", "Hz",
                 "frequency of the dominant damped-sinusoid mode of Hx (lag free)"},
      m.Hx_frequency_hz);
    v(MetricInfo{"Hx_damping_ratio", "1",
                 "damping ratio of the dominant mode of Hx (negative grows)"},
      m.Hx_damping_ratio);
    v(MetricInfo{"Hz_frequency_hz", "Hz",
                 "frequency of the dominant damped-sinusoid mode of Hz (plunge free)"},
      m.Hz_frequency_hz);
    v(MetricInfo{"Hz_damping_ratio", "1",
                 "damping ratio of the dominant mode of Hz (negative grows)"},
      m.Hz_damping_ratio);
    v(MetricInfo{"alpha_frequency_hz", "Hz",
                 "frequency of the dominant damped-sinusoid mode of alpha (pitch free)"},
      m.alpha_frequency_hz);
    v(MetricInfo{"alpha_damping_ratio", "1",
                 "damping ratio of the dominant mode of alpha (negative grows)"},
      m.alpha_damping_ratio);
    v(MetricInfo{"response_decay_rate", "1/s",
                 "decay rate of the least-damped mode of plunge and pitch over the second half "
                 "of the record (negative grows)"},
      m.response_decay_rate);
    v(MetricInfo{"response_frequency_hz", "Hz",
                 "frequency of the least-damped mode of plunge and pitch (0: aperiodic, a "
                 "static drift)"},
      m.response_frequency_hz);
    v(MetricInfo{"linear_flutter_speed_p", "m/s",
                 "flutter speed of the section, exact p method with Theodorsen's C (linear "
                 "theory)"},
      m.linear_flutter_speed_p);
    v(MetricInfo{"linear_flutter_frequency_hz_p", "Hz", "frequency at the linear flutter speed"},
      m.linear_flutter_frequency_hz_p);
    v(MetricInfo{"linear_divergence_speed", "m/s",
                 "static divergence speed of the section (linear theory)"},
      m.linear_divergence_speed);
    // Appended after the older metrics so that their storage order stays as it was.
    v(MetricInfo{"Hx_peak_time", "s", "time of the largest |Hx|"}, m.Hx_peak_time);
    v(MetricInfo{"Hz_peak_time", "s", "time of the largest |Hz|"}, m.Hz_peak_time);
    v(MetricInfo{"alpha_peak_time", "s", "time of the largest |alpha|"}, m.alpha_peak_time);
    v(MetricInfo{"Fn_peak", "N/m", "largest |Fn| (normal force) over the record"}, m.Fn_peak);
    v(MetricInfo{"Fn_peak_time", "s", "time of the largest |Fn|"}, m.Fn_peak_time);
}

// Every metric, in storage order (visit_metrics' MetricInfo).
std::span<const MetricInfo> metric_info();

// The histories the metrics need.
struct Histories {
    std::vector<double> time;  // [s]
    std::vector<double> Hx;    // [m]
    std::vector<double> Hz;    // [m]
    std::vector<double> alpha; // [rad]
    std::vector<double> Fn;    // normal force [N/m]
};

// Observer that keeps the histories (ignores wake snapshots).
class HistoryRecorder final : public model::Observer {
  public:
    void history(const model::HistorySample& sample) override;
    void wake(const model::WakeSnapshot&) override {}
    const Histories& histories() const noexcept { return m_histories; }

  private:
    Histories m_histories;
};

// The least-damped mode of the response: damped-sinusoid fits (fit_damped_modes, aperiodic terms
// included) of plunge and pitch, whichever move (lag only when it alone moves), over the
// second half of the finite part of the record; in each fit the mode of smallest decay rate
// among those whose amplitude is at least 1 % of the fit's largest (least_damped_mode), then the
// smaller over the degrees of freedom. nullopt when no fit finds a mode.
std::optional<DampedMode> least_damped_response(const model::CaseSpec& spec,
                                                const Histories& histories);

// The metrics of a case (NaN where not defined); `linear` is the case's reference (all NaN
// when it has none). Never throws for bad data (non-finite samples of a diverged run are cut
// off before fitting).
Metrics compute_metrics(const model::CaseSpec& spec, const Histories& histories,
                        const model::LinearReference& linear);

} // namespace wakesweep::study
