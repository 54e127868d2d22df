#include "wakesweep/study/flutter_search.hpp"

#include "wakesweep/model/linear_reference.hpp"
#include "wakesweep/study/doe.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <exception>

namespace wakesweep::study {

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

} // namespace

FlutterSample flutter_sample(const CaseResult& row, double speed) {
    FlutterSample s;
    s.speed = speed;
    s.status = row.status;
    s.decay_rate = row.metrics.response_decay_rate;
    s.frequency_hz = row.metrics.response_frequency_hz;
    s.message = row.message;
    return s;
}

const char* to_string(OnsetKind kind) {
    switch (kind) {
    case OnsetKind::none:
        return "none";
    case OnsetKind::flutter:
        return "flutter";
    case OnsetKind::divergence:
        return "divergence";
    case OnsetKind::unknown:
        return "unknown";
    }
    return "unknown";
}

const char* to_string(FlutterStatus status) {
    switch (status) {
    case FlutterStatus::searching:
        return "searching";
    case FlutterStatus::found:
        return "found";
    case FlutterStatus::stable_in_range:
        return "stable_in_range";
    case FlutterStatus::unstable_at_min:
        return "unstable_at_min";
    case FlutterStatus::unconverged:
        return "unconverged";
    case FlutterStatus::failed:
        return "failed";
    }
    return "failed";
}

bool is_unstable(const FlutterSample& s) {
    if (s.status == model::CaseStatus::diverged) return true;
    // A completed case without a fitted mode has nothing left above the noise: it decayed.
    return std::isfinite(s.decay_rate) && s.decay_rate <= 0.0;
}

OnsetKind onset_kind(const FlutterSample& s) {
    if (!is_unstable(s)) return OnsetKind::none;
    // A diverged run's fit describes how it ran away, when there was enough of it to fit.
    if (std::isfinite(s.decay_rate) && s.decay_rate <= 0.0 && std::isfinite(s.frequency_hz))
        return s.frequency_hz > 0.0 ? OnsetKind::flutter : OnsetKind::divergence;
    return OnsetKind::unknown;
}

namespace {

// Whether a sample's decay rate describes the small-amplitude response: a diverged run's fit
// describes its nonlinear runaway and is not used in the estimate.
bool usable(const FlutterSample& s) {
    return s.status == model::CaseStatus::completed && std::isfinite(s.decay_rate);
}

// Zero of the decay rate near the bracket (samples[hi - 1], samples[hi]): of the parabola
// through the three usable samples nearest the bracket (two below and the unstable end, or
// three below when that end is not usable) when that zero lies in the bracket, else of the
// line through the two nearest. nullopt when fewer than two are usable.
std::optional<double> onset_estimate(const std::vector<FlutterSample>& samples, std::size_t hi) {
    std::vector<const FlutterSample*> near;
    if (usable(samples[hi])) near.push_back(&samples[hi]);
    for (std::size_t i = hi; i-- > 0 && near.size() < 3;)
        if (usable(samples[i])) near.push_back(&samples[i]);
    const double lo_u = samples[hi - 1].speed, hi_u = samples[hi].speed;
    const auto in_bracket = [&](double u) { return std::isfinite(u) && u >= lo_u && u <= hi_u; };
    if (near.size() < 2) return std::nullopt;
    const double x0 = near[0]->speed, y0 = near[0]->decay_rate;
    const double x1 = near[1]->speed, y1 = near[1]->decay_rate;
    if (near.size() == 3) { // Newton form: y = y0 + d01 (x - x0) + d012 (x - x0)(x - x1)
        const double x2 = near[2]->speed, y2 = near[2]->decay_rate;
        const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
        const double c2 = (d12 - d01) / (x2 - x0);
        const double c1 = d01 - c2 * (x0 + x1), c0 = y0 - x0 * (d01 - c2 * x1);
        if (std::abs(c2) > 0.0) {
            const double disc = c1 * c1 - 4.0 * c2 * c0;
            if (disc >= 0.0) {
                const double q = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
                for (const double r : {q / c2, c0 / q})
                    if (in_bracket(r)) return r;
            }
        }
    }
    if (y0 == y1) return std::nullopt;
    const double r = x0 - y0 * (x1 - x0) / (y1 - y0);
    if (in_bracket(r)) return r;
    return std::nullopt;
}

// The frequency at the onset estimate r.speed: linear in speed between the bracket's ends when
// both oscillate, the one that does otherwise; 0 for divergence.
void onset_frequency(const FlutterSample& low, const FlutterSample& high, FlutterBoundary& r) {
    if (r.kind == OnsetKind::divergence) {
        r.frequency_hz = 0.0;
        return;
    }
    const bool fl = std::isfinite(low.frequency_hz) && low.frequency_hz > 0.0;
    const bool fh = std::isfinite(high.frequency_hz) && high.frequency_hz > 0.0;
    if (fl && fh) {
        const double w = (r.speed - low.speed) / (high.speed - low.speed);
        r.frequency_hz = (1.0 - w) * low.frequency_hz + w * high.frequency_hz;
        r.frequency_uncertainty = std::max(std::abs(r.frequency_hz - low.frequency_hz),
                                           std::abs(high.frequency_hz - r.frequency_hz));
    } else if (fh || fl) {
        r.frequency_hz = fh ? high.frequency_hz : low.frequency_hz;
    }
}

} // namespace

