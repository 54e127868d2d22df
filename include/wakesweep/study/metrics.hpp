#pragma once
// Per-case metrics of a study: one number each, stored as `metrics.<name>` root attributes of
// the case file and as variables of the study index (study.h5, summary.csv).
//
// For q in Hx [m], Hz [m], alpha [rad] (the stored time histories):
//   q_final   last stored value
//   q_steady  c0 of the least-squares fit q = c0 + c1/t over the last third of the record
//             (signal_analysis.hpp, fit_inverse_tail, p = 1): the limit the history tends to
//   q_peak    max |q| over the record
// For each degree of freedom that moves (aeroelastic cases; NaN otherwise), from its history:
//   q_frequency_hz, q_damping_ratio   the dominant oscillatory mode of a damped-sinusoid fit
//             over the whole record (matrix pencil, signal_analysis.hpp: fit_damped_modes +
//             dominant_mode by amplitude); NaN when no oscillation stands above the noise
// Stability of an aeroelastic case (what the flutter search of study/flutter_search.hpp reads):
//   response_decay_rate [1/s], response_frequency_hz [Hz]   the least-damped mode
//             (least_damped_response below): positive decays, zero or negative does not; a
//             frequency of 0 is an aperiodic term (a static deflection running away when it
//             grows). NaN when nothing stands above the noise (e.g. a section at rest)
// Linear theory of the case's section (model/flutter.hpp, linear_results: exact p method with
// Theodorsen's C; NaN when none, and for prescribed motions, which have no springs):
//   linear_flutter_speed [m/s], linear_flutter_frequency_hz [Hz], linear_divergence_speed [m/s]
// (passed in as LinearSpeeds, which the caller has already computed for the case file's
// linear.* attributes).
// A case that failed before its first sample has NaN for every history metric.

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/observer.hpp"

#include "wakesweep/study/signal_analysis.hpp"

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace wakesweep::study {

struct MetricInfo {
    const char* name;      // variable name in the index, "Hz_steady"
    const char* units;     // UDUNITS string ("m", "rad", "Hz", "1", "m/s")
    const char* long_name; // one line for the `long_name` attribute
};

// Every metric, in storage order.
std::span<const MetricInfo> metric_info();
// Position of `name` in metric_info(); metric_info().size() if unknown.
std::size_t metric_position(std::string_view name);

// The histories the metrics need.
struct Histories {
    std::vector<double> time;  // [s]
    std::vector<double> Hx;    // [m]
    std::vector<double> Hz;    // [m]
    std::vector<double> alpha; // [rad]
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

// Linear reference speeds of a case (NaN = none or unknown).
struct LinearSpeeds {
    double flutter_speed = std::numeric_limits<double>::quiet_NaN();        // [m/s]
    double flutter_frequency_hz = std::numeric_limits<double>::quiet_NaN(); // [Hz]
    double divergence_speed = std::numeric_limits<double>::quiet_NaN();     // [m/s]
};

// model::linear_results of an aeroelastic case; all NaN for a prescribed motion.
LinearSpeeds linear_speeds(const model::CaseSpec& spec);

// The least-damped mode of the response: damped-sinusoid fits (fit_damped_modes, aperiodic terms
// included) of plunge and pitch, whichever move (lag only when it alone moves), over the
// second half of the finite part of the record; in each fit the mode of smallest decay rate
// among those whose amplitude is at least 1 % of the fit's largest (least_damped_mode), then the
// smaller over the degrees of freedom. nullopt when no fit finds a mode.
std::optional<DampedMode> least_damped_response(const model::CaseSpec& spec,
                                                const Histories& histories);

// The metrics of a case in metric_info() order (NaN where not defined). Never throws for bad
// data (non-finite samples of a diverged run are cut off before fitting).
std::vector<double> compute_metrics(const model::CaseSpec& spec, const Histories& histories,
                                    const LinearSpeeds& linear);

} // namespace wakesweep::study
