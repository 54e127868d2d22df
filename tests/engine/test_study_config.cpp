// io::parse_study_text / load_study: every sweep kind (counts, order, the values each case
// gets), ids stable across parses and across reordering of YAML keys, the resolved study
// (DIR/study.yaml) giving the same cases again, and the bad-study corpus in
// tests/engine/data/bad_studies, each file rejected at the position its header states.

#include "support/bad_input_corpus.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/doe.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace wakesweep;

namespace {

const fs::path k_data_dir = fs::path(WAKESWEEP_SOURCE_DIR) / "tests" / "engine" / "data";

const std::string k_base = R"(base:
  section: {sigma: 0.1, mu: 0.05}
  flow: {u_inf: 10.0}
  motion:
    type: aeroelastic
    initial: {alpha_deg: 5.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
)";

io::Study parse(const std::string& sweep) {
    return io::parse_study_text("study: {name: t, seed: 3}\n" + k_base + "sweep:\n" + sweep,
                                "t.yaml");
}

// The value of `key` in case `i`, from the resolved spec (canonical text).
std::string value(const io::Study& s, std::size_t i, const std::string& key) {
    for (const auto& [k, v] : io::flatten(s.cases.at(i).spec))
        if (k == key) return v;
    return "?";
}

std::multiset<std::string> ids(const io::Study& s) {
    std::multiset<std::string> out;
    for (const io::StudyCase& c : s.cases) out.insert(c.id);
    return out;
}

} // namespace

TEST_CASE("grid: cartesian product, the last key fastest", "[io][study_config]") {
    const io::Study s = parse("  grid:\n    flow.u_inf: {linspace: [5.0, 30.0, 6]}\n"
                              "    section.mu: [0.05, 0.1]\n");
    REQUIRE(s.cases.size() == 12);
    CHECK(s.swept_keys == std::vector<std::string>{"flow.u_inf", "section.mu"});
    for (std::size_t i = 0; i < 12; ++i) {
        CHECK(s.cases[i].index == i);
        CHECK(value(s, i, "flow.u_inf") ==
              std::vector<std::string>{"5.0", "10.0", "15.0", "20.0", "25.0", "30.0"}[i / 2]);
        CHECK(value(s, i, "section.mu") == (i % 2 == 0 ? "0.05" : "0.1"));
        CHECK(s.cases[i].swept ==
              std::vector<std::string>{value(s, i, "flow.u_inf"), value(s, i, "section.mu")});
        CHECK(s.cases[i].id.size() == 16);
    }
    const std::multiset<std::string> all = ids(s);
    CHECK(std::set<std::string>(all.begin(), all.end()).size() == 12); // all distinct
    // Not swept: the base value everywhere.
    CHECK(value(s, 7, "section.sigma") == "0.1");
    CHECK(s.cases[3].spec.motion.type == model::MotionType::aeroelastic);
    CHECK(s.name == "t");
    CHECK(s.seed == 3);
}

TEST_CASE("zip advances together, several zip groups multiply", "[io][study_config]") {
    const io::Study one = parse("  zip:\n    motion.initial.alpha_deg: [2.0, 5.0]\n"
                                "    section.equilibrium.alpha_deg: [2.0, 5.0]\n");
    REQUIRE(one.cases.size() == 2);
    CHECK(value(one, 1, "motion.initial.alpha_deg") == "5.0");
    CHECK(value(one, 1, "section.equilibrium.alpha_deg") == "5.0");

    const io::Study two =
        parse("  zip:\n    - {flow.u_inf: [5.0, 6.0, 7.0], flow.rho: [1.0, 1.1, 1.2]}\n"
              "    - {section.mu: [0.05, 0.1], section.sigma: [0.1, 0.2]}\n");
    REQUIRE(two.cases.size() == 6);
    CHECK(value(two, 0, "flow.u_inf") == "5.0");
    CHECK(value(two, 1, "section.mu") == "0.1");
    CHECK(value(two, 1, "section.sigma") == "0.2");
    CHECK(value(two, 5, "flow.rho") == "1.2");

    // grid then zip: the zip group is the faster factor.
    const io::Study mixed =
        parse("  grid: {flow.u_inf: [5.0, 6.0]}\n"
              "  zip: {section.mu: [0.05, 0.1, 0.2], section.sigma: [0.1, 0.2, 0.3]}\n");
    REQUIRE(mixed.cases.size() == 6);
    CHECK(value(mixed, 2, "flow.u_inf") == "5.0");
    CHECK(value(mixed, 2, "section.mu") == "0.2");
    CHECK(value(mixed, 3, "flow.u_inf") == "6.0");
}