FlutterPointSearch::FlutterPointSearch(const FlutterSettings& settings) : m_settings(settings) {
    update();
}

std::vector<double> FlutterPointSearch::next_speeds() const {
    return done() ? std::vector<double>{} : m_next;
}

void FlutterPointSearch::add(std::span<const FlutterSample> samples) {
    m_width = std::isfinite(m_result.speed_low) && std::isfinite(m_result.speed_high)
                  ? m_result.speed_high - m_result.speed_low
                  : std::numeric_limits<double>::infinity();
    m_samples.insert(m_samples.end(), samples.begin(), samples.end());
    std::stable_sort(
        m_samples.begin(), m_samples.end(),
        [](const FlutterSample& a, const FlutterSample& b) { return a.speed < b.speed; });
    update();
}

void FlutterPointSearch::update() {
    FlutterBoundary& r = m_result;
    const FlutterSettings& set = m_settings;
    r = FlutterBoundary{};
    r.evaluations = m_samples.size();
    m_next.clear();
    if (m_samples.empty()) {
        m_next = linspace(set.speed_min, set.speed_max, static_cast<std::int64_t>(set.scan));
        return;
    }
    for (const FlutterSample& s : m_samples)
        if (s.status == model::CaseStatus::failed || s.status == model::CaseStatus::interrupted) {
            r.status = FlutterStatus::failed;
            r.message = fmt::format(
                "the evaluation at u_inf = {:.6g} m/s {}: {}", s.speed,
                s.status == model::CaseStatus::failed ? "failed" : "was interrupted", s.message);
            return;
        }
    const auto first_unstable = std::find_if(m_samples.begin(), m_samples.end(), is_unstable);
    if (first_unstable == m_samples.end()) {
        r.status = FlutterStatus::stable_in_range;
        r.speed_low = m_samples.back().speed;
        r.message = fmt::format("stable up to {:.6g} m/s, the top of the search range (least decay "
                                "rate there {:.4g} 1/s)",
                                r.speed_low, m_samples.back().decay_rate);
        return;
    }
    const FlutterSample& high = *first_unstable;
    r.kind = onset_kind(high);
    r.speed_high = high.speed;
    if (first_unstable == m_samples.begin()) {
        r.status = FlutterStatus::unstable_at_min;
        r.message =
            fmt::format("already unstable ({}) at {:.6g} m/s, the bottom of the search range",
                        to_string(r.kind), high.speed);
        return;
    }
    const FlutterSample& low = *(first_unstable - 1);
    r.speed_low = low.speed;
    const double width = high.speed - low.speed;
    double e = 0.5 * (low.speed + high.speed);
    if (const std::optional<double> z =
            onset_estimate(m_samples, static_cast<std::size_t>(first_unstable - m_samples.begin())))
        e = *z;
    e = std::clamp(e, low.speed, high.speed);
    r.speed = e;
    r.uncertainty = std::max(e - low.speed, high.speed - e);
    onset_frequency(low, high, r);
    const std::string bracket =
        fmt::format("{} between {:.6g} and {:.6g} m/s", to_string(r.kind), low.speed, high.speed);
    if (width <= set.tolerance * e) {
        r.status = FlutterStatus::found;
        r.message = fmt::format("onset {} ({} evaluations)", bracket, m_samples.size());
        return;
    }
    if (m_samples.size() >= set.max_evaluations) {
        r.status = FlutterStatus::unconverged;
        r.message = fmt::format("{} evaluations (flutter.max_evaluations) without reaching the "
                                "tolerance: onset {}",
                                m_samples.size(), bracket);
        return;
    }
    // Two speeds just either side of the estimate, inside the bracket.
    const double margin = 0.02 * width;
    const auto inside = [&](double u) { return u > low.speed + margin && u < high.speed - margin; };
    const double h = 0.4 * set.tolerance * e;
    if (m_samples.size() + 1 < set.max_evaluations) {
        for (const double u : {e - h, e + h})
            if (inside(u)) m_next.push_back(u);
    }
    if (m_next.empty()) m_next.push_back(inside(e) ? e : 0.5 * (low.speed + high.speed));
    r.message = "searching: " + bracket;
}

