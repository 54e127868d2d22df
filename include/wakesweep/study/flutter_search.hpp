#pragma once
// The flutter-boundary search of a study's `flutter:` block: for every boundary point (one
// case of the sweep, or the base alone), the lowest free-stream speed in [speed_min,
// speed_max] at which the small-perturbation response stops decaying, from ordinary
// nonlinear free-wake cases that differ only in flow.u_inf. No files and no YAML here: the
// caller runs each round of evaluations (FlutterRound) and hands back what they measured.
//
// One evaluation (FlutterSample) is stable when its response_decay_rate (metrics.hpp: the
// least-damped mode of plunge and pitch over the second half of the record) is > 0; it is
// unstable when that rate is <= 0, or when the case ended as diverged (the divergence guard,
// set to max_alpha_deg for the search, stopped it: the response left the small-perturbation
// regime). An unstable sample is flutter when its least-damped
// mode oscillates, divergence when it is aperiodic (frequency 0: the static deflection runs
// away), unknown when it could not be fitted.
//
// Search of one point, in rounds (every point of the study advances by one round at a time,
// so the evaluations of a round run in parallel on the threads and ranks of the study):
//   round 1:  `scan` speeds evenly spaced over [speed_min, speed_max], both ends included;
//   then:     the bracket is the first (lowest-speed) pair of neighbouring samples, stable
//             below and unstable above; the estimate is the zero of the straight line through
//             their decay rates (the midpoint when one is not known); when the bracket is at
//             most tolerance x estimate wide the point is found, otherwise the next round
//             evaluates the two speeds estimate (1 -+ 0.4 tolerance) that lie inside the
//             bracket (one when only one does or one evaluation is left, the estimate itself
//             when neither does), and the bracket's midpoint too when the last round did not
//             halve the bracket (a skewed estimate: so the bracket at least halves per round). With
//             the decay rate nearly linear in speed near the onset the next bracket is then the
//             pair itself: two rounds after the scan, typically.
// The point ends as: found; stable_in_range (every sample stable: no onset up to speed_max);
// unstable_at_min (the lowest speed is already unstable: the onset is below speed_min);
// unconverged (max_evaluations reached; the bracket so far is reported); failed (an
// evaluation failed: its message is the point's).
// The result is deterministic: the same samples give the same next speeds, so a resumed
// study asks for the same cases again (and finds them done).

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/linear_reference.hpp"
#include "wakesweep/model/observer.hpp"
#include "wakesweep/study/adaptive_study.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wakesweep::study {

struct FlutterSettings {
    double speed_min = 0.0;           // lowest flow.u_inf searched [m/s]
    double speed_max = 0.0;           // highest flow.u_inf searched [m/s]
    double tolerance = 0.01;          // bracket width / speed at which a point is found [-]
    std::size_t scan = 3;             // speeds of the first round (>= 2) [-]
    std::size_t max_evaluations = 12; // evaluations of one point at most (>= scan) [-]
    // Pitch excursion |alpha - alpha_e| at which an evaluation stops as diverged: it has left
    // the small-perturbation regime (a static runaway may otherwise settle on a nonlinear
    // post-divergence equilibrium, tens of degrees away, and oscillate there stably) [deg]
    double max_alpha_deg = 10.0;
};

// What one evaluation measured.
struct FlutterSample {
    double speed = 0.0;                                             // flow.u_inf [m/s]
    model::CaseStatus status = model::CaseStatus::completed;        // of the case
    double decay_rate = std::numeric_limits<double>::quiet_NaN();   // response_decay_rate [1/s]
    double frequency_hz = std::numeric_limits<double>::quiet_NaN(); // response_frequency_hz [Hz]
    std::string message;                                            // the case's, when failed
};

// The sample of a case's row (metrics response_decay_rate and response_frequency_hz).
FlutterSample flutter_sample(const CaseResult& row, double speed);

enum class OnsetKind { none, flutter, divergence, unknown };
const char* to_string(OnsetKind kind);
bool is_unstable(const FlutterSample& sample);
OnsetKind onset_kind(const FlutterSample& sample); // none for a stable sample

enum class FlutterStatus {
    searching,
    found,
    stable_in_range,
    unstable_at_min,
    unconverged,
    failed
};
const char* to_string(FlutterStatus status);