TEST_CASE("list: explicit cases, possibly different keys", "[io][study_config]") {
    const io::Study s = parse("  list:\n    - {flow.u_inf: 12.0, section.mu: 0.1}\n"
                              "    - {flow.u_inf: 14.0}\n"
                              "    - {motion.free: [z]}\n");
    REQUIRE(s.cases.size() == 3);
    CHECK(s.swept_keys == std::vector<std::string>{"flow.u_inf", "section.mu", "motion.free"});
    CHECK(value(s, 0, "section.mu") == "0.1");
    CHECK(value(s, 1, "section.mu") == "0.05"); // from base
    CHECK(value(s, 2, "flow.u_inf") == "10.0");
    CHECK(value(s, 2, "motion.free") == "[z]");
    CHECK(s.cases[2].swept == std::vector<std::string>{"10.0", "0.05", "[z]"});
}

TEST_CASE("logspace in exponents, geomspace and range in values, ends included",
          "[io][study_config]") {
    const io::Study log = parse("  grid: {solver.vortex_core: {logspace: [-3, -1, 3]}}\n");
    REQUIRE(log.cases.size() == 3);
    CHECK(value(log, 0, "solver.vortex_core") == "0.001");
    CHECK(value(log, 2, "solver.vortex_core") == "0.1");
    const io::Study geo = parse("  grid: {solver.vortex_core: {geomspace: [0.001, 0.1, 3]}}\n");
    CHECK(value(geo, 1, "solver.vortex_core") == "0.01");
    CHECK(value(geo, 2, "solver.vortex_core") == "0.1");
    const io::Study r = parse("  grid: {flow.u_inf: {range: [5.0, 7.0, 0.5]}}\n");
    REQUIRE(r.cases.size() == 5); // 5, 5.5, 6, 6.5, 7: the stop is included
    CHECK(value(r, 4, "flow.u_inf") == "7.0");
    const io::Study ints = parse("  grid: {flow.u_inf: {range: [5, 9, 2]}}\n");
    REQUIRE(ints.cases.size() == 3);
    CHECK(value(ints, 2, "flow.u_inf") == "9.0");
}

TEST_CASE("lhs: samples within bounds, one per stratum, seed from study or lhs",
          "[io][study_config]") {
    const std::string sweep = "  lhs:\n    samples: 8\n    bounds:\n"
                              "      flow.u_inf: [5.0, 25.0]\n      section.mu: [0.02, 0.1]\n";
    const io::Study s = parse(sweep);
    REQUIRE(s.cases.size() == 8);
    std::set<int> strata_u, strata_mu;
    for (const io::StudyCase& c : s.cases) {
        const double u = c.spec.flow.u_inf;
        const double mu = c.spec.section.mu;
        CHECK(u >= 5.0);
        CHECK(u < 25.0);
        CHECK(mu >= 0.02);
        CHECK(mu < 0.1);
        strata_u.insert(static_cast<int>((u - 5.0) / 20.0 * 8.0));
        strata_mu.insert(static_cast<int>((mu - 0.02) / 0.08 * 8.0));
    }
    CHECK(strata_u.size() == 8);
    CHECK(strata_mu.size() == 8);
    // The study seed is the default; an explicit lhs seed changes the samples.
    CHECK(ids(parse(sweep)) == ids(s));
    CHECK(ids(parse("  lhs:\n    samples: 8\n    seed: 99\n    bounds:\n"
                    "      flow.u_inf: [5.0, 25.0]\n      section.mu: [0.02, 0.1]\n")) != ids(s));
    // Reordering the bounds changes nothing (streams are per key).
    const io::Study swapped =
        parse("  lhs:\n    samples: 8\n    bounds:\n"
              "      section.mu: [0.02, 0.1]\n      flow.u_inf: [5.0, 25.0]\n");
    for (std::size_t i = 0; i < 8; ++i) CHECK(swapped.cases[i].id == s.cases[i].id);
}