model::LinearReference point_linear_reference(const model::CaseSpec& spec) {
    try {
        if (const std::optional<model::LinearReference> r = model::linear_reference(spec))
            return *r;
    } catch (const std::exception&) {
        // no linear reference for this section: NaN
    }
    return {};
}

double onset_ratio(const FlutterBoundary& b, const model::LinearReference& linear) {
    if (b.status != FlutterStatus::found && b.status != FlutterStatus::unconverged) return k_nan;
    if (b.kind == OnsetKind::flutter) return b.speed / linear.flutter_speed_pk;
    if (b.kind == OnsetKind::divergence) return b.speed / linear.divergence_speed;
    return k_nan;
}

FlutterStudy::FlutterStudy(std::vector<model::CaseSpec> points, const FlutterSettings& settings)
    : m_points(std::move(points)), m_settings(settings),
      m_searches(m_points.size(), FlutterPointSearch(settings)) {}

std::vector<AdaptiveCase> FlutterStudy::next_round() {
    m_asked.clear();
    std::vector<AdaptiveCase> cases;
    for (std::size_t p = 0; p < m_points.size(); ++p)
        for (const double u : m_searches[p].next_speeds()) {
            m_asked.push_back({p, u});
            AdaptiveCase c{m_points[p], p, std::nullopt};
            c.spec.flow.u_inf = u;
            cases.push_back(std::move(c));
        }
    return cases;
}

void FlutterStudy::add_results(std::span<const CaseResult> rows) {
    std::vector<std::vector<FlutterSample>> by_point(m_points.size());
    for (std::size_t i = 0; i < rows.size() && i < m_asked.size(); ++i)
        by_point[m_asked[i].point].push_back(flutter_sample(rows[i], m_asked[i].speed));
    for (std::size_t p = 0; p < m_points.size(); ++p)
        if (!by_point[p].empty()) m_searches[p].add(by_point[p]);
}

std::vector<FlutterBoundary> FlutterStudy::boundaries() const {
    std::vector<FlutterBoundary> out;
    for (const FlutterPointSearch& s : m_searches) out.push_back(s.result());
    return out;
}

FlutterSearchReport search_flutter(std::size_t points, const FlutterSettings& settings,
                                   const FlutterRound& round) {
    FlutterStudy study(std::vector<model::CaseSpec>(points), settings);
    // The round's samples as the rows a case runner would give (flutter_sample reads them back).
    const RoundRunner runner = [&](std::span<const AdaptiveCase> cases, std::size_t) {
        std::vector<FlutterRequest> requests;
        for (const AdaptiveCase& c : cases) requests.push_back({c.group, c.spec.flow.u_inf});
        RoundRun run;
        const std::optional<std::vector<FlutterSample>> samples = round(requests);
        if (!samples || samples->size() != requests.size()) {
            run.interrupted = true;
            return run;
        }
        for (const FlutterSample& s : *samples) {
            CaseResult row;
            row.status = s.status;
            row.message = s.message;
            row.metrics.response_decay_rate = s.decay_rate;
            row.metrics.response_frequency_hz = s.frequency_hz;
            run.rows.emplace_back(std::move(row));
        }
        return run;
    };
    AdaptiveOptions options;
    options.max_rounds = study.max_rounds();
    const AdaptiveReport adaptive = run_adaptive(study, runner, options);
    FlutterSearchReport report;
    report.boundaries = study.boundaries();
    report.interrupted = adaptive.interrupted;
    report.rounds = adaptive.rounds;
    return report;
}

} // namespace wakesweep::study
