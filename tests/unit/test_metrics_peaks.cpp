// Peak metrics of a case (study/metrics.hpp): q_peak_time, Fn_peak, Fn_peak_time, checked on
// synthetic histories whose peaks are known by construction (exact: the metric must pick the
// stored sample, so the comparison is to the bit).
#include "wakesweep/study/metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace wakesweep;

namespace {
// A decaying 2-Hz oscillation sampled at 1 ms for 2 s, and a load pulse peaking at t = 0.731 s.
study::Histories synthetic() {
    study::Histories h;
    for (int i = 0; i <= 2000; ++i) {
        const double t = 1e-3 * i;
        h.time.push_back(t);
        h.Hx.push_back(0.0);
        h.Hz.push_back(0.01 * std::exp(-t) * std::cos(4.0 * M_PI * t));
        h.alpha.push_back(-0.02 * std::exp(-0.5 * (t - 1.2) * (t - 1.2) / 0.01));
        h.Fn.push_back(5.0 - 40.0 * std::exp(-0.5 * (t - 0.731) * (t - 0.731) / 1e-3));
    }
    return h;
}
} // namespace

TEST_CASE("metrics: peak times and the peak normal load are those of the stored samples",
          "[unit][metrics]") {
    model::CaseSpec spec;
    spec.motion.type = model::MotionType::aeroelastic;
    const study::Histories h = synthetic();
    const study::Metrics m = study::compute_metrics(spec, h, model::LinearReference{});
    CHECK(m.Hz_peak == Approx(0.01).epsilon(1e-12)); // |Hz| largest at t = 0
    CHECK(m.Hz_peak_time == 0.0);
    CHECK(m.alpha_peak == Approx(0.02).epsilon(1e-12));
    CHECK(m.alpha_peak_time == Approx(1.2).margin(1e-12));
    CHECK(m.Fn_peak == Approx(35.0).epsilon(1e-12)); // |5 - 40| at the pulse's centre
    CHECK(m.Fn_peak_time == Approx(0.731).margin(1e-12));
}

TEST_CASE("metrics: a non-finite load gives NaN peak metrics, not a wrong number",
          "[unit][metrics]") {
    model::CaseSpec spec;
    study::Histories h = synthetic();
    h.Fn[1500] = std::numeric_limits<double>::quiet_NaN();
    const study::Metrics m = study::compute_metrics(spec, h, model::LinearReference{});
    CHECK(std::isnan(m.Fn_peak));
    CHECK(std::isnan(m.Fn_peak_time));
    h.Fn.clear(); // a history without loads: nothing to report
    const study::Metrics none = study::compute_metrics(spec, h, model::LinearReference{});
    CHECK(std::isnan(none.Fn_peak));
}