TEST_CASE("ids are stable across parses and across reordering of YAML keys", "[io][study_config]") {
    const std::string a =
        "study: {name: x}\n"
        "base:\n  flow: {u_inf: 10.0, rho: 1.2}\n  section: {mu: 0.05, sigma: 0.1}\n"
        "  solver: {dt: 5.0e-3, t_end: 0.05}\n"
        "sweep:\n  grid:\n    flow.u_inf: [5.0, 6.0]\n    section.mu: [0.05, 0.1]\n";
    const std::string b =
        "sweep:\n  grid:\n    section.mu: [0.05, 0.1]\n    flow.u_inf: [5.0, 6.0]\n"
        "base:\n  solver: {t_end: 0.05, dt: 5.0e-3}\n  section: {sigma: 0.1, mu: 0.05}\n"
        "  flow: {rho: 1.2, u_inf: 10.0}\n"
        "study: {name: x}\n";
    const io::Study s1 = io::parse_study_text(a, "a.yaml");
    const io::Study s2 = io::parse_study_text(a, "a.yaml");
    const io::Study s3 = io::parse_study_text(b, "b.yaml");
    REQUIRE(s1.cases.size() == 4);
    for (std::size_t i = 0; i < 4; ++i) CHECK(s1.cases[i].id == s2.cases[i].id);
    CHECK(ids(s3) == ids(s1));
    // The same case gets the same id whatever its position: (u, mu) -> id agree.
    std::map<std::string, std::string> by_values;
    for (const io::StudyCase& c : s1.cases)
        by_values[value(s1, c.index, "flow.u_inf") + "/" + value(s1, c.index, "section.mu")] = c.id;
    for (const io::StudyCase& c : s3.cases)
        CHECK(by_values.at(value(s3, c.index, "flow.u_inf") + "/" +
                           value(s3, c.index, "section.mu")) == c.id);
    // Equal values spelt differently are the same case ("5" and "5.0" for a real key).
    const io::Study spelt = io::parse_study_text(
        "base:\n  flow: {u_inf: 10.0, rho: 1.2}\n  section: {mu: 0.05, sigma: 0.1}\n"
        "  solver: {dt: 0.005, t_end: 5.0e-2}\n"
        "sweep:\n  list:\n    - {flow.u_inf: 5, section.mu: 5.0e-2}\n",
        "c.yaml");
    CHECK(spelt.cases[0].id == s1.cases[0].id);
    // Output cadence is not part of the id.
    const io::Study cadence = io::parse_study_text(
        "base:\n  flow: {u_inf: 10.0, rho: 1.2}\n  section: {mu: 0.05, sigma: 0.1}\n"
        "  solver: {dt: 0.005, t_end: 0.05, threads: 2}\n  output: {wake_every: 7}\n"
        "sweep:\n  list:\n    - {flow.u_inf: 5.0, section.mu: 0.05}\n",
        "d.yaml");
    CHECK(cadence.cases[0].id == s1.cases[0].id);
    // -0.0 and 0.0 are the same value, so the same case.
    const auto with_beta = [](const char* beta) {
        return io::parse_study_text(std::string("base: {flow: {beta_deg: ") + beta +
                                        "}}\nsweep: {list: [{flow.u_inf: 5.0}]}\n",
                                    "e.yaml")
            .cases[0]
            .id;
    };
    CHECK(with_beta("-0.0") == with_beta("0.0"));
    CHECK(with_beta("-0.5") != with_beta("0.5"));
}

