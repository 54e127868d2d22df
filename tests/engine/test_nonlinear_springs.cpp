// section.nonlinear (issue 12): keys, round trip, the linear.* attributes, and zero
// coefficients giving exactly today's results: the same case with and without an explicit
// all-zero `nonlinear:` block bit for bit, and against the histories blessed from main before
// the feature (tests/engine/data/blessed/linear_springs_main.csv, hex floats): bit for bit on
// the machine that blessed them, 1e-12 relative elsewhere (another ISA's kernel clone may
// round differently).
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/run_case.hpp"
#include "wakesweep/model/simulation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

using namespace wakesweep;

namespace {

const std::filesystem::path k_blessed =
    std::filesystem::path(WAKESWEEP_SOURCE_DIR) / "tests" / "engine" / "data" / "blessed";

struct AllSamples final : model::Observer {
    std::vector<std::vector<double>> rows; // time, Hx, Hz, alpha, Hx', Hz', alpha', Gamma_b, Fn, M
    void history(const model::HistorySample& s) override {
        rows.push_back(
            {s.time, s.Hx, s.Hz, s.alpha, s.Hx_dot, s.Hz_dot, s.alpha_dot, s.Gamma_b, s.Fn, s.M});
    }
    void wake(const model::WakeSnapshot&) override {}
};

AllSamples run(const model::CaseSpec& spec) {
    AllSamples out;
    model::Simulation sim(spec);
    REQUIRE(sim.run(out).status == model::CaseStatus::completed);
    return out;
}

std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

double attribute(const std::vector<std::pair<std::string, io::AttributeValue>>& attrs,
                 const std::string& name) {
    for (const auto& [key, value] : attrs)
        if (key == name) return std::get<double>(value);
    FAIL("no attribute " << name);
    return 0.0;
}

} // namespace

TEST_CASE("nonlinear springs: zero coefficients give bit-identical histories, also against "
          "main's blessed run",
          "[engine][nonlinear]") {
    const std::string text = read_text(k_blessed / "linear_springs_case.yaml");
    const model::CaseSpec plain = io::parse_case_text(text, "plain.yaml");
    const std::string zero_block =
        "section:\n  nonlinear:\n    alpha: {cubic: 0.0, quintic: 0.0, freeplay_deg: 0.0, "
        "offset_deg: 0.0}\n    z: {cubic: 0.0}\n";
    // the same case with an explicit all-zero block (the section map given twice is a
    // duplicate key: merge it into the section line instead)
    std::string with_zero = text;
    const std::string section_line =
        "section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}\n";
    REQUIRE(with_zero.find(section_line) != std::string::npos);
    with_zero.replace(with_zero.find(section_line), section_line.size(),
                      "section:\n  sigma: 0.1\n  mu: 0.05\n  f_x_hz: 12.5\n  f_z_hz: 2.5\n  "
                      "f_alpha_hz: 5.0\n" +
                          zero_block.substr(std::string("section:\n").size()));
    const model::CaseSpec zero = io::parse_case_text(with_zero, "zero.yaml");
    REQUIRE(io::canonical_parameters(zero) == io::canonical_parameters(plain));
    // zero nonlinear keys are not part of the identity (case ids as before the keys existed);
    // a nonzero one is
    for (const auto& kv : io::canonical_parameters(plain))
        CHECK(kv.first.rfind("section.nonlinear.", 0) != 0);
    model::CaseSpec cubic = plain;
    cubic.section.nonlinear.alpha.cubic = 1.0;
    CHECK(io::canonical_parameters(cubic).size() == io::canonical_parameters(plain).size() + 1);

    const AllSamples a = run(plain), b = run(zero);
    REQUIRE(a.rows.size() == b.rows.size());
    for (std::size_t i = 0; i < a.rows.size(); ++i) REQUIRE(a.rows[i] == b.rows[i]); // bitwise

    // main's run of the same file
    std::ifstream csv(k_blessed / "linear_springs_main.csv");
    std::string line;
    std::getline(csv, line); // provenance
    std::getline(csv, line); // header
    std::size_t n = 0, identical = 0;
    double worst = 0.0;
    while (std::getline(csv, line)) {
        std::stringstream ss(line);
        std::string cell;
        std::size_t j = 0;
        REQUIRE(n < a.rows.size());
        while (std::getline(ss, cell, ',')) {
            const double blessed = std::strtod(cell.c_str(), nullptr); // hex floats
            const double now = a.rows[n][j++];
            if (now == blessed) ++identical;
            worst = std::max(worst, std::abs(now - blessed) / std::max(std::abs(blessed), 1e-30));
        }
        REQUIRE(j == 10);
        ++n;
    }
    CHECK(n == a.rows.size());
    INFO(identical << " of " << 10 * n << " values identical; worst relative change " << worst);
    CHECK(worst < 1e-12);
    WARN("blessed linear-spring run from main: " << identical << " of " << 10 * n
                                                 << " values bit-identical");
}

TEST_CASE("nonlinear spring keys: schema order, round trip, linear.lco attributes",
          "[engine][nonlinear]") {
    for (const char* key : {"section.nonlinear.alpha.cubic", "section.nonlinear.alpha.quintic",
                            "section.nonlinear.alpha.freeplay_deg",
                            "section.nonlinear.alpha.offset_deg", "section.nonlinear.z.cubic"})
        CHECK(io::is_case_key(key));
    const model::CaseSpec c = io::parse_case_text(
        "motion: {type: aeroelastic}\nflow: {u_inf: 26.0}\n"
        "section:\n  equilibrium: {alpha_deg: 0.0}\n  nonlinear:\n"
        "    alpha: {cubic: 40.0, quintic: -2.5, freeplay_deg: 0.25, offset_deg: 0.1}\n"
        "    z: {cubic: 3.0}\n",
        "c.yaml");
    CHECK(c.section.nonlinear.alpha.cubic == 40.0);
    CHECK(c.section.nonlinear.alpha.quintic == -2.5);
    CHECK(c.section.nonlinear.alpha.freeplay_deg == 0.25);
    CHECK(c.section.nonlinear.alpha.offset_deg == 0.1);
    CHECK(c.section.nonlinear.z.cubic == 3.0);
    const model::CaseSpec back = io::parse_case_text(io::to_yaml(c), "back.yaml");
    CHECK(io::flatten(back) == io::flatten(c));

    // linear.lco_*: NaN for linear springs, the describing function's cycle for a cubic one
    model::CaseSpec lin = io::parse_case_text("motion: {type: aeroelastic}\nflow: {u_inf: 26.0}\n"
                                              "section: {equilibrium: {alpha_deg: 0.0}}\n",
                                              "lin.yaml");
    const auto attrs = io::linear_attributes(lin);
    CHECK(std::isnan(attribute(attrs, "linear.lco_amplitude_deg")));
    CHECK(std::isnan(attribute(attrs, "linear.lco_frequency_hz")));
    lin.section.nonlinear.alpha.cubic = 40.0;
    const auto cubic = io::linear_attributes(lin);
    CHECK(attribute(cubic, "linear.lco_amplitude_deg") == Approx(4.4244).epsilon(1e-3));
    CHECK(attribute(cubic, "linear.lco_frequency_hz") == Approx(3.8273).epsilon(1e-3));
}
