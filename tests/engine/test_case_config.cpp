// Case-file configuration layer (io/config.hpp): parsing, defaults, canonical output, the
// schema helpers and the error messages (position and key) for a corpus of bad files.
// No numerics here: every comparison is exact (parsing and printing must not change a bit).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include "support/bad_input_corpus.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/input_error.hpp"
#include "wakesweep/model/case_spec.hpp"

namespace {

using wakesweep::io::InputError;
using wakesweep::model::CaseSpec;
namespace io = wakesweep::io;
namespace model = wakesweep::model;
namespace fs = std::filesystem;

const fs::path k_data_dir = fs::path(WAKESWEEP_SOURCE_DIR) / "tests" / "engine" / "data";

std::uint64_t bits(double x) {
    return std::bit_cast<std::uint64_t>(x);
}

// Bit-for-bit equality (tells -0.0 from 0.0), with a readable failure.
void check_same(double a, double b, const char* what) {
    INFO(what << ": " << a << " vs " << b);
    CHECK(bits(a) == bits(b));
}
void check_same(const std::optional<double>& a, const std::optional<double>& b, const char* what) {
    INFO(what);
    REQUIRE(a.has_value() == b.has_value());
    if (a) check_same(*a, *b, what);
}

// Every field of CaseSpec, written out independently of the schema table in config.cpp, so a
// field the table forgets fails the round-trip tests below.
void check_same(const CaseSpec& a, const CaseSpec& b) {
    check_same(a.section.chord, b.section.chord, "section.chord");
    check_same(a.section.sigma, b.section.sigma, "section.sigma");
    check_same(a.section.mu, b.section.mu, "section.mu");
    check_same(a.section.f_x_hz, b.section.f_x_hz, "section.f_x_hz");
    check_same(a.section.f_z_hz, b.section.f_z_hz, "section.f_z_hz");
    check_same(a.section.f_alpha_hz, b.section.f_alpha_hz, "section.f_alpha_hz");
    check_same(a.section.damping.x, b.section.damping.x, "section.damping.x");
    check_same(a.section.damping.z, b.section.damping.z, "section.damping.z");
    check_same(a.section.damping.alpha, b.section.damping.alpha, "section.damping.alpha");
    check_same(a.section.equilibrium.Hx, b.section.equilibrium.Hx, "section.equilibrium.Hx");
    check_same(a.section.equilibrium.Hz, b.section.equilibrium.Hz, "section.equilibrium.Hz");
    check_same(a.section.equilibrium.alpha_deg, b.section.equilibrium.alpha_deg,
               "section.equilibrium.alpha_deg");
    check_same(a.flow.u_inf, b.flow.u_inf, "flow.u_inf");
    check_same(a.flow.beta_deg, b.flow.beta_deg, "flow.beta_deg");
    check_same(a.flow.rho, b.flow.rho, "flow.rho");
    CHECK(a.motion.type == b.motion.type);
    CHECK(a.motion.free.x == b.motion.free.x);
    CHECK(a.motion.free.z == b.motion.free.z);
    CHECK(a.motion.free.alpha == b.motion.free.alpha);
    check_same(a.motion.initial.Hx, b.motion.initial.Hx, "motion.initial.Hx");
    check_same(a.motion.initial.Hz, b.motion.initial.Hz, "motion.initial.Hz");
    check_same(a.motion.initial.alpha_deg, b.motion.initial.alpha_deg, "motion.initial.alpha_deg");
    check_same(a.motion.initial.Hx_dot, b.motion.initial.Hx_dot, "motion.initial.Hx_dot");
    check_same(a.motion.initial.Hz_dot, b.motion.initial.Hz_dot, "motion.initial.Hz_dot");
    check_same(a.motion.initial.alpha_dot_deg, b.motion.initial.alpha_dot_deg,
               "motion.initial.alpha_dot_deg");
    check_same(a.motion.initial.Gamma_b, b.motion.initial.Gamma_b, "motion.initial.Gamma_b");
    check_same(a.motion.pitch.amplitude_deg, b.motion.pitch.amplitude_deg,
               "motion.pitch.amplitude_deg");
    check_same(a.motion.pitch.frequency_hz, b.motion.pitch.frequency_hz,
               "motion.pitch.frequency_hz");
    check_same(a.motion.pitch.phase_deg, b.motion.pitch.phase_deg, "motion.pitch.phase_deg");
    check_same(a.motion.plunge.amplitude, b.motion.plunge.amplitude, "motion.plunge.amplitude");
    check_same(a.motion.plunge.frequency_hz, b.motion.plunge.frequency_hz,
               "motion.plunge.frequency_hz");
    check_same(a.motion.plunge.phase_deg, b.motion.plunge.phase_deg, "motion.plunge.phase_deg");
    check_same(a.solver.dt, b.solver.dt, "solver.dt");
    check_same(a.solver.t_end, b.solver.t_end, "solver.t_end");
    CHECK(a.solver.wake == b.solver.wake);
    check_same(a.solver.vortex_core, b.solver.vortex_core, "solver.vortex_core");
    CHECK(a.solver.shedding == b.solver.shedding);
    check_same(a.solver.shed_offset, b.solver.shed_offset, "solver.shed_offset");
    check_same(a.solver.divergence.max_alpha_deg, b.solver.divergence.max_alpha_deg,
               "solver.divergence.max_alpha_deg");
    check_same(a.solver.divergence.max_H, b.solver.divergence.max_H, "solver.divergence.max_H");
    CHECK(a.solver.kernel == b.solver.kernel);
    check_same(a.solver.fmm_tolerance, b.solver.fmm_tolerance, "solver.fmm_tolerance");
    check_same(a.solver.far_wake.distance, b.solver.far_wake.distance, "solver.far_wake.distance");
    check_same(a.solver.far_wake.spacing, b.solver.far_wake.spacing, "solver.far_wake.spacing");
    CHECK(a.solver.far_wake.skip == b.solver.far_wake.skip);
    CHECK(a.solver.far_wake.max_vortices == b.solver.far_wake.max_vortices);
    CHECK(a.solver.threads == b.solver.threads);
    CHECK(a.gust.type == b.gust.type);
    check_same(a.gust.amplitude, b.gust.amplitude, "gust.amplitude");
    check_same(a.gust.length, b.gust.length, "gust.length");
    check_same(a.gust.front, b.gust.front, "gust.front");
    CHECK(a.output.history_every == b.output.history_every);
    CHECK(a.output.wake_every == b.output.wake_every);
}

// The struct that tests/engine/data/cases/full_case.yaml describes (every field non-default).
CaseSpec full_case() {
    CaseSpec c;
    c.section.chord = 0.5;
    c.section.sigma = 0.2;
    c.section.mu = 0.025;
    c.section.f_x_hz = 10.0;
    c.section.f_z_hz = 2.0;
    c.section.f_alpha_hz = 4.5;
    c.section.damping = {0.01, 0.02, 0.03};
    c.section.equilibrium.Hx = 0.001;
    c.section.equilibrium.Hz = -0.002;
    c.section.equilibrium.alpha_deg = 4.0;
    c.flow.u_inf = 10.0;
    c.flow.beta_deg = -2.5;
    c.flow.rho = 1.0;
    c.motion.type = model::MotionType::aeroelastic;
    c.motion.free = {false, true, true};
    c.motion.initial = {0.1, -0.1, 6.0, 0.5, -0.25, 3.0, 0.125};
    c.motion.pitch = {2.0, 1.5, 90.0};
    c.motion.plunge = {0.05, 3.0, -45.0};
    c.solver.dt = 5.0e-4;
    c.solver.t_end = 2.0;
    c.solver.wake = model::WakeModel::flat;
    c.solver.vortex_core = 0.01;
    c.solver.shedding = model::SheddingScheme::fixed_position;
    c.solver.shed_offset = 0.05;
    c.solver.divergence = {45.0, 2.5};
    c.solver.kernel = model::KernelKind::reference;
    c.solver.fmm_tolerance = 1.0e-8;
    c.solver.threads = 2;
    c.solver.far_wake = {8.0, 0.2, 1, 40};
    c.gust = {model::GustType::harmonic, 0.3, 4.5, 1.25};
    c.output.history_every = 5;
    c.output.wake_every = 0;
    return c;
}

CaseSpec parse(const std::string& text) {
    return io::parse_case_text(text, "test.yaml");
}

// The message of the InputError that parsing `text` throws (fails the test if none).
std::string error_of(const std::string& text) {
    try {
        parse(text);
    } catch (const InputError& e) {
        return e.what();
    }
    FAIL("no InputError for:\n" << text);
    return {};
}

} // namespace