TEST_CASE("the resolved study is a study file that gives the same cases", "[io][study_config]") {
    const io::Study s = parse(
        "  grid:\n    flow.u_inf: {linspace: [5.0, 30.0, 3]}\n"
        "  list:\n    - {section.mu: 0.05}\n    - {section.mu: 0.1, motion.free: [z, alpha]}\n"
        "  lhs: {samples: 2, bounds: {flow.rho: [1.0, 1.3]}}\n");
    REQUIRE(s.cases.size() == 12);
    CHECK(s.resolved_yaml.find("base:\n  section:\n    chord: 1.0\n") != std::string::npos);
    const io::Study again = io::parse_study_text(s.resolved_yaml, "study.yaml");
    REQUIRE(again.cases.size() == s.cases.size());
    for (std::size_t i = 0; i < s.cases.size(); ++i) CHECK(again.cases[i].id == s.cases[i].id);
    CHECK(again.name == s.name);
    CHECK(again.seed == s.seed);
    CHECK(again.resolved_yaml.substr(again.resolved_yaml.find("study:")) ==
          s.resolved_yaml.substr(s.resolved_yaml.find("study:")));
}

TEST_CASE("a study of ten thousand cases is expanded and validated quickly", "[io][study_config]") {
    // Every case is parsed from its own tree (to keep positions); this bounds that cost.
    const io::Study s = parse("  grid:\n    flow.u_inf: {linspace: [5.0, 30.0, 100]}\n"
                              "    section.mu: {linspace: [0.02, 0.2, 100]}\n");
    CHECK(s.cases.size() == 10000);
}

// The corpus (tests/support/bad_input_corpus.hpp): every file in tests/engine/data/bad_studies
// must be rejected at the position and with the message its header states.
TEST_CASE("every file of the bad-study corpus is rejected at the stated position",
          "[io][study_config]") {
    const std::vector<fs::path> files = testing::corpus_files(k_data_dir / "bad_studies");
    REQUIRE(files.size() >= 55);
    for (const fs::path& path : files) {
        INFO(path.filename().string());
        const testing::ExpectedError expected = testing::read_expected_error(path);
        try {
            io::load_study(path.string());
            FAIL("accepted a bad study file");
        } catch (const io::InputError& e) {
            testing::check_rejection(e, path, expected);
        }
    }
}

TEST_CASE("an unreadable or empty study file is an InputError without position",
          "[io][study_config]") {
    try {
        io::load_study((k_data_dir / "no_such_study.yaml").string());
        FAIL("no InputError");
    } catch (const io::InputError& e) {
        CHECK(e.line() == 0);
        CHECK(std::string(e.what()).find("cannot open the study file") != std::string::npos);
    }
    CHECK_THROWS_AS(io::parse_study_text("", "e.yaml"), io::InputError);
    CHECK_THROWS_AS(io::parse_study_text("# only a comment\n", "e.yaml"), io::InputError);
}

