#pragma once
// Design of experiments: the value generators of a sweep and the expansion of a design into
// cases. No YAML here: the input layer (io/study_config.hpp) reads the `sweep:` block into a
// Design whose settings refer to value nodes by number, and resolves each case itself.
//
// Expansion: a design is an ordered list of factors (one per `grid` key, one per `zip` group,
// one for `list`, one for `lhs`); the cases are the cartesian product of their levels, in
// row-major order: the FIRST factor varies slowest, the LAST fastest (like nested loops
// written in that order, or Python's itertools.product). Case k has level digits d_f with
//   k = sum_f d_f * prod_{g > f} n_g        (mixed radix, n_g = levels of factor g).
//
// Generators (every one is deterministic, platform-independent arithmetic):
//   linspace(a, b, n)   n values a + i (b - a)/(n - 1), both ends included, the last exactly b
//                       (numpy.linspace's formula: step = (b - a)/(n - 1), y_i = i*step + a)
//   logspace(a, b, n)   10^linspace(a, b, n): the ends are EXPONENTS (numpy.logspace)
//   geomspace(a, b, n)  a (b/a)^(i/(n-1)): the ends are VALUES, same sign, non-zero, both
//                       included exactly
//   range(a, b, s)      a, a + s, a + 2s, ... while not past b; b is included when it lies on
//                       the grid to within 1e-9 of a step (so range(0, 1, 0.1) has 11 values)
//   latin_hypercube     n samples per dimension, one in each of n equal strata, strata
//                       permuted by a seeded splitmix64 stream per dimension (below)

#include "wakesweep/study/case_id.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace wakesweep::study {

// ----- value generators (throw std::invalid_argument with a message on bad arguments) -----

// Largest number of values one generator may produce (a typo guard: 1e6 is a big sweep).
inline constexpr std::size_t k_max_generated = 1'000'000;

std::vector<double> linspace(double start, double stop, std::int64_t num);
std::vector<double> logspace(double start_exponent, double stop_exponent, std::int64_t num);
std::vector<double> geomspace(double start, double stop, std::int64_t num);
std::vector<double> range_values(double start, double stop, double step);
// Exact integer range, stop included when reached: range_integers(1, 10, 3) = {1, 4, 7, 10}.
std::vector<std::int64_t> range_integers(std::int64_t start, std::int64_t stop, std::int64_t step);

// splitmix64 (Steele, Lea & Flood 2014; the seeding generator of xoshiro): advances `state`
// by 0x9e3779b97f4a7c15 and returns the mixed value. Same sequence on every platform.
std::uint64_t splitmix64(std::uint64_t& state);
// A double uniform in [0, 1) from the top 53 bits of the next splitmix64 value.
double uniform01(std::uint64_t& state);
// Seed of the stream of LHS dimension `key` for seed `seed`: splitmix64-mixed seed XOR
// fnv1a_64(key). The stream depends on the key's name, not on its position, so reordering the
// bounds in the YAML changes no sample.
std::uint64_t lhs_stream_seed(std::uint64_t seed, std::string_view key);

// Latin hypercube on [0, 1)^d: result[dim][i] = (perm_dim[i] + u_dim,i) / samples, where
// perm_dim is a Fisher-Yates shuffle of 0..samples-1 drawn from the stream seeded with
// dim_seeds[dim] (j = next % (i + 1), i from samples-1 down to 1; modulo bias below
// samples / 2^64), and then u_dim,i = uniform01 from the same stream, i = 0..samples-1.
std::vector<std::vector<double>> latin_hypercube(std::size_t samples,
                                                 std::span<const std::uint64_t> dim_seeds);

// ----- designs -----

// One swept key set by a level, with the input layer's number for its value.
struct Setting {
    std::string key;       // dotted case key, e.g. "flow.u_inf"
    std::size_t value = 0; // index into the input layer's table of value nodes
};

// One level of a factor: the keys it sets together (one for a grid axis, several for a zip
// group, an lhs sample or a list entry).
struct Level {
    std::vector<Setting> settings;
};

enum class FactorKind { grid, zip, list, lhs };

struct Factor {
    FactorKind kind = FactorKind::grid;
    std::string label;         // for messages and plans: the grid key, "zip", "list", "lhs"
    std::vector<Level> levels; // at least one
};

struct Design {
    std::vector<Factor> factors; // in the order of the study file; the last varies fastest
};

// Largest study (a guard against a runaway product; 10 million cases).
inline constexpr std::size_t k_max_cases = 10'000'000;

// Product of the level counts; 0 for a design without factors. Throws std::length_error if it
// exceeds k_max_cases (or overflows), and std::invalid_argument for a factor without levels.
std::size_t case_count(const Design& design);
// Level digit of every factor for case `index` (row-major, last factor fastest).
std::vector<std::size_t> level_digits(const Design& design, std::size_t index);
// The settings of case `index`: those of its level of every factor, in factor order.
std::vector<Setting> case_settings(const Design& design, std::size_t index);
// All cases in order (case_settings for 0..case_count-1).
std::vector<std::vector<Setting>> expand(const Design& design);

const char* to_string(FactorKind kind);

} // namespace wakesweep::study