TEST_CASE("a full case file parses to the expected struct", "[io][config]") {
    const CaseSpec c = io::load_case_file((k_data_dir / "cases" / "full_case.yaml").string());
    check_same(c, full_case());
}

TEST_CASE("every key is optional and defaults to the struct default", "[io][config]") {
    const CaseSpec defaults;
    SECTION("empty text, comment only, empty map") {
        check_same(parse(""), defaults);
        check_same(parse("# nothing here\n"), defaults);
        check_same(parse("{}"), defaults);
    }
    SECTION("groups without a value are empty groups") {
        check_same(parse("section:\nsolver:\n  divergence:\n"), defaults);
    }
    SECTION("a key given changes that field only") {
        CaseSpec expected;
        expected.section.chord = 2.0;
        expected.solver.shed_offset = 0.1;
        check_same(parse("section: {chord: 2}\nsolver: {shed_offset: 0.1}\n"), expected);
    }
    SECTION("null for an optional key means not set") {
        const CaseSpec c = parse("solver: {shed_offset: null}\nsection:\n  equilibrium:\n"
                                 "    Hx: ~\n    Hz:\n    alpha_deg: 3\n");
        CHECK_FALSE(c.solver.shed_offset.has_value());
        CHECK_FALSE(c.section.equilibrium.Hx.has_value());
        CHECK_FALSE(c.section.equilibrium.Hz.has_value());
        REQUIRE(c.section.equilibrium.alpha_deg.has_value());
        CHECK(*c.section.equilibrium.alpha_deg == 3.0);
    }
}

