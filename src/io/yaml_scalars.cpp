#include "yaml_scalars.hpp"

#include "yaml_messages.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <system_error>

namespace wakesweep::io::detail {

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return out;
}

// ---------------------------------------------------------------------------------------------
// Numbers
// ---------------------------------------------------------------------------------------------

bool number_tagged(const YAML::Node& node) {
    if (!node.IsScalar()) return false;
    const std::string& tag = node.Tag();
    return tag == "?" /* plain, from text */ || tag.empty() /* built in code */ ||
           tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

bool is_yaml_bool(std::string_view text) {
    static const std::set<std::string, std::less<>> k_bools{"true", "false", "yes", "no",
                                                            "on",   "off",   "y",   "n"};
    return k_bools.count(lower(text)) != 0;
}

bool is_non_finite_text(std::string_view text) {
    if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
    const std::string b = lower(text);
    return b == ".inf" || b == ".nan" || b == "inf" || b == "nan" || b == "infinity";
}

NumberStatus parse_real(std::string_view text, double& value) {
    if (is_non_finite_text(text)) return NumberStatus::not_finite;
    std::string_view body = text;
    if (!body.empty() && (body.front() == '+' || body.front() == '-')) body.remove_prefix(1);
    if (body.empty() ||
        !(std::isdigit(static_cast<unsigned char>(body.front())) || body.front() == '.'))
        return NumberStatus::not_a_number;
    std::string_view digits = text;
    if (digits.front() == '+') digits.remove_prefix(1); // from_chars takes '-' but not '+'
    const char* const last = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), last, value, std::chars_format::general);
    if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
    if (ec != std::errc() || ptr != last) return NumberStatus::not_a_number;
    return std::isfinite(value) ? NumberStatus::ok : NumberStatus::not_finite;
}

NumberStatus parse_integer(std::string_view text, std::int64_t& value) {
    std::string_view unsigned_part = text; // one sign at most: "+-1" is not an integer
    if (!unsigned_part.empty() && (unsigned_part.front() == '+' || unsigned_part.front() == '-'))
        unsigned_part.remove_prefix(1);
    std::string_view digits = text;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1); // from_chars: no '+'
    if (unsigned_part.empty() ||
        !std::all_of(unsigned_part.begin(), unsigned_part.end(),
                     [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)) != 0; }))
        return NumberStatus::not_a_number;
    const char* const last = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), last, value);
    if (ec == std::errc::result_out_of_range) return NumberStatus::out_of_range;
    if (ec != std::errc() || ptr != last) return NumberStatus::not_a_number;
    return NumberStatus::ok;
}

std::string format_real(double value) {
    std::string text = fmt::format("{}", value);
    if (!std::isfinite(value)) return text; // never parsed back: input rejects non-finite values
    const std::size_t exponent = text.find('e');
    if (text.substr(0, exponent).find('.') == std::string::npos)
        text.insert(exponent == std::string::npos ? text.size() : exponent, ".0");
    return text;
}

namespace {

// The text of a scalar that should be a number ("a number", "an integer"), or an error saying
// what it is instead.
const std::string& number_text(const YAML::Node& node, const std::string& file,
                               std::string_view what, const char* kind,
                               const std::string& expected) {
    if (!number_tagged(node))
        fail(file, node.Mark(), fmt::format("{} must be {}, got {}", what, kind, describe(node)),
             expected);
    if (is_yaml_bool(node.Scalar()))
        fail(file, node.Mark(),
             fmt::format("{} must be {}, got the boolean '{}'", what, kind, node.Scalar()),
             expected);
    return node.Scalar();
}

} // namespace

