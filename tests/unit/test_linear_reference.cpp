// model::LinearReference and study::Metrics: the one list of each (their visitors) and the
// values they carry.
#include "wakesweep/model/linear_reference.hpp"
#include "wakesweep/study/metrics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>

using namespace wakesweep;

TEST_CASE("linear reference: p and p-k of the paper section, none for a prescribed motion",
          "[unit][linear_reference]") {
    // The paper's section: flutter at 23.6385 m/s, 3.6191 Hz (p-k), divergence 24.8365 m/s
    // (model/flutter.hpp, tested against Hodges & Pierce in test_flutter.cpp). The exact p
    // method crosses zero damping at the same speed (p = ik there), to the root finders'
    // tolerance: 1e-4 relative.
    model::CaseSpec c;
    c.motion.type = model::MotionType::aeroelastic;
    const std::optional<model::LinearReference> r = model::linear_reference(c);
    REQUIRE(r);
    CHECK(r->flutter_speed_pk == Approx(23.6385).epsilon(1e-5));
    CHECK(r->flutter_frequency_hz_pk == Approx(3.6191).epsilon(1e-4));
    CHECK(r->flutter_speed_p == Approx(r->flutter_speed_pk).epsilon(1e-4));
    CHECK(r->flutter_frequency_hz_p == Approx(r->flutter_frequency_hz_pk).epsilon(1e-3));
    CHECK(r->divergence_speed == Approx(24.8365).epsilon(1e-5));
    CHECK(std::isnan(r->lco_amplitude_deg)); // linear springs: no limit cycle
    c.motion.type = model::MotionType::prescribed;
    CHECK_FALSE(model::linear_reference(c));
}

TEST_CASE("linear reference: the visitor names every field once", "[unit][linear_reference]") {
    // The fields are doubles and one bool (has_gust, padded to a double's size) that switches
    // the gust fields on: with it every double is named once, without it the gust's six are not.
    for (bool gust : {false, true}) {
        model::LinearReference r;
        r.has_gust = gust;
        std::set<std::string> names;
        double k = 0.0;
        model::visit_linear_reference(r, [&](const char* name, const char*, double& value) {
            CHECK(names.insert(name).second);
            value = ++k;
        });
        const std::size_t doubles = sizeof(model::LinearReference) / sizeof(double) - 1;
        CHECK(names.size() == (gust ? doubles : doubles - 6));
        CHECK(r.flutter_speed_p == 1.0);
        CHECK(r.lco_frequency_hz == 12.0);
        CHECK(gust == (r.gust_peak_alpha_time == 18.0));
    }
}

TEST_CASE("metrics: the visitor names every field once, in metric_info order", "[unit][metrics]") {
    study::Metrics m;
    std::set<std::string> names;
    std::size_t i = 0;
    study::visit_metrics(m, [&](const study::MetricInfo& info, double& value) {
        CHECK(names.insert(info.name).second);
        REQUIRE(i < study::metric_info().size());
        CHECK(std::string(study::metric_info()[i].name) == info.name);
        CHECK(std::isnan(value)); // a default Metrics is all undefined
        value = static_cast<double>(++i);
    });
    CHECK(i == study::metric_info().size());
    CHECK(i == sizeof(study::Metrics) / sizeof(double));
    CHECK(m.Hx_final == 1.0);
    CHECK(m.response_decay_rate == 16.0);
    CHECK(m.linear_divergence_speed == 20.0);
    CHECK(m.Fn_peak_time == static_cast<double>(i)); // the last in storage order
}
