#include "wakesweep/study/bifurcation.hpp"

#include "wakesweep/model/linear_reference.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

namespace wakesweep::study {

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();
constexpr double k_aperiodic_spread = 0.05; // cycle-to-cycle spread of a settled aperiodic state

// The first period estimate of a point: its linear flutter frequency (exact p method), else
// its uncoupled pitch frequency.
double reference_frequency(const model::CaseSpec& spec) {
    try {
        if (const std::optional<model::LinearReference> r = model::linear_reference(spec))
            if (std::isfinite(r->flutter_frequency_hz_p) && r->flutter_frequency_hz_p > 0.0)
                return r->flutter_frequency_hz_p;
    } catch (const std::exception&) {
        // no linear reference: the pitch frequency
    }
    return spec.section.f_alpha_hz > 0.0 ? spec.section.f_alpha_hz : 1.0;
}

void add(model::InitialSpec& to, const model::InitialSpec& d) {
    to.Hx += d.Hx;
    to.Hz += d.Hz;
    to.alpha_deg += d.alpha_deg;
    to.Hx_dot += d.Hx_dot;
    to.Hz_dot += d.Hz_dot;
    to.alpha_dot_deg += d.alpha_dot_deg;
    to.Gamma_b += d.Gamma_b;
}

} // namespace

const char* to_string(BifurcationDirection d) {
    switch (d) {
    case BifurcationDirection::up:
        return "up";
    case BifurcationDirection::down:
        return "down";
    case BifurcationDirection::up_down:
        return "up_down";
    }
    return "up_down";
}

const char* to_string(BifurcationStatus s) {
    switch (s) {
    case BifurcationStatus::pending:
        return "pending";
    case BifurcationStatus::decayed:
        return "decayed";
    case BifurcationStatus::lco:
        return "lco";
    case BifurcationStatus::diverged:
        return "diverged";
    case BifurcationStatus::not_settled:
        return "not_settled";
    case BifurcationStatus::aperiodic:
        return "aperiodic";
    case BifurcationStatus::failed:
        return "failed";
    }
    return "failed";
}

CycleMeasures cycle_measures(const Histories& h) {
    CycleMeasures m;
    const std::size_t n0 = std::min({h.time.size(), h.alpha.size(), h.Hz.size()});
    std::size_t n = 0; // finite prefix (a diverged run ends in non-finite samples)
    while (n < n0 && std::isfinite(h.time[n]) && std::isfinite(h.alpha[n]) &&
           std::isfinite(h.Hz[n]))
        ++n;
    if (n < 2) return m;
    constexpr double deg = 180.0 / std::numbers::pi;
    const auto [amin, amax] = std::minmax_element(h.alpha.begin(), h.alpha.begin() + n);
    const auto [zmin, zmax] = std::minmax_element(h.Hz.begin(), h.Hz.begin() + n);
    double asum = 0.0, zsum = 0.0;
    for (std::size_t i = 0; i < n; ++i) asum += h.alpha[i], zsum += h.Hz[i];
    const double amean = asum / static_cast<double>(n);
    m.alpha_amplitude_deg = 0.5 * (*amax - *amin) * deg;
    m.alpha_mean_deg = amean * deg;
    m.Hz_amplitude = 0.5 * (*zmax - *zmin);
    m.Hz_mean = zsum / static_cast<double>(n);
    // Upward crossings of alpha through its mean (linear interpolation), and each full cycle's
    // half peak-to-peak between them.
    std::vector<double> crossings;
    std::vector<std::size_t> at;
    for (std::size_t i = 1; i < n; ++i) {
        const double a = h.alpha[i - 1] - amean, b = h.alpha[i] - amean;
        if (a < 0.0 && b >= 0.0) {
            crossings.push_back(h.time[i - 1] + (h.time[i] - h.time[i - 1]) * (-a / (b - a)));
            at.push_back(i);
        }
    }
    if (crossings.size() >= 2) {
        m.frequency_hz =
            static_cast<double>(crossings.size() - 1) / (crossings.back() - crossings.front());
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t c = 1; c < at.size(); ++c) {
            const auto [cmin, cmax] =
                std::minmax_element(h.alpha.begin() + static_cast<std::ptrdiff_t>(at[c - 1]),
                                    h.alpha.begin() + static_cast<std::ptrdiff_t>(at[c]));
            const double half = 0.5 * (*cmax - *cmin) * deg;
            lo = std::min(lo, half);
            hi = std::max(hi, half);
        }
        if (m.alpha_amplitude_deg > 0.0) m.cycle_spread = (hi - lo) / m.alpha_amplitude_deg;
    }
    return m;
}