struct FlutterBoundary {
    FlutterStatus status = FlutterStatus::searching;
    OnsetKind kind = OnsetKind::none;                               // of the unstable bracket end
    double speed = std::numeric_limits<double>::quiet_NaN();        // onset estimate [m/s]
    double uncertainty = std::numeric_limits<double>::quiet_NaN();  // max distance to the
                                                                    // bracket's ends [m/s]
    double speed_low = std::numeric_limits<double>::quiet_NaN();    // stable end [m/s]
    double speed_high = std::numeric_limits<double>::quiet_NaN();   // unstable end [m/s]
    double frequency_hz = std::numeric_limits<double>::quiet_NaN(); // at the onset, linear in
                                                                    // speed between the ends [Hz]
    double frequency_uncertainty = std::numeric_limits<double>::quiet_NaN(); // [Hz]
    std::size_t evaluations = 0;                                             // samples taken [-]
    std::string message; // one line: what was found, or why not
};

// The search of one point (see the header comment).
class FlutterPointSearch {
  public:
    explicit FlutterPointSearch(const FlutterSettings& settings);
    // Speeds of the next round, increasing; empty once the point has ended.
    std::vector<double> next_speeds() const;
    // Records the samples of a round (any order).
    void add(std::span<const FlutterSample> samples);
    bool done() const { return m_result.status != FlutterStatus::searching; }
    // The boundary so far (status searching until done).
    const FlutterBoundary& result() const { return m_result; }
    const std::vector<FlutterSample>& samples() const { return m_samples; }

  private:
    void update();
    FlutterSettings m_settings;
    std::vector<FlutterSample> m_samples; // sorted by speed
    FlutterBoundary m_result;
    std::vector<double> m_next;
    double m_width = std::numeric_limits<double>::infinity(); // bracket width before the last add
};

struct FlutterRequest {
    std::size_t point = 0; // boundary point [-]
    double speed = 0.0;    // flow.u_inf [m/s]
};
// Runs one round: one sample per request, same order; nullopt when the round was interrupted
// (a stop request), which ends the search. With MPI: collective, and every rank must return
// the same samples.
using FlutterRound =
    std::function<std::optional<std::vector<FlutterSample>>(std::span<const FlutterRequest>)>;

struct FlutterSearchReport {
    std::vector<FlutterBoundary> boundaries; // one per point
    bool interrupted = false;                // stopped before every point ended
    std::size_t rounds = 0;                  // rounds run [-]
};

// The linear reference of a boundary point's section (model::linear_reference; the flutter
// table reads its p-k flutter speed and frequency and its divergence speed); all NaN where
// there is none (a prescribed motion, a section without a typical-section equivalent).
model::LinearReference point_linear_reference(const model::CaseSpec& spec);

// Nonlinear over linear onset speed of the same kind (flutter: p-k flutter speed, divergence:
// divergence speed); NaN when either is unknown.
double onset_ratio(const FlutterBoundary& boundary, const model::LinearReference& linear);

// The flutter search as a client of the adaptive-study driver (adaptive_study.hpp): one
// FlutterPointSearch per boundary point, whose evaluation cases are the point's case with
// flow.u_inf set to each speed asked for (group = the point). Rounds at most: max_rounds().
class FlutterStudy final : public AdaptiveClient {
  public:
    FlutterStudy(std::vector<model::CaseSpec> points, const FlutterSettings& settings);
    std::vector<AdaptiveCase> next_round() override;
    void add_results(std::span<const CaseResult> rows) override;
    // One per point: the boundary so far (status searching until the point ends).
    std::vector<FlutterBoundary> boundaries() const;
    std::size_t max_rounds() const { return m_settings.max_evaluations + 1; }

  private:
    std::vector<model::CaseSpec> m_points;
    FlutterSettings m_settings;
    std::vector<FlutterPointSearch> m_searches;
    std::vector<FlutterRequest> m_asked; // the last round's requests, in case order
};

// Searches every point; each round asks for the next speeds of every point not done (a
// FlutterStudy of `points` default cases run by run_adaptive, with `round` as the runner).
FlutterSearchReport search_flutter(std::size_t points, const FlutterSettings& settings,
                                   const FlutterRound& round);

} // namespace wakesweep::study