TEST_CASE("scalar syntax accepted for numbers, names and lists", "[io][config]") {
    CHECK(parse("section: {chord: +1.5}").section.chord == 1.5);
    CHECK(parse("section: {chord: .5}").section.chord == 0.5);
    CHECK(parse("section: {chord: 2.}").section.chord == 2.0);
    CHECK(parse("section: {chord: 1E-2}").section.chord == 0.01);
    CHECK(parse("section: {chord: !!float 3}").section.chord == 3.0);
    CHECK(parse("solver: {threads: +3}").solver.threads == 3);
    CHECK(parse("output: {wake_every: 0}").output.wake_every == 0);
    // Enum values may be quoted: a name is a string either way.
    CHECK(parse("solver: {wake: \"flat\"}").solver.wake == model::WakeModel::flat);
    CHECK(parse("solver: {kernel: reference}").solver.kernel == model::KernelKind::reference);
    CHECK(parse("solver: {kernel: fmm}").solver.kernel == model::KernelKind::fmm);
    CHECK(parse("solver: {kernel: auto}").solver.kernel == model::KernelKind::automatic);
    CHECK(parse("solver: {shedding: fixed_position}").solver.shedding ==
          model::SheddingScheme::fixed_position);
    CHECK(parse("motion: {type: aeroelastic}").motion.type == model::MotionType::aeroelastic);
    const model::FreeDofs none = parse("motion: {free: []}").motion.free;
    CHECK_FALSE((none.x || none.z || none.alpha));
    const model::FreeDofs some = parse("motion:\n  free:\n    - alpha\n    - x\n").motion.free;
    CHECK((some.x && !some.z && some.alpha));
}

TEST_CASE("cross-key rules hold only where they apply", "[io][config]") {
    // A zero spring frequency is fine when that dof does not move or the motion is prescribed.
    CHECK_NOTHROW(parse("section: {f_z_hz: 0}\nmotion: {type: aeroelastic, free: [x, alpha]}"));
    CHECK_NOTHROW(parse("section: {f_z_hz: 0, f_alpha_hz: 0}\nmotion: {type: prescribed}"));
    CHECK_NOTHROW(parse("solver: {dt: 0.5, t_end: 0.5}")); // dt == t_end is one step
    // The rule is applied with defaults too: t_end alone below the default dt.
    const std::string e = error_of("solver:\n  t_end: 1.0e-4\n");
    CHECK(e.rfind("test.yaml:2:10: error: solver.dt must be <= solver.t_end", 0) == 0);
}