std::vector<double> to_values(const CycleMeasures& m) {
    return {m.alpha_amplitude_deg, m.alpha_mean_deg, m.Hz_amplitude, m.Hz_mean,
            m.frequency_hz,        m.cycle_spread};
}

CycleMeasures from_values(std::span<const double> v) {
    CycleMeasures m;
    const auto at = [&](std::size_t i) { return i < v.size() ? v[i] : k_nan; };
    m.alpha_amplitude_deg = at(0);
    m.alpha_mean_deg = at(1);
    m.Hz_amplitude = at(2);
    m.Hz_mean = at(3);
    m.frequency_hz = at(4);
    m.cycle_spread = at(5);
    return m;
}

BifurcationStepTime expected_step_time(const BifurcationSettings& settings,
                                       const model::CaseSpec& point) {
    const double segment = static_cast<double>(settings.cycles) / reference_frequency(point);
    return {std::min(2.0 * segment, settings.max_time), settings.max_time};
}

BifurcationStudy::BifurcationStudy(std::vector<std::vector<model::CaseSpec>> points,
                                   const BifurcationSettings& settings)
    : m_points(std::move(points)), m_settings(settings) {
    const std::size_t nv = m_settings.values.size();
    std::vector<std::size_t> up(nv);
    for (std::size_t v = 0; v < nv; ++v) up[v] = v;
    std::vector<std::size_t> down(up.rbegin(), up.rend());
    for (std::size_t p = 0; p < m_points.size(); ++p) {
        m_reference_hz.push_back(reference_frequency(m_points[p].front()));
        for (const std::string& name : branch_names()) {
            Branch b;
            b.point = p;
            b.order = name == "up" ? up : down;
            b.steps.resize(nv);
            for (std::size_t s = 0; s < nv; ++s)
                b.steps[s].parameter = m_settings.values[b.order[s]];
            b.frequency_hz = m_reference_hz[p];
            m_branches.push_back(std::move(b));
        }
    }
}

std::vector<std::string> BifurcationStudy::branch_names() const {
    switch (m_settings.direction) {
    case BifurcationDirection::up:
        return {"up"};
    case BifurcationDirection::down:
        return {"down"};
    case BifurcationDirection::up_down:
        break;
    }
    return {"up", "down"};
}

std::vector<AdaptiveCase> BifurcationStudy::next_round() {
    m_asked.clear();
    std::vector<AdaptiveCase> cases;
    for (std::size_t i = 0; i < m_branches.size(); ++i) {
        Branch& b = m_branches[i];
        if (b.done()) continue;
        AdaptiveCase c{m_points[b.point][b.order[b.step]], i, std::nullopt};
        model::CaseSpec& spec = c.spec;
        const double dt = spec.solver.dt;
        // One segment: `cycles` periods, at most what is left of max_time, in whole steps.
        const double left = m_settings.max_time - b.steps[b.step].settle_time;
        const double wanted =
            std::min(static_cast<double>(m_settings.cycles) / b.frequency_hz, left);
        b.segment_steps =
            std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(wanted / dt - 1e-9)));
        if (b.last) {
            c.restart_from = b.last;
        } else {
            add(spec.motion.initial, m_settings.perturbation);
            b.time_steps = 0;
        }
        spec.solver.t_end = static_cast<double>(b.time_steps + b.segment_steps) * dt;
        m_asked.push_back(i);
        cases.push_back(std::move(c));
    }
    return cases;
}