TEST_CASE("a flutter block: points from the sweep or the base alone, about alpha_e = 0",
          "[io][study_config][flutter]") {
    const std::string base = "base:\n"
                             "  section: {mu: 0.05}\n"
                             "  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}\n"
                             "  solver: {divergence: {max_alpha_deg: 30.0}}\n";
    // No sweep: one point, the base; defaults of the block.
    const io::Study one =
        io::parse_study_text(base + "flutter: {speed: {min: 20.0, max: 30.0}}\n", "one.yaml");
    REQUIRE(one.flutter);
    CHECK(one.cases.size() == 1);
    CHECK(one.flutter->speed_min == 20.0);
    CHECK(one.flutter->speed_max == 30.0);
    CHECK(one.flutter->tolerance == 0.01);
    CHECK(one.flutter->scan == 3);
    CHECK(one.flutter->max_evaluations == 12);
    CHECK(one.flutter->max_alpha_deg == 10.0);
    const model::CaseSpec& p = one.cases[0].spec;
    CHECK(p.section.equilibrium.alpha_deg == 0.0);    // about alpha_e = 0 unless set
    CHECK(p.solver.divergence.max_alpha_deg == 10.0); // the smaller guard
    CHECK(one.resolved_yaml.find("flutter:") != std::string::npos);
    // A set equilibrium is kept; a sweep gives the points.
    const io::Study two = io::parse_study_text(
        base + "sweep:\n  grid: {section.mu: [0.04, 0.06], section.equilibrium.alpha_deg: [1.0]}\n"
               "flutter: {speed: {min: 20.0, max: 30.0}, tolerance: 0.02, scan: 4, "
               "max_alpha_deg: 5.0}\n",
        "two.yaml");
    REQUIRE(two.cases.size() == 2);
    CHECK(two.cases[1].spec.section.equilibrium.alpha_deg == 1.0);
    CHECK(two.cases[1].spec.solver.divergence.max_alpha_deg == 5.0);
    CHECK(two.flutter->max_evaluations == 12);
    // The resolved study is a study file with the same points.
    const io::Study again = io::parse_study_text(two.resolved_yaml, "two.yaml");
    REQUIRE(again.flutter);
    CHECK(again.cases.size() == 2);
    CHECK(again.cases[1].id == two.cases[1].id);
    CHECK(again.flutter->scan == 4);
    // Evaluations: the point at one speed; the id changes with the speed, not with the index.
    const io::StudyCase e = io::flutter_evaluation(two, 1, 23.5, 7);
    CHECK(e.index == 7);
    CHECK(e.spec.flow.u_inf == 23.5);
    CHECK(e.spec.section.mu == 0.06);
    CHECK(io::flutter_evaluation(two, 1, 23.5, 0).id == e.id);
    CHECK(io::flutter_evaluation(two, 1, 23.6, 7).id != e.id);
    CHECK(io::flutter_evaluation(two, 0, 23.5, 7).id != e.id);
    CHECK(io::flutter_evaluation_keys(two) ==
          std::vector<std::string>{"section.mu", "section.equilibrium.alpha_deg", "flow.u_inf"});
    CHECK(e.swept == std::vector<std::string>{"0.06", "1.0", "23.5"});
}

namespace {

// what() of the InputError that parsing a study text (or, with `as_case`, a case text) throws.
std::string error_of(const std::string& text, bool as_case = false) {
    try {
        if (as_case)
            io::parse_case_text(text, "f.yaml");
        else
            io::parse_study_text(text, "f.yaml");
    } catch (const io::InputError& e) {
        return e.what();
    }
    return "(accepted)";
}

} // namespace