double finite_real(const YAML::Node& node, const std::string& file, std::string_view what,
                   const std::string& expected) {
    const std::string& text = number_text(node, file, what, "a number", expected);
    double value = 0.0;
    switch (parse_real(text, value)) {
    case NumberStatus::ok:
        break;
    case NumberStatus::not_a_number:
        fail(file, node.Mark(), fmt::format("{} must be a number, got '{}'", what, text), expected);
    case NumberStatus::not_finite:
        fail(file, node.Mark(), fmt::format("{} must be finite, got '{}'", what, text), expected);
    case NumberStatus::out_of_range:
        fail(file, node.Mark(),
             fmt::format("{} is out of the range of a double, got '{}'", what, text), expected);
    }
    return value;
}

std::int64_t bounded_integer(const YAML::Node& node, const std::string& file, std::string_view what,
                             std::int64_t minimum, const IntegerRange& range) {
    const std::string expected = fmt::format("an integer >= {}", minimum);
    const std::string& text = number_text(node, file, what, "an integer", expected);
    std::int64_t value = 0;
    NumberStatus status = parse_integer(text, value);
    if (status == NumberStatus::ok && (value < range.lowest || value > range.highest))
        status = NumberStatus::out_of_range;
    if (status == NumberStatus::not_a_number || status == NumberStatus::not_finite)
        fail(file, node.Mark(), fmt::format("{} must be an integer, got '{}'", what, text),
             expected);
    if (status == NumberStatus::out_of_range)
        fail(file, node.Mark(),
             fmt::format("{} is out of the range of {}, got '{}'", what, range.name, text),
             expected);
    if (value < minimum)
        fail(file, node.Mark(), fmt::format("{} must be >= {}, got {}", what, minimum, text),
             expected);
    return value;
}

// ---------------------------------------------------------------------------------------------
// Suggestions
// ---------------------------------------------------------------------------------------------

std::size_t edit_distance(std::string_view a_in, std::string_view b_in) {
    const std::string a = lower(a_in);
    const std::string b = lower(b_in);
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    }
    return d[a.size()][b.size()];
}

std::size_t typo_allowance(std::size_t length) {
    if (length <= 4) return 1;
    if (length <= 8) return 2;
    return 3;
}

std::optional<std::string>
closest(std::string_view word, const std::vector<std::string>& candidates, std::size_t allowance) {
    std::optional<std::string> best;
    std::size_t best_distance = allowance + 1;
    for (const std::string& candidate : candidates) {
        std::size_t dist = edit_distance(word, candidate);
        if (word.size() >= 3 && lower(candidate).rfind(lower(word), 0) == 0)
            dist = std::min<std::size_t>(dist, 1);
        if (dist < best_distance) {
            best_distance = dist;
            best = candidate;
        }
    }
    return best;
}

std::optional<std::string> closest(std::string_view word,
                                   const std::vector<std::string>& candidates) {
    return closest(word, candidates, typo_allowance(word.size()));
}

std::string did_you_mean(const std::optional<std::string>& suggestion) {
    return suggestion ? fmt::format(" (did you mean '{}'?)", *suggestion) : std::string();
}

// ---------------------------------------------------------------------------------------------
// Maps
// ---------------------------------------------------------------------------------------------

std::vector<MapEntry> unique_entries(const YAML::Node& map, const std::string& file,
                                     const MapContext& context) {
    const std::string in_where = context.where.empty() ? "" : " in " + context.where;
    std::vector<MapEntry> out;
    std::map<std::string, YAML::Mark> seen;
    for (const auto& pair : map) { // by value: it->first would refer into a temporary
        const YAML::Node key = pair.first;
        const YAML::Node value = pair.second;
        if (!key.IsScalar())
            fail(file, key.Mark(), fmt::format("{} used as a key{}", describe(key), in_where),
                 context.expected);
        const std::string& name = key.Scalar();
        if (const auto [first, inserted] = seen.emplace(name, key.Mark()); !inserted)
            fail(file, key.Mark(),
                 fmt::format("duplicate key '{}'{} (first given at {})",
                             context.prefix.empty() ? name : context.prefix + "." + name,
                             context.prefix.empty() ? in_where : "", position(first->second)),
                 "each key at most once in a map");
        out.push_back({name, key, value});
    }
    return out;
}

} // namespace wakesweep::io::detail