void BifurcationStudy::record(Branch& b, const CaseResult& row, std::size_t evaluation) {
    BifurcationStep& step = b.steps[b.step];
    const double dt = m_points[b.point][b.order[b.step]].solver.dt;
    ++step.segments;
    step.settle_time += static_cast<double>(b.segment_steps) * dt;
    step.evaluation = evaluation;
    step.message = row.message;
    step.measures = from_values(row.measures);
    const auto next_step = [&](bool continues) {
        if (continues) {
            b.last = evaluation;
            b.time_steps += b.segment_steps;
        } else {
            b.last.reset();
            b.time_steps = 0;
            b.frequency_hz = m_reference_hz[b.point];
        }
        b.previous_amplitude = k_nan;
        ++b.step;
    };
    if (row.status == model::CaseStatus::diverged || row.status == model::CaseStatus::failed) {
        step.status = row.status == model::CaseStatus::diverged ? BifurcationStatus::diverged
                                                                : BifurcationStatus::failed;
        next_step(false);
        return;
    }
    const CycleMeasures& m = step.measures;
    const double a = m.alpha_amplitude_deg, prev = b.previous_amplitude;
    if (std::isfinite(m.frequency_hz) && m.frequency_hz > 0.0) b.frequency_hz = m.frequency_hz;
    const double tol = m_settings.tolerance;
    if (std::isfinite(prev) && std::isfinite(a) && a < m_settings.floor_deg &&
        a <= prev * (1.0 + tol)) {
        step.status = BifurcationStatus::decayed;
        next_step(true);
        return;
    }
    if (std::isfinite(prev) && std::isfinite(a) && std::abs(a - prev) <= tol * a) {
        step.status = std::isfinite(m.cycle_spread) && m.cycle_spread > k_aperiodic_spread
                          ? BifurcationStatus::aperiodic
                          : BifurcationStatus::lco;
        next_step(true);
        return;
    }
    if (step.settle_time >= m_settings.max_time - 0.5 * dt) {
        step.status = BifurcationStatus::not_settled;
        next_step(true);
        return;
    }
    // Not yet: one more segment of this step from here.
    b.last = evaluation;
    b.time_steps += b.segment_steps;
    b.previous_amplitude = a;
}

void BifurcationStudy::add_results(std::span<const CaseResult> rows) {
    for (std::size_t i = 0; i < rows.size() && i < m_asked.size(); ++i)
        record(m_branches[m_asked[i]], rows[i], m_evaluations + i);
    m_evaluations += rows.size();
}

std::vector<std::vector<std::vector<BifurcationStep>>> BifurcationStudy::steps() const {
    const std::size_t nb = branch_names().size();
    std::vector<std::vector<std::vector<BifurcationStep>>> out(
        m_points.size(), std::vector<std::vector<BifurcationStep>>(nb));
    for (std::size_t i = 0; i < m_branches.size(); ++i)
        out[m_branches[i].point][i % nb] = m_branches[i].steps;
    return out;
}

std::size_t BifurcationStudy::max_rounds() const {
    // A segment lasts at least one time step, and at least `cycles` periods of the fastest
    // frequency measured; bounded by max_time / dt per step in any case.
    double dt = std::numeric_limits<double>::infinity();
    for (const auto& point : m_points)
        for (const model::CaseSpec& s : point) dt = std::min(dt, s.solver.dt);
    const double per_step = std::ceil(m_settings.max_time / dt) + 1.0;
    return static_cast<std::size_t>(per_step) * (m_settings.values.size() + 1);
}

} // namespace wakesweep::study
