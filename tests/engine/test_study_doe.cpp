// study::doe and study::case_id: the value generators (against numpy 1.24's linspace/logspace,
// whose formula they share, so bit for bit), the Latin hypercube (one sample per stratum,
// deterministic, independent of dimension order), the mixed-radix expansion order, and the
// case hash (FNV-1a 64 test vectors, canonical text pinned, key order irrelevant).

#include "wakesweep/study/case_id.hpp"
#include "wakesweep/study/doe.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <vector>

using namespace wakesweep;

TEST_CASE("linspace matches numpy.linspace bit for bit, ends included", "[study][doe]") {
    // numpy 1.24.2: np.linspace(0, 1, 11) and np.linspace(0.1, 0.7, 7), repr of each element.
    const std::vector<double> expected{
        0.0, 0.1, 0.2, 0.30000000000000004, 0.4, 0.5, 0.6000000000000001, 0.7000000000000001,
        0.8, 0.9, 1.0};
    CHECK(study::linspace(0.0, 1.0, 11) == expected);
    CHECK(study::linspace(0.1, 0.7, 7) == std::vector<double>{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7});
    CHECK(study::linspace(5.0, 30.0, 26).size() == 26);
    CHECK(study::linspace(5.0, 30.0, 26).back() == 30.0);
    CHECK(study::linspace(2.0, 9.0, 1) == std::vector<double>{2.0});
    CHECK(study::linspace(3.0, 1.0, 3) == std::vector<double>{3.0, 2.0, 1.0}); // decreasing ok
    CHECK_THROWS_AS(study::linspace(0.0, 1.0, 0), std::invalid_argument);
    CHECK_THROWS_AS(study::linspace(0.0, 1.0, -2), std::invalid_argument);
    CHECK_THROWS_AS(study::linspace(0.0, 1.0, 2'000'000), std::invalid_argument);
}

TEST_CASE("logspace takes exponents, geomspace takes values", "[study][doe]") {
    // 10^linspace with the C library's pow (glibc's is correctly rounded: 10^-1 = 0.1).
    // numpy 1.24.2 gives np.logspace(-3, 0, 4) = [0.001, 0.01, 0.09999999999999999, 1.0]: its
    // vectorised power is not correctly rounded, so agreement with numpy is to 1 ulp here.
    CHECK(study::logspace(-3.0, 0.0, 4) == std::vector<double>{0.001, 0.01, 0.1, 1.0});
    CHECK(study::logspace(-3.0, 0.0, 4)[2] == Approx(0.09999999999999999).epsilon(2e-16));
    const std::vector<double> g = study::geomspace(1.0, 1000.0, 4);
    REQUIRE(g.size() == 4);
    CHECK(g.front() == 1.0);
    CHECK(g.back() == 1000.0);                  // the ends exactly
    CHECK(g[1] == Approx(10.0).epsilon(1e-15)); // 1000^(1/3), one rounding of pow
    CHECK(g[2] == Approx(100.0).epsilon(1e-15));
    CHECK(study::geomspace(-1.0, -100.0, 3)[1] == Approx(-10.0).epsilon(1e-15));
    CHECK_THROWS_AS(study::geomspace(-1.0, 1.0, 3), std::invalid_argument);
    CHECK_THROWS_AS(study::geomspace(0.0, 1.0, 3), std::invalid_argument);
    CHECK_THROWS_AS(study::logspace(0.0, 400.0, 3), std::invalid_argument); // 1e400 overflows
}

TEST_CASE("range includes a stop on the grid, integers stay exact", "[study][doe]") {
    CHECK(study::range_values(0.0, 1.0, 0.1).size() == 11); // 1.0 is reached to 1e-9 of a step
    CHECK(study::range_values(0.0, 1.0, 0.1)[3] == 0.0 + 3 * 0.1);
    CHECK(study::range_values(0.0, 0.95, 0.1).size() == 10); // 0.95 is not on the grid
    CHECK(study::range_values(5.0, 1.0, -2.0) == std::vector<double>{5.0, 3.0, 1.0});
    CHECK(study::range_values(1.0, 1.0, 1.0) == std::vector<double>{1.0});
    CHECK_THROWS_AS(study::range_values(0.0, 1.0, 0.0), std::invalid_argument);
    CHECK_THROWS_AS(study::range_values(0.0, 1.0, -0.1), std::invalid_argument);
    CHECK(study::range_integers(1, 10, 3) == std::vector<std::int64_t>{1, 4, 7, 10});
    CHECK(study::range_integers(1, 9, 3) == std::vector<std::int64_t>{1, 4, 7});
    CHECK(study::range_integers(10, 1, -4) == std::vector<std::int64_t>{10, 6, 2});
    CHECK_THROWS_AS(study::range_integers(1, 10, 0), std::invalid_argument);
    CHECK_THROWS_AS(study::range_integers(10, 1, 1), std::invalid_argument);
    CHECK_THROWS_AS(study::range_integers(INT64_MIN, INT64_MAX, 1), std::invalid_argument);
}

TEST_CASE("splitmix64 reproduces its published sequence", "[study][doe]") {
    // Reference outputs of splitmix64 seeded with 0 (Vigna's splitmix64.c; the first value is
    // also quoted in the xoshiro seeding notes): e220a8397b1dcdaf, 6e789e6aa1b965f4, ...
    std::uint64_t state = 0;
    CHECK(study::splitmix64(state) == 0xe220a8397b1dcdafULL);
    CHECK(study::splitmix64(state) == 0x6e789e6aa1b965f4ULL);
    CHECK(study::splitmix64(state) == 0x06c45d188009454fULL);
    std::uint64_t s2 = 42;
    const double u = study::uniform01(s2);
    CHECK(u >= 0.0);
    CHECK(u < 1.0);
}

