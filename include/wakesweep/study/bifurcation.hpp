#pragma once
// The bifurcation continuation of a study's `bifurcation:` block: for every point of the sweep,
// branches of cases over the values of one continuation parameter (up: increasing, down:
// decreasing, up_down: both), each case starting from the final state (checkpoint) of the case
// before with the next parameter value. A client of the adaptive-study driver
// (adaptive_study.hpp): no files, no YAML, no threads; the caller runs the cases and hands back
// their rows with the cycle measures (CaseResult::measures, cycle_measures below) of each.
//
// Settling, by segments: one step of a branch (one parameter value) runs as a chain of
// segments, each an ordinary case restarted from the segment before, `cycles` periods long
// (the period: the frequency measured in the segment before, or the linear flutter frequency,
// or section.f_alpha_hz for the first; rounded up to whole time steps). After each segment its
// half peak-to-peak amplitude of alpha A_j is compared with the segment before's:
//   |A_j - A_(j-1)| <= tolerance * A_j     settled: lco (aperiodic when the half peak-to-peak of
//                                          its single cycles spreads by more than 5 % of A_j);
//   A_j < floor_deg and A_j <= A_(j-1) (1 + tolerance)  decayed (to rest, or to a static
//                                          equilibrium: alpha_mean says which);
//   the step's simulated time reaches max_time otherwise     not_settled;
//   the case diverged or failed                              diverged, failed.
// The next step restarts from the last segment's state; after a diverged or failed step the
// branch goes on from the initial state with the perturbation again (nothing to continue).
// The first case of every branch (up and down alike: the branches are independent, so they run
// in parallel) starts from the point's motion.initial plus the perturbation at t = 0.
// Deterministic (the next cases are a function of the rows alone): a resumed study asks for the
// same cases and finds them done.

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/study/adaptive_study.hpp"
#include "wakesweep/study/metrics.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wakesweep::study {

enum class BifurcationDirection { up, down, up_down };
const char* to_string(BifurcationDirection d);

struct BifurcationSettings {
    std::string parameter;      // the continuation parameter, a dotted case key
    std::vector<double> values; // its values (sorted increasing) [units of the key]
    BifurcationDirection direction = BifurcationDirection::up_down;
    std::size_t cycles = 10;  // settle.cycles: periods per segment [-]
    double tolerance = 0.005; // settle.tolerance: relative amplitude change that settles [-]
    double max_time = 0.0;    // settle.max_time: simulated time per step at most [s]
    double floor_deg = 0.01;  // settle.floor_deg: amplitude below which a response decayed [deg]
    model::InitialSpec perturbation{}; // added to the first case's motion.initial
};

// What the caller measures of each case's record (its time histories) for the client.
struct CycleMeasures {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    double alpha_amplitude_deg = nan; // half peak-to-peak of alpha over the record [deg]
    double alpha_mean_deg = nan;      // time mean of alpha [deg]
    double Hz_amplitude = nan;        // half peak-to-peak of Hz [m]
    double Hz_mean = nan;             // time mean of Hz [m]
    double frequency_hz = nan;        // upward crossings of alpha through its mean [Hz]
    double cycle_spread = nan;        // (max - min) of the single cycles' half peak-to-peak of
                                      // alpha over alpha_amplitude_deg [-]
};
// From a record (the finite samples; all NaN when fewer than two).
CycleMeasures cycle_measures(const Histories& h);
// As the numbers carried in CaseResult::measures, and back (NaN when absent).
std::vector<double> to_values(const CycleMeasures& m);
CycleMeasures from_values(std::span<const double> v);

// The simulated time one step of a branch (one parameter value) of `point` takes, for the
// cost estimate of `wakesweep plan`: at least two segments (the first to compare with) of
// `cycles` periods of the point's first period estimate (as next_round takes it), at most
// settle.max_time [s].
struct BifurcationStepTime {
    double least = 0.0;
    double most = 0.0;
};
BifurcationStepTime expected_step_time(const BifurcationSettings& settings,
                                       const model::CaseSpec& point);

enum class BifurcationStatus { pending, decayed, lco, diverged, not_settled, aperiodic, failed };
const char* to_string(BifurcationStatus s);

// One step of a branch (one parameter value), as it ended.
struct BifurcationStep {
    BifurcationStatus status = BifurcationStatus::pending;
    double parameter = std::numeric_limits<double>::quiet_NaN();
    CycleMeasures measures;                // of its last segment
    std::optional<std::size_t> evaluation; // its last segment's evaluation index
    std::size_t segments = 0;              // cases run for this step [-]
    double settle_time = 0.0;              // simulated time of this step [s]
    std::string message;                   // of a failed case
};

class BifurcationStudy final : public AdaptiveClient {
  public:
    // points[p][v]: point p of the sweep with the parameter at settings.values[v].
    BifurcationStudy(std::vector<std::vector<model::CaseSpec>> points,
                     const BifurcationSettings& settings);
    std::vector<AdaptiveCase> next_round() override;
    void add_results(std::span<const CaseResult> rows) override;
    // Branch names in their order (["up"], ["down"], ["up", "down"]).
    std::vector<std::string> branch_names() const;
    // steps()[p][b][s]: step s (in the branch's order) of branch b of point p.
    std::vector<std::vector<std::vector<BifurcationStep>>> steps() const;
    // Rounds at most: every step of the longest branch at max_time in its shortest segments.
    std::size_t max_rounds() const;

  private:
    struct Branch {
        std::size_t point = 0;
        std::vector<std::size_t> order; // value indices in the branch's order
        std::size_t step = 0;           // position in `order`
        std::vector<BifurcationStep> steps;
        std::optional<std::size_t> last; // evaluation to continue from
        std::int64_t time_steps = 0;     // time steps of `last`'s state (its t_end / dt) [-]
        double frequency_hz = 0.0;       // period estimate for the next segment [Hz]
        double previous_amplitude = std::numeric_limits<double>::quiet_NaN();
        std::int64_t segment_steps = 0; // of the case asked for [-]
        bool done() const { return step >= order.size(); }
    };
    void record(Branch& b, const CaseResult& row, std::size_t evaluation);
    std::vector<std::vector<model::CaseSpec>> m_points;
    BifurcationSettings m_settings;
    std::vector<double> m_reference_hz; // per point: first period estimate [Hz]
    std::vector<Branch> m_branches;     // point-major
    std::vector<std::size_t> m_asked;   // branch of each case of the last round
    std::size_t m_evaluations = 0;      // evaluations so far (the next one's index)
};

} // namespace wakesweep::study