TEST_CASE("to_yaml of the default case is the canonical text", "[io][config]") {
    // Pinned on purpose: the canonical text is a file format (stored beside results).
    const std::string expected = "section:\n"
                                 "  chord: 1.0\n"
                                 "  sigma: 0.1\n"
                                 "  mu: 0.05\n"
                                 "  f_x_hz: 12.5\n"
                                 "  f_z_hz: 2.5\n"
                                 "  f_alpha_hz: 5.0\n"
                                 "  damping:\n"
                                 "    x: 0.0\n"
                                 "    z: 0.0\n"
                                 "    alpha: 0.0\n"
                                 "  equilibrium:\n"
                                 "    Hx: null\n"
                                 "    Hz: null\n"
                                 "    alpha_deg: null\n"
                                 "  nonlinear:\n"
                                 "    alpha:\n"
                                 "      cubic: 0.0\n"
                                 "      quintic: 0.0\n"
                                 "      freeplay_deg: 0.0\n"
                                 "      offset_deg: 0.0\n"
                                 "    z:\n"
                                 "      cubic: 0.0\n"
                                 "flow:\n"
                                 "  u_inf: 20.0\n"
                                 "  beta_deg: 0.0\n"
                                 "  rho: 1.225\n"
                                 "motion:\n"
                                 "  type: prescribed\n"
                                 "  free: [x, z, alpha]\n"
                                 "  initial:\n"
                                 "    Hx: 0.0\n"
                                 "    Hz: 0.0\n"
                                 "    alpha_deg: 0.0\n"
                                 "    Hx_dot: 0.0\n"
                                 "    Hz_dot: 0.0\n"
                                 "    alpha_dot_deg: 0.0\n"
                                 "    Gamma_b: 0.0\n"
                                 "  pitch:\n"
                                 "    amplitude_deg: 0.0\n"
                                 "    frequency_hz: 0.0\n"
                                 "    phase_deg: 0.0\n"
                                 "  plunge:\n"
                                 "    amplitude: 0.0\n"
                                 "    frequency_hz: 0.0\n"
                                 "    phase_deg: 0.0\n"
                                 "solver:\n"
                                 "  dt: 0.001\n"
                                 "  t_end: 1.0\n"
                                 "  wake: free\n"
                                 "  vortex_core: 0.0\n"
                                 "  shedding: stage_kutta\n"
                                 "  shed_offset: null\n"
                                 "  divergence:\n"
                                 "    max_alpha_deg: 60.0\n"
                                 "    max_H: 10.0\n"
                                 "  kernel: direct\n"
                                 "  fmm_tolerance: 1.0e-10\n"
                                 "  threads: 0\n"
                                 "  far_wake:\n"
                                 "    distance: 0.0\n"
                                 "    spacing: 0.1\n"
                                 "    skip: 2\n"
                                 "    max_vortices: 0\n"
                                 "output:\n"
                                 "  history_every: 1\n"
                                 "  wake_every: 100\n";
    CHECK(io::to_yaml(CaseSpec{}) == expected);
}