TEST_CASE("latin hypercube: one sample per stratum, seeded, dimensions independent",
          "[study][doe]") {
    const std::size_t n = 17;
    const std::vector<std::uint64_t> seeds{study::lhs_stream_seed(7, "flow.u_inf"),
                                           study::lhs_stream_seed(7, "section.mu")};
    const auto a = study::latin_hypercube(n, seeds);
    REQUIRE(a.size() == 2);
    for (const auto& column : a) {
        REQUIRE(column.size() == n);
        std::set<std::size_t> strata;
        for (const double x : column) {
            REQUIRE(x >= 0.0);
            REQUIRE(x < 1.0);
            strata.insert(static_cast<std::size_t>(x * static_cast<double>(n)));
        }
        CHECK(strata.size() == n); // every stratum exactly once
    }
    CHECK(a[0] != a[1]);
    // Same seeds: same samples; each dimension's stream depends on its key, not its position.
    CHECK(study::latin_hypercube(n, seeds) == a);
    const std::vector<std::uint64_t> swapped{seeds[1], seeds[0]};
    const auto b = study::latin_hypercube(n, swapped);
    CHECK(b[0] == a[1]);
    CHECK(b[1] == a[0]);
    // Another study seed: other samples.
    const std::vector<std::uint64_t> other{study::lhs_stream_seed(8, "flow.u_inf")};
    CHECK(study::latin_hypercube(n, other)[0] != a[0]);
    CHECK_THROWS_AS(study::latin_hypercube(0, seeds), std::invalid_argument);
}

namespace {
study::Factor factor(const std::string& key, std::size_t levels, std::size_t first_value) {
    study::Factor f;
    f.label = key;
    for (std::size_t i = 0; i < levels; ++i)
        f.levels.push_back(study::Level{{study::Setting{key, first_value + i}}});
    return f;
}
} // namespace

TEST_CASE("expansion is row-major: the last factor varies fastest", "[study][doe]") {
    study::Design d;
    d.factors.push_back(factor("a", 2, 0));  // values 0, 1
    d.factors.push_back(factor("b", 3, 10)); // values 10, 11, 12
    REQUIRE(study::case_count(d) == 6);
    const auto cases = study::expand(d);
    REQUIRE(cases.size() == 6);
    const std::size_t expected[6][2] = {{0, 10}, {0, 11}, {0, 12}, {1, 10}, {1, 11}, {1, 12}};
    for (std::size_t k = 0; k < 6; ++k) {
        REQUIRE(cases[k].size() == 2);
        CHECK(cases[k][0].key == "a");
        CHECK(cases[k][0].value == expected[k][0]);
        CHECK(cases[k][1].value == expected[k][1]);
    }
    CHECK(study::level_digits(d, 5) == std::vector<std::size_t>{1, 2});
    CHECK_THROWS_AS(study::level_digits(d, 6), std::out_of_range);
    CHECK(study::case_count(study::Design{}) == 0);

    study::Design huge;
    for (int i = 0; i < 3; ++i) huge.factors.push_back(factor("k", 1000, 0));
    CHECK_THROWS_AS(study::case_count(huge), std::length_error);
    study::Design empty_factor;
    empty_factor.factors.push_back(study::Factor{});
    CHECK_THROWS_AS(study::case_count(empty_factor), std::invalid_argument);
}

TEST_CASE("case hash: FNV-1a 64 of the sorted canonical text", "[study][case_id]") {
    // FNV-1a 64 test vectors (Fowler, Noll, Vo; the IETF draft-eastlake-fnv appendix).
    CHECK(study::fnv1a_64("") == 0xcbf29ce484222325ULL);
    CHECK(study::fnv1a_64("a") == 0xaf63dc4c8601ec8cULL);
    CHECK(study::fnv1a_64("foobar") == 0x85944171f73967e8ULL);
    CHECK(study::hex64(0x00ab) == "00000000000000ab");

    const study::Parameters p{{"solver.dt", "0.001"},
                              {"flow.u_inf", "20.0"},
                              {"output.wake_every", "100"},
                              {"solver.threads", "4"}};
    // Pinned: changing the canonical text changes every id, which must be a decision.
    CHECK(study::canonical_text(p) == "wakesweep-case-v1\nflow.u_inf=20.0\nsolver.dt=0.001\n");
    CHECK(study::case_hash(p) ==
          study::hex64(study::fnv1a_64("wakesweep-case-v1\nflow.u_inf=20.0\nsolver.dt=0.001\n")));
    // Order, output cadence and kernel threads do not change the id; a value does.
    study::Parameters reordered{p[3], p[1], p[0], {"output.wake_every", "1"}};
    CHECK(study::case_hash(reordered) == study::case_hash(p));
    study::Parameters changed = p;
    changed[1].second = "20.5";
    CHECK(study::case_hash(changed) != study::case_hash(p));
    CHECK(study::case_hash(p).size() == 16);
    CHECK_FALSE(study::is_identity_key("output.history_every"));
    CHECK_FALSE(study::is_identity_key("solver.threads"));
    CHECK(study::is_identity_key("solver.dt"));
}
