#pragma once
// The YAML scalar layer shared by the case-file and study-file parsers (private to io): which
// scalars are numbers, the strict number syntax (finite, decimal, no booleans, no quoted
// numbers), the canonical text of a double, the "did you mean" suggestion, and the scan of a
// map's keys (scalars, each once). One rule of each, so the two file kinds cannot drift.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wakesweep::io::detail {

// ASCII lower case.
std::string lower(std::string_view s);

// ---------------------------------------------------------------------------------------------
// Numbers
// ---------------------------------------------------------------------------------------------

// A scalar that may hold a number: plain in the text, built in code, or tagged !!float/!!int
// (a quoted '5' is a string).
bool number_tagged(const YAML::Node& node);

// A YAML 1.1 boolean (true, no, on, y, ... in any case): refused where a number is expected.
bool is_yaml_bool(std::string_view text);

// .inf/.nan (and inf, nan, infinity), any case, optionally signed.
bool is_non_finite_text(std::string_view text);

enum class NumberStatus { ok, not_a_number, not_finite, out_of_range };

// YAML 1.2 core-schema float syntax, strictly: optional sign, decimal digits, optional exponent;
// the non-finite spellings are recognised only to be rejected as not_finite.
NumberStatus parse_real(std::string_view text, double& value);

// Decimal integer syntax only: optional sign and digits.
NumberStatus parse_integer(std::string_view text, std::int64_t& value);

// Shortest text that reads back to the same double (fmt's "{}"), with a '.' always in the
// mantissa ("1.0", "1.0e-05", not "1", "1e-05") so that YAML 1.1 readers such as PyYAML see a
// float too (they need the dot), and an integral value still reads as a double.
std::string format_real(double value);

// The finite double a scalar node holds, or an InputError at the node naming `what`
// ("X must be a number, got ...", "X must be finite, got '.nan'", "X is out of the range of a
// double, ...") with `expected`. A null node is the caller's to report (its key has the position).
double finite_real(const YAML::Node& node, const std::string& file, std::string_view what,
                   const std::string& expected);

// The integers a key can hold, and their name in messages.
struct IntegerRange {
    std::int64_t lowest;
    std::int64_t highest;
    std::string_view name; // "an int"
};
inline constexpr IntegerRange k_int_range{std::numeric_limits<int>::min(),
                                          std::numeric_limits<int>::max(), "an int"};
inline constexpr IntegerRange k_int64_range{std::numeric_limits<std::int64_t>::min(),
                                            std::numeric_limits<std::int64_t>::max(),
                                            "a 64-bit integer"};

// The integer >= minimum a scalar node holds, or an InputError at the node ("X must be an
// integer, got ...", "X is out of the range of an int, got ...", "X must be >= MIN, got ..."),
// expected "an integer >= MIN".
std::int64_t bounded_integer(const YAML::Node& node, const std::string& file, std::string_view what,
                             std::int64_t minimum, const IntegerRange& range = k_int64_range);

// ---------------------------------------------------------------------------------------------
// Suggestions
// ---------------------------------------------------------------------------------------------

// Optimal-string-alignment distance (Levenshtein plus adjacent transposition), case-blind.
std::size_t edit_distance(std::string_view a, std::string_view b);

// How many edits still count as a typo of a word of this length.
std::size_t typo_allowance(std::size_t length);

// The candidate closest to `word` within `allowance` edits (a candidate that starts with a word
// of >= 3 characters counts as one edit away); the first in order on ties.
std::optional<std::string>
closest(std::string_view word, const std::vector<std::string>& candidates, std::size_t allowance);

// The same within typo_allowance(word.size()).
std::optional<std::string> closest(std::string_view word,
                                   const std::vector<std::string>& candidates);

// " (did you mean 'X'?)", or "" without a suggestion.
std::string did_you_mean(const std::optional<std::string>& suggestion);

// ---------------------------------------------------------------------------------------------
// Maps
// ---------------------------------------------------------------------------------------------

struct MapEntry {
    std::string name; // the key's text
    YAML::Node key;   // the key node (position of key errors and of a missing value)
    YAML::Node value; // the value node
};

// How a map is named in the messages of unique_entries.
struct MapContext {
    std::string where;    // the map ("grid", "'section'"); "" for the root of a case file
    std::string prefix;   // a key's name in messages is prefix.key; "" for the bare key
    std::string expected; // what a key should be (the valid keys)
};

// The pairs of a map in order, each key checked to be a scalar ("a list used as a key in
// WHERE") given once ("duplicate key 'NAME' in WHERE (first given at L:C)"; a key named with
// its prefix names its map already, so no "in WHERE" then).
std::vector<MapEntry> unique_entries(const YAML::Node& map, const std::string& file,
                                     const MapContext& context);

} // namespace wakesweep::io::detail