// Both file kinds read scalars, suggest keys and scan maps with one layer (src/io/
// yaml_scalars.hpp): the same mistake gives the same message in a case file and in a study.
TEST_CASE("case and study files share one scalar layer: types, suggestions, duplicates",
          "[io][study_config][config]") {
    struct Bad {
        std::string text;
        bool as_case;
        std::string where;   // "LINE:COL"
        std::string message; // substring of what()
    };
    const std::string flutter_base = "base: {motion: {type: aeroelastic, initial: {alpha_deg: "
                                     "0.5}}}\n";
    const std::vector<Bad> cases = {
        // Wrong types: quoted numbers, booleans, lists, out of range, not finite.
        {"flow: {u_inf: \"5\"}", true, "1:15",
         "flow.u_inf must be a number, got the quoted "
         "string '5'"},
        {flutter_base + "flutter: {speed: {min: \"5\", max: 9.0}}", false, "2:24",
         "flutter.speed.min must be a number, got the quoted string '5'"},
        {"flow: {u_inf: true}", true, "1:15", "flow.u_inf must be a number, got the boolean"},
        {flutter_base + "flutter: {speed: {min: yes, max: 9.0}}", false, "2:24",
         "flutter.speed.min must be a number, got the boolean 'yes'"},
        {"flow: {u_inf: 1e999}", true, "1:15", "flow.u_inf is out of the range of a double"},
        {flutter_base + "flutter: {speed: {min: 1.0, max: 1e999}}", false, "2:34",
         "flutter.speed.max is out of the range of a double, got '1e999'"},
        {"flow: {u_inf: -.Inf}", true, "1:15", "flow.u_inf must be finite, got '-.Inf'"},
        {"base: {}\nsweep: {grid: {flow.u_inf: {linspace: [1.0, .INF, 3]}}}", false, "2:45",
         "linspace of 'flow.u_inf': stop must be finite, got '.INF'"},
        {"solver: {threads: 99999999999}", true, "1:19",
         "solver.threads is out of the range of an int, got '99999999999'"},
        {"base: {}\nsweep: {lhs: {samples: 99999999999999999999, bounds: {section.mu: [0.1, "
         "0.2]}}}",
         false, "2:24", "lhs samples is out of the range of a 64-bit integer"},
        {"output: {wake_every: -1}", true, "1:22", "output.wake_every must be >= 0, got -1"},
        {"base: {}\nlimits: {max_steps: 0}\nsweep: {grid: {flow.u_inf: [1.0]}}", false, "2:21",
         "limits.max_steps must be >= 1, got 0"},
        {"output: {wake_every: +-1}", true, "1:22", "output.wake_every must be an integer"},
        // Unknown keys: one edit distance (optimal string alignment, case-blind) and one
        // allowance (1 edit up to 4 characters, 2 up to 8, then 3) in both.
        {"section: {chrod: 1.0}", true, "1:11",
         "unknown key 'section.chrod' (did you mean "
         "'chord'?)"},
        {"base: {}\nsweep: {lhs: {smaples: 4, bounds: {section.mu: [0.1, 0.2]}}}", false, "2:15",
         "unknown key 'smaples' in lhs (did you mean 'samples'?)"},
        {"study: {nmae: x}\nbase: {}\nsweep: {grid: {flow.u_inf: [1.0]}}", false, "1:9",
         "unknown key 'nmae' in study (did you mean 'name'?)"},
        {"study: {sd: 1}\nbase: {}\nsweep: {grid: {flow.u_inf: [1.0]}}", false, "1:9",
         "unknown key 'sd' in study; expected"}, // 2 edits from seed: too far for 2 letters
        // Duplicates and keys that are not scalars.
        {"flow: {u_inf: 1.0, u_inf: 2.0}", true, "1:20",
         "duplicate key 'flow.u_inf' (first given at 1:8)"},
        {"base: {}\nsweep: {grid: {flow.u_inf: [1.0], flow.u_inf: [2.0]}}", false, "2:35",
         "duplicate key 'flow.u_inf' in grid (first given at 2:16)"},
        {"flow: {[a]: 1.0}", true, "1:8", "a list used as a key in 'flow'"},
        {"base: {}\nsweep: {[a]: 1.0}", false, "2:9", "a list used as a key in sweep"},
        // A value that the sweep overrides is still checked by its key's rules.
        {"base: {flow: {u_inf: fast}}\nsweep: {grid: {flow.u_inf: [6.0]}}", false, "1:22",
         "flow.u_inf must be a number, got 'fast' (in base, where the sweep overrides it)"},
        {"base: {section: {mu: 0}}\nsweep: {grid: {section.mu: [0.05]}}", false, "1:22",
         "section.mu must be > 0, got 0 (in base, where the sweep overrides it)"},
    };
    for (const Bad& bad : cases) {
        INFO(bad.text);
        const std::string what = error_of(bad.text, bad.as_case);
        INFO(what);
        CHECK(what.rfind("f.yaml:" + bad.where + ": error: ", 0) == 0);
        CHECK(what.find(bad.message) != std::string::npos);
    }
    // Overridden values that are valid stay overridden.
    const io::Study s = io::parse_study_text(
        "base: {flow: {u_inf: 3.0}}\nsweep: {grid: {flow.u_inf: [6.0, 8.0]}}", "f.yaml");
    REQUIRE(s.cases.size() == 2);
    CHECK(s.cases[1].spec.flow.u_inf == 8.0);
}