TEST_CASE("parse_case(to_yaml(s)) reproduces s bit for bit", "[io][config]") {
    SECTION("default and full cases") {
        for (const CaseSpec& s : {CaseSpec{}, full_case()}) {
            const std::string text = io::to_yaml(s);
            INFO(text);
            check_same(parse(text), s);
            CHECK(io::to_yaml(parse(text)) == text);
        }
    }
    SECTION("doubles that need all 17 digits, extremes, negative zero") {
        CaseSpec s = full_case();
        s.section.chord = 0.1 + 0.2;                                     // 0.30000000000000004
        s.section.sigma = 2.0 / 3.0;                                     // 0.6666666666666666
        s.flow.rho = 1.0e300;                                            // exponent form
        s.flow.beta_deg = -0.0;                                          // sign of zero survives
        s.motion.initial.Hx = std::numeric_limits<double>::denorm_min(); // 5e-324
        s.motion.initial.Hz = -std::numeric_limits<double>::max();
        s.motion.initial.Gamma_b = 1.0e16; // "1.0e+16"
        s.solver.dt = 1.0e-7;
        s.solver.shed_offset = std::nextafter(0.1, 1.0);
        s.section.equilibrium.Hz.reset();
        const std::string text = io::to_yaml(s);
        INFO(text);
        check_same(parse(text), s);
        CHECK(text.find("  chord: 0.30000000000000004\n") != std::string::npos);
        CHECK(text.find("  beta_deg: -0.0\n") != std::string::npos);
        CHECK(text.find("    Gamma_b: 1.0e+16\n") != std::string::npos);
    }
    SECTION("every subset of free degrees of freedom") {
        for (int mask = 0; mask < 8; ++mask) {
            CaseSpec s;
            s.motion.free = {(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
            check_same(parse(io::to_yaml(s)), s);
        }
    }
}

TEST_CASE("flatten, canonical_parameters and the key list agree with the schema", "[io][config]") {
    const io::Parameters flat = io::flatten(full_case());
    const std::vector<std::string>& keys = io::case_keys();
    // 17 section + 3 flow + 15 motion + 15 solver + 4 gust + 2 output keys (the schema in
    // config.hpp); a case without a gust flattens without the gust keys.
    REQUIRE(keys.size() == 56);
    CHECK(io::flatten(CaseSpec{}).size() == 52);
    REQUIRE(flat.size() == keys.size());
    for (std::size_t i = 0; i < keys.size(); ++i) CHECK(flat[i].first == keys[i]);
    CHECK(flat.front() == std::pair<std::string, std::string>{"section.chord", "0.5"});
    const auto value_of = [&](const std::string& key) {
        const auto it =
            std::find_if(flat.begin(), flat.end(), [&](const auto& kv) { return kv.first == key; });
        REQUIRE(it != flat.end());
        return it->second;
    };
    CHECK(value_of("motion.free") == "[z, alpha]");
    CHECK(value_of("motion.type") == "aeroelastic");
    CHECK(value_of("solver.dt") == "0.0005");
    CHECK(value_of("solver.shed_offset") == "0.05");
    CHECK(value_of("output.history_every") == "5");
    CHECK(io::flatten(CaseSpec{})[9].second == "null"); // section.equilibrium.Hx unset

    const io::Parameters canon = io::canonical_parameters(full_case());
    // without output.* and without the section.nonlinear.* keys at zero (full_case has none
    // set: the linear springs keep the ids from before those keys)
    io::Parameters expected_canon = flat;
    std::erase_if(expected_canon, [](const auto& kv) {
        return kv.first.rfind("output.", 0) == 0 ||
               (kv.first.rfind("section.nonlinear.", 0) == 0 && kv.second == "0.0");
    });
    REQUIRE(canon.size() == flat.size() - 2 - 5);
    CHECK(canon == expected_canon);
    CHECK(std::none_of(canon.begin(), canon.end(),
                       [](const auto& kv) { return kv.first.rfind("output.", 0) == 0; }));
    // Output cadence does not change the case identity; physics does.
    CaseSpec other = full_case();
    other.output.wake_every = 7;
    CHECK(io::canonical_parameters(other) == canon);
    other.section.chord = 0.25;
    CHECK(io::canonical_parameters(other) != canon);
    // The far wake's budget at 0 (the spacing law) is the case from before the key: not in the
    // id; a budget is.
    const auto has_budget = [](const CaseSpec& c) {
        const io::Parameters p = io::canonical_parameters(c);
        return std::any_of(p.begin(), p.end(), [](const auto& kv) {
            return kv.first == "solver.far_wake.max_vortices";
        });
    };
    CaseSpec law = full_case();
    law.solver.far_wake.max_vortices = 0;
    CHECK_FALSE(has_budget(law));
    CHECK(has_budget(full_case()));
}

TEST_CASE("is_case_key and closest_case_key", "[io][config]") {
    CHECK(io::is_case_key("section.chord"));
    CHECK(io::is_case_key("solver.divergence.max_H"));
    CHECK(io::is_case_key("motion.free"));
    CHECK_FALSE(io::is_case_key("solver"));            // a group, not a key
    CHECK_FALSE(io::is_case_key("solver.divergence")); // idem
    CHECK_FALSE(io::is_case_key("section.chrod"));
    CHECK_FALSE(io::is_case_key("Section.chord")); // keys are case-sensitive
    CHECK_FALSE(io::is_case_key(""));
    CHECK(io::closest_case_key("section.chrod") == "section.chord");
    CHECK(io::closest_case_key("flow.uinf") == "flow.u_inf");
    CHECK(io::closest_case_key("section.dt") == "solver.dt");
    CHECK(io::closest_case_key("motion.alpha_deg") == "motion.initial.alpha_deg");
    CHECK_FALSE(io::closest_case_key("section.xyz").has_value());
}

TEST_CASE("apply_override sets dotted keys in a case tree", "[io][config]") {
    SECTION("existing key, new key in a new group, group without a value") {
        YAML::Node base = YAML::Load("section:\n  chord: 1.0\nsolver:\n  divergence:\n");
        io::apply_override(base, "section.chord", YAML::Node(2.5));
        io::apply_override(base, "flow.u_inf", YAML::Load("12"));
        io::apply_override(base, "solver.divergence.max_H", YAML::Load("3"));
        io::apply_override(base, "motion.free", YAML::Load("[alpha]"));
        const CaseSpec c = io::parse_case(base, "study.yaml");
        CHECK(c.section.chord == 2.5);
        CHECK(c.flow.u_inf == 12.0);
        CHECK(c.solver.divergence.max_H == 3.0);
        CHECK((!c.motion.free.x && !c.motion.free.z && c.motion.free.alpha));
        CHECK(base["section"].size() == 1); // replaced, not appended
    }
    SECTION("a null base becomes a map") {
        YAML::Node base;
        io::apply_override(base, "output.wake_every", YAML::Load("0"));
        CHECK(io::parse_case(base, "study.yaml").output.wake_every == 0);
    }
    SECTION("the value keeps its position: errors point into the file it came from") {
        const YAML::Node study = YAML::Load("sweep:\n  section.chord: [0.5, -1]\n");
        YAML::Node base = YAML::Load("flow: {u_inf: 10}\n");
        io::apply_override(base, "section.chord", study["sweep"]["section.chord"][1]);
        try {
            io::parse_case(base, "study.yaml");
            FAIL("no InputError");
        } catch (const InputError& e) {
            CHECK(std::string(e.what()).rfind("study.yaml:2:24: error: section.chord must be > 0, "
                                              "got -1",
                                              0) == 0);
        }
    }
    SECTION("errors") {
        YAML::Node base = YAML::Load("section: 3");
        CHECK_THROWS_AS(io::apply_override(base, "section.chord", YAML::Load("1")),
                        std::invalid_argument);
        CHECK_THROWS_AS(io::apply_override(base, "flow..rho", YAML::Load("1")),
                        std::invalid_argument);
        CHECK_THROWS_AS(io::apply_override(base, "flow.rho", YAML::Node(YAML::NodeType::Undefined)),
                        std::invalid_argument);
    }
    SECTION("a bad override value has no position in the message") {
        YAML::Node base = YAML::Load("flow: {u_inf: 10}");
        io::apply_override(base, "section.chord", YAML::Node(-1.0));
        try {
            io::parse_case(base, "study.yaml");
            FAIL("no InputError");
        } catch (const InputError& e) {
            CHECK(std::string(e.what()) == "study.yaml: error: section.chord must be > 0, got "
                                           "-1; expected a finite number > 0");
            CHECK(e.line() == 0);
            CHECK(e.column() == 0);
        }
    }
}

TEST_CASE("InputError format and fields", "[io][config]") {
    const std::string file = (k_data_dir / "bad_cases" / "negative_chord.yaml").string();
    try {
        io::load_case_file(file);
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()) ==
              file +
                  ":4:10: error: section.chord must be > 0, got -1; expected a finite number > 0");
        CHECK(e.file() == file);
        CHECK(e.line() == 4);
        CHECK(e.column() == 10);
        CHECK(e.problem() == "section.chord must be > 0, got -1");
        CHECK(e.expected() == "a finite number > 0");
        const std::runtime_error& base = e; // catchable as a plain runtime_error
        CHECK(std::string(base.what()) == e.what());
    }
    try {
        io::load_case_file((k_data_dir / "no_such_case.yaml").string());
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK(e.line() == 0);
        CHECK(std::string(e.what()).find("error: cannot open the case file") != std::string::npos);
    }
}

TEST_CASE("yaml-cpp 0.7 keeps both pairs of a duplicated key", "[io][config]") {
    // The duplicate-key check iterates the pairs of each map; that works only because yaml-cpp
    // 0.7 keeps every pair (it does not drop or merge them). If an upgrade changes that, this
    // fails and the check must scan parser events instead.
    const YAML::Node n = YAML::Load("a: 1\nb: 2\na: 3\n");
    CHECK(n.size() == 3);
    CHECK(std::string(error_of("flow: {rho: 1, rho: 1}")).find("duplicate key 'flow.rho'") !=
          std::string::npos);
}

TEST_CASE("more rejected values (inline)", "[io][config]") {
    struct Bad {
        const char* text;
        const char* where;   // "LINE:COL"
        const char* message; // substring of what()
    };
    const std::vector<Bad> cases = {
        {"section: {chord: 1_000}", "1:18", "section.chord must be a number, got '1_000'"},
        {"section: {chord: 0x10}", "1:18", "section.chord must be a number, got '0x10'"},
        {"section: {chord: 1e999}", "1:18", "section.chord is out of the range of a double"},
        {"section: {chord: .NaN}", "1:18", "section.chord must be finite, got '.NaN'"},
        {"section: {chord: !!str 1}", "1:18", "section.chord must be a number, got '1'"},
        {"solver: {threads: 1e2}", "1:19", "solver.threads must be an integer, got '1e2'"},
        {"solver: {threads: \"2\"}", "1:19", "got the quoted string '2'"},
        {"solver: {threads: yes}", "1:19", "got the boolean 'yes'"},
        {"solver: {wake: Free}", "1:16", "did you mean 'free'?"},
        {"motion: {free: [x, [z]]}", "1:20", "motion.free entries must be names, got a list"},
        {"motion: {free: [x, alpa]}", "1:20", "unknown entry 'alpa' (did you mean 'alpha'?)"},
        {"[a, b]: 1", "1:1", "a list used as a key"},
        {"section: {damping: 0.1}", "1:20", "'section.damping' must be a map, got '0.1'"},
        {"solver:\n  shed_offset: -0.1", "2:16", "solver.shed_offset must be > 0, got -0.1"},
        {"solver:\n  divergence: {max_alpha_deg: -60}", "2:31",
         "solver.divergence.max_alpha_deg must be > 0, got -60"},
    };
    for (const Bad& bad : cases) {
        INFO(bad.text);
        const std::string what = error_of(bad.text);
        CHECK(what.rfind(std::string("test.yaml:") + bad.where + ": error: ", 0) == 0);
        CHECK(what.find(bad.message) != std::string::npos);
        CHECK(what.find("; expected ") != std::string::npos);
    }
}

// The corpus (tests/support/bad_input_corpus.hpp): every file in tests/engine/data/bad_cases
// must be rejected at the position and with the message its header states.
TEST_CASE("every file of the bad-case corpus is rejected at the stated position", "[io][config]") {
    const std::vector<fs::path> files = wakesweep::testing::corpus_files(k_data_dir / "bad_cases");
    REQUIRE(files.size() >= 45); // the corpus is there (one file per error kind)
    for (const fs::path& path : files) {
        INFO(path.filename().string());
        const wakesweep::testing::ExpectedError expected =
            wakesweep::testing::read_expected_error(path);
        try {
            io::load_case_file(path.string());
            FAIL("accepted a bad case file");
        } catch (const InputError& e) {
            wakesweep::testing::check_rejection(e, path, expected);
        }
    }
}
