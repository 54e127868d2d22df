#include "wakesweep/io/config.hpp"

#include "yaml_messages.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

namespace wakesweep::io {
namespace {

using model::CaseSpec;

// ---------------------------------------------------------------------------------------------
// Value rules
// ---------------------------------------------------------------------------------------------

// The admissible range of a real key (every real must be finite as well).
struct Bound {
    enum class Kind { any, greater, at_least };
    Kind kind = Kind::any;
    double limit = 0.0;
};
constexpr Bound k_any{};
constexpr Bound k_positive{Bound::Kind::greater, 0.0};
constexpr Bound k_non_negative{Bound::Kind::at_least, 0.0};

// Names of the enumerators, indexed by the enumerator's value (declaration order in
// model/case_spec.hpp). The YAML strings are exactly the C++ names.
constexpr std::array<std::string_view, 2> k_motion_type_names{"prescribed", "aeroelastic"};
constexpr std::array<std::string_view, 2> k_wake_names{"free", "flat"};
constexpr std::array<std::string_view, 2> k_shedding_names{"stage_kutta", "fixed_position"};
// KernelKind::automatic is spelt `auto` (a C++ keyword).
constexpr std::array<std::string_view, 4> k_kernel_names{"direct", "reference", "fmm", "auto"};
constexpr std::array<std::string_view, 4> k_gust_names{"none", "sharp_edged", "one_minus_cosine",
                                                       "harmonic"};
// motion.free entries, in canonical order.
constexpr std::array<std::string_view, 3> k_dof_names{"x", "z", "alpha"};

// ---------------------------------------------------------------------------------------------
// The schema: the one list of case keys, in schema (= canonical output) order, with each
// key's type (by the visitor method), its storage (whose initial value is the default) and
// its admissible values. Parsing, flatten/to_yaml and the key index are visitors of it.
//
// A visitor V provides
//   real(key, double&, Bound)                 a finite double within Bound
//   optional_real(key, std::optional<double>&, Bound)   same, or null = not set
//   integer(key, int&, int min)               an int >= min
//   choice(key, E&, names)                    an enum, spelt as its enumerator name
//   dofs(key, model::FreeDofs&)               a list of distinct entries of k_dof_names
// Cross-key rules (dt <= t_end, spring frequencies of free dofs) are in check_consistency().
// ---------------------------------------------------------------------------------------------
template <class V>
void visit_schema(CaseSpec& c, V& v) {
    model::SectionSpec& s = c.section;
    v.real("section.chord", s.chord, k_positive);
    v.real("section.sigma", s.sigma, k_positive);
    v.real("section.mu", s.mu, k_positive);
    v.real("section.f_x_hz", s.f_x_hz, k_non_negative);
    v.real("section.f_z_hz", s.f_z_hz, k_non_negative);
    v.real("section.f_alpha_hz", s.f_alpha_hz, k_non_negative);
    v.real("section.damping.x", s.damping.x, k_non_negative);
    v.real("section.damping.z", s.damping.z, k_non_negative);
    v.real("section.damping.alpha", s.damping.alpha, k_non_negative);
    v.optional_real("section.equilibrium.Hx", s.equilibrium.Hx, k_any);
    v.optional_real("section.equilibrium.Hz", s.equilibrium.Hz, k_any);
    v.optional_real("section.equilibrium.alpha_deg", s.equilibrium.alpha_deg, k_any);
    v.real("section.nonlinear.alpha.cubic", s.nonlinear.alpha.cubic, k_any);
    v.real("section.nonlinear.alpha.quintic", s.nonlinear.alpha.quintic, k_any);
    v.real("section.nonlinear.alpha.freeplay_deg", s.nonlinear.alpha.freeplay_deg, k_non_negative);
    v.real("section.nonlinear.alpha.offset_deg", s.nonlinear.alpha.offset_deg, k_any);
    v.real("section.nonlinear.z.cubic", s.nonlinear.z.cubic, k_any);

    model::FlowSpec& f = c.flow;
    v.real("flow.u_inf", f.u_inf, k_non_negative);
    v.real("flow.beta_deg", f.beta_deg, k_any);
    v.real("flow.rho", f.rho, k_positive);

    model::MotionSpec& m = c.motion;
    v.choice("motion.type", m.type, k_motion_type_names);
    v.dofs("motion.free", m.free);
    v.real("motion.initial.Hx", m.initial.Hx, k_any);
    v.real("motion.initial.Hz", m.initial.Hz, k_any);
    v.real("motion.initial.alpha_deg", m.initial.alpha_deg, k_any);
    v.real("motion.initial.Hx_dot", m.initial.Hx_dot, k_any);
    v.real("motion.initial.Hz_dot", m.initial.Hz_dot, k_any);
    v.real("motion.initial.alpha_dot_deg", m.initial.alpha_dot_deg, k_any);
    v.real("motion.initial.Gamma_b", m.initial.Gamma_b, k_any);
    v.real("motion.pitch.amplitude_deg", m.pitch.amplitude_deg, k_any);
    v.real("motion.pitch.frequency_hz", m.pitch.frequency_hz, k_non_negative);
    v.real("motion.pitch.phase_deg", m.pitch.phase_deg, k_any);
    v.real("motion.plunge.amplitude", m.plunge.amplitude, k_any);
    v.real("motion.plunge.frequency_hz", m.plunge.frequency_hz, k_non_negative);
    v.real("motion.plunge.phase_deg", m.plunge.phase_deg, k_any);

    model::SolverSpec& n = c.solver;
    v.real("solver.dt", n.dt, k_positive);
    v.real("solver.t_end", n.t_end, k_positive);
    v.choice("solver.wake", n.wake, k_wake_names);
    v.real("solver.vortex_core", n.vortex_core, k_non_negative);
    v.choice("solver.shedding", n.shedding, k_shedding_names);
    v.optional_real("solver.shed_offset", n.shed_offset, k_positive);
    v.real("solver.divergence.max_alpha_deg", n.divergence.max_alpha_deg, k_positive);
    v.real("solver.divergence.max_H", n.divergence.max_H, k_positive);
    v.choice("solver.kernel", n.kernel, k_kernel_names);
    v.real("solver.fmm_tolerance", n.fmm_tolerance, k_positive);
    v.integer("solver.threads", n.threads, 0);
    v.real("solver.far_wake.distance", n.far_wake.distance, k_non_negative);
    v.real("solver.far_wake.spacing", n.far_wake.spacing, k_positive);

    model::GustSpec& g = c.gust;
    v.choice("gust.type", g.type, k_gust_names);
    v.real("gust.amplitude", g.amplitude, k_any);
    v.real("gust.length", g.length, k_positive);
    v.real("gust.front", g.front, k_any);

    v.integer("output.history_every", c.output.history_every, 1);
    v.integer("output.wake_every", c.output.wake_every, 0);
}

// ---------------------------------------------------------------------------------------------
// Key index (built once from the schema)
// ---------------------------------------------------------------------------------------------

std::string join_key(const std::string& prefix, std::string_view name) {
    return prefix.empty() ? std::string(name) : prefix + "." + std::string(name);
}

std::string join_list(const std::vector<std::string>& items) {
    return detail::join(items);
}

template <std::size_t N>
std::string join_list(const std::array<std::string_view, N>& items) {
    return join_list(std::vector<std::string>(items.begin(), items.end()));
}

struct SchemaIndex {
    std::vector<std::string> leaves;             // dotted leaf keys, schema order
    std::set<std::string, std::less<>> leaf_set; // the same, for lookup
    std::map<std::string, std::vector<std::string>, std::less<>> children; // group ("" = root)
                                                                           // -> child names
};

struct KeyCollector {
    std::vector<std::string>& keys;
    void add(std::string_view key) { keys.emplace_back(key); }
    void real(std::string_view key, double&, Bound) { add(key); }
    void optional_real(std::string_view key, std::optional<double>&, Bound) { add(key); }
    void integer(std::string_view key, int&, int) { add(key); }
    template <class E, std::size_t N>
    void choice(std::string_view key, E&, const std::array<std::string_view, N>&) {
        add(key);
    }
    void dofs(std::string_view key, model::FreeDofs&) { add(key); }
};

SchemaIndex build_index() {
    SchemaIndex idx;
    CaseSpec scratch;
    KeyCollector collector{idx.leaves};
    visit_schema(scratch, collector);
    idx.children[""];
    for (const std::string& key : idx.leaves) {
        idx.leaf_set.insert(key);
        std::string group;
        std::size_t start = 0;
        while (true) {
            const std::size_t dot = key.find('.', start);
            const std::string name = key.substr(start, dot - start);
            std::vector<std::string>& kids = idx.children[group];
            if (std::find(kids.begin(), kids.end(), name) == kids.end()) kids.push_back(name);
            if (dot == std::string::npos) break;
            group = key.substr(0, dot);
            start = dot + 1;
        }
    }
    return idx;
}

const SchemaIndex& schema_index() {
    static const SchemaIndex idx = build_index(); // thread-safe initialisation
    return idx;
}

// ---------------------------------------------------------------------------------------------
// Suggestions ("did you mean")
// ---------------------------------------------------------------------------------------------

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return out;
}

// Optimal-string-alignment distance (Levenshtein plus adjacent transposition), case-blind.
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

// How many edits still count as a typo of a word of this length.
std::size_t typo_allowance(std::size_t length) {
    if (length <= 4) return 1;
    if (length <= 8) return 2;
    return 3;
}

// The candidate closest to word within `allowance` edits (a candidate that starts with a
// word of >= 3 characters counts as one edit away); the first in order on ties.
template <class Range>
std::optional<std::string> closest(std::string_view word, const Range& candidates,
                                   std::size_t allowance) {
    std::optional<std::string> best;
    std::size_t best_distance = allowance + 1;
    for (const auto& candidate : candidates) {
        const std::string_view c(candidate);
        std::size_t dist = edit_distance(word, c);
        if (word.size() >= 3 && lower(c).rfind(lower(word), 0) == 0)
            dist = std::min<std::size_t>(dist, 1);
        if (dist < best_distance) {
            best_distance = dist;
            best = std::string(c);
        }
    }
    return best;
}

template <class Range>
std::optional<std::string> closest(std::string_view word, const Range& candidates) {
    return closest(word, candidates, typo_allowance(word.size()));
}

std::string last_component(std::string_view key) {
    const std::size_t dot = key.rfind('.');
    return std::string(dot == std::string_view::npos ? key : key.substr(dot + 1));
}

std::string did_you_mean(const std::optional<std::string>& suggestion) {
    return suggestion ? fmt::format(" (did you mean '{}'?)", *suggestion) : std::string();
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

using detail::describe;
using detail::fail;
using detail::position;

// ---------------------------------------------------------------------------------------------
// Scalars
// ---------------------------------------------------------------------------------------------

constexpr std::string_view k_tag_plain = "?"; // a plain scalar read from text
constexpr std::string_view k_tag_none = "";   // a scalar built in code (YAML::Node(2.5))
constexpr std::string_view k_tag_float = "tag:yaml.org,2002:float";
constexpr std::string_view k_tag_int = "tag:yaml.org,2002:int";

bool is_yaml_bool(std::string_view text) {
    static const std::set<std::string, std::less<>> k_bools{"true", "false", "yes", "no",
                                                            "on",   "off",   "y",   "n"};
    return k_bools.count(lower(text)) != 0;
}

enum class NumberStatus { ok, not_a_number, not_finite, out_of_range };

// YAML 1.2 core-schema float syntax, strictly: optional sign, decimal digits, optional
// exponent; .inf/.nan (any case) are recognised only to be rejected as not finite.
NumberStatus parse_real(std::string_view text, double& value) {
    std::string_view body = text;
    if (!body.empty() && (body.front() == '+' || body.front() == '-')) body.remove_prefix(1);
    const std::string b = lower(body);
    if (b == ".inf" || b == ".nan" || b == "inf" || b == "nan" || b == "infinity")
        return NumberStatus::not_finite;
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

// Decimal integer syntax only: optional sign and digits.
NumberStatus parse_int(std::string_view text, int& value) {
    std::string_view digits = text;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    const std::string_view unsigned_part =
        !digits.empty() && digits.front() == '-' ? digits.substr(1) : digits;
    if (unsigned_part.empty() ||
        !std::all_of(unsigned_part.begin(), unsigned_part.end(),
                     [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)) != 0; }))
        return NumberStatus::not_a_number;
    long long wide = 0;
    const char* const last = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(digits.data(), last, wide);
    if (ec == std::errc::result_out_of_range || wide < std::numeric_limits<int>::min() ||
        wide > std::numeric_limits<int>::max())
        return NumberStatus::out_of_range;
    if (ec != std::errc() || ptr != last) return NumberStatus::not_a_number;
    value = static_cast<int>(wide);
    return NumberStatus::ok;
}

// Shortest text that reads back to the same double (fmt's "{}"), with a '.' always in the
// mantissa ("1.0", "1.0e-05", not "1", "1e-05") so that YAML 1.1 readers such as PyYAML see a
// float too (they need the dot), and an integral value still reads as a double.
std::string format_real(double value) {
    std::string text = fmt::format("{}", value);
    if (!std::isfinite(value)) return text; // never parsed back: input rejects non-finite values
    const std::size_t exponent = text.find('e');
    if (text.substr(0, exponent).find('.') == std::string::npos)
        text.insert(exponent == std::string::npos ? text.size() : exponent, ".0");
    return text;
}

std::string expected_real(Bound bound) {
    switch (bound.kind) {
    case Bound::Kind::greater:
        return fmt::format("a finite number > {}", bound.limit);
    case Bound::Kind::at_least:
        return fmt::format("a finite number >= {}", bound.limit);
    case Bound::Kind::any:
        break;
    }
    return "a finite number";
}

bool within(Bound bound, double value) {
    switch (bound.kind) {
    case Bound::Kind::greater:
        return value > bound.limit;
    case Bound::Kind::at_least:
        return value >= bound.limit;
    case Bound::Kind::any:
        break;
    }
    return true;
}

// ---------------------------------------------------------------------------------------------
// Reading a tree
// ---------------------------------------------------------------------------------------------

struct Given {
    YAML::Node key;   // the key node (position of "missing value" and key errors)
    YAML::Node value; // the value node
};
using GivenMap = std::map<std::string, Given, std::less<>>;

// Walks a map of the tree under group `prefix`, checking keys (known, unique, no dots) and
// the map/leaf structure, and records every leaf that is given.
void collect(const YAML::Node& map, const std::string& prefix, const std::string& file,
             GivenMap& given) {
    const SchemaIndex& idx = schema_index();
    const std::vector<std::string>& siblings = idx.children.at(prefix);
    const std::string valid_keys =
        prefix.empty() ? fmt::format("one of the top-level keys {}", join_list(siblings))
                       : fmt::format("one of the keys of '{}': {}", prefix, join_list(siblings));
    std::map<std::string, YAML::Mark> seen;
    for (const auto& pair : map) { // not it->first: that refers into a temporary
        const YAML::Node key = pair.first;
        const YAML::Node value = pair.second;
        if (!key.IsScalar())
            fail(file, key.Mark(),
                 fmt::format("{} used as a key{}", describe(key),
                             prefix.empty() ? "" : " in '" + prefix + "'"),
                 valid_keys);
        const std::string& name = key.Scalar();
        const std::string path = join_key(prefix, name);
        if (const auto [first, inserted] = seen.emplace(name, key.Mark()); !inserted)
            fail(file, key.Mark(),
                 fmt::format("duplicate key '{}' (first given at {})", path,
                             position(first->second)),
                 "each key at most once in a map");
        if (name.find('.') != std::string::npos)
            fail(file, key.Mark(), fmt::format("dotted key '{}' in a case file", path),
                 fmt::format("nested maps (e.g. '{}:' then '{}:' indented below it)",
                             name.substr(0, name.find('.')), name.substr(name.find('.') + 1)));
        if (idx.leaf_set.count(path) != 0) {
            given.emplace(path, Given{key, value});
        } else if (idx.children.count(path) != 0) {
            if (value.IsMap()) {
                collect(value, path, file, given);
            } else if (!value.IsNull()) { // a group with no value is an empty group
                fail(file, value.Mark(),
                     fmt::format("'{}' must be a map, got {}", path, describe(value)),
                     fmt::format("a map with keys {}", join_list(idx.children.at(path))));
            }
        } else {
            std::optional<std::string> suggestion = closest(name, siblings);
            if (!suggestion) suggestion = closest_case_key(path);
            fail(file, key.Mark(),
                 fmt::format("unknown key '{}'{}", path, did_you_mean(suggestion)), valid_keys);
        }
    }
}

// Converts the given leaves into the spec (the schema visitor of parsing).
struct Reader {
    const std::string& file;
    const GivenMap& given;

    const Given* find(std::string_view key) const {
        const auto it = given.find(key);
        return it == given.end() ? nullptr : &it->second;
    }

    // A scalar that should be a number, or an error saying what it is instead.
    const std::string& number_text(std::string_view key, const Given& g, const char* what,
                                   const std::string& expected) const {
        const YAML::Node& v = g.value;
        if (v.IsNull()) fail(file, g.key.Mark(), fmt::format("{} has no value", key), expected);
        if (!v.IsScalar() || !(v.Tag() == k_tag_plain || v.Tag() == k_tag_none ||
                               v.Tag() == k_tag_float || v.Tag() == k_tag_int))
            fail(file, v.Mark(), fmt::format("{} must be {}, got {}", key, what, describe(v)),
                 expected);
        if (is_yaml_bool(v.Scalar()))
            fail(file, v.Mark(),
                 fmt::format("{} must be {}, got the boolean '{}'", key, what, v.Scalar()),
                 expected);
        return v.Scalar();
    }

    double read_real(std::string_view key, const Given& g, Bound bound) const {
        const std::string expected = expected_real(bound);
        const std::string& text = number_text(key, g, "a number", expected);
        double value = 0.0;
        switch (parse_real(text, value)) {
        case NumberStatus::ok:
            break;
        case NumberStatus::not_a_number:
            fail(file, g.value.Mark(), fmt::format("{} must be a number, got '{}'", key, text),
                 expected);
        case NumberStatus::not_finite:
            fail(file, g.value.Mark(), fmt::format("{} must be finite, got '{}'", key, text),
                 expected);
        case NumberStatus::out_of_range:
            fail(file, g.value.Mark(),
                 fmt::format("{} is out of the range of a double, got '{}'", key, text), expected);
        }
        if (!within(bound, value))
            fail(file, g.value.Mark(),
                 fmt::format("{} must be {} {}, got {}", key,
                             bound.kind == Bound::Kind::greater ? ">" : ">=", bound.limit, text),
                 expected);
        return value;
    }

    void real(std::string_view key, double& value, Bound bound) const {
        if (const Given* g = find(key)) value = read_real(key, *g, bound);
    }

    void optional_real(std::string_view key, std::optional<double>& value, Bound bound) const {
        if (const Given* g = find(key)) {
            if (g->value.IsNull())
                value.reset();
            else
                value = read_real(key, *g, bound);
        }
    }

    void integer(std::string_view key, int& value, int min) const {
        const Given* g = find(key);
        if (g == nullptr) return;
        const std::string expected = fmt::format("an integer >= {}", min);
        const std::string& text = number_text(key, *g, "an integer", expected);
        int parsed = 0;
        switch (parse_int(text, parsed)) {
        case NumberStatus::ok:
            break;
        case NumberStatus::not_a_number:
        case NumberStatus::not_finite:
            fail(file, g->value.Mark(), fmt::format("{} must be an integer, got '{}'", key, text),
                 expected);
        case NumberStatus::out_of_range:
            fail(file, g->value.Mark(),
                 fmt::format("{} is out of the range of an int, got '{}'", key, text), expected);
        }
        if (parsed < min)
            fail(file, g->value.Mark(), fmt::format("{} must be >= {}, got {}", key, min, text),
                 expected);
        value = parsed;
    }

    template <class E, std::size_t N>
    void choice(std::string_view key, E& value,
                const std::array<std::string_view, N>& names) const {
        const Given* g = find(key);
        if (g == nullptr) return;
        const std::string expected = fmt::format("one of {}", join_list(names));
        const YAML::Node& v = g->value;
        if (v.IsNull()) fail(file, g->key.Mark(), fmt::format("{} has no value", key), expected);
        if (!v.IsScalar())
            fail(file, v.Mark(), fmt::format("{} must be a name, got {}", key, describe(v)),
                 expected);
        const auto it = std::find(names.begin(), names.end(), v.Scalar());
        if (it == names.end())
            fail(file, v.Mark(),
                 fmt::format("{} has unknown value '{}'{}", key, v.Scalar(),
                             did_you_mean(closest(v.Scalar(), names))),
                 expected);
        value = static_cast<E>(it - names.begin());
    }

    void dofs(std::string_view key, model::FreeDofs& value) const {
        const Given* g = find(key);
        if (g == nullptr) return;
        const std::string expected =
            fmt::format("a list of distinct entries of {} (e.g. [x, alpha], or [] for none)",
                        join_list(k_dof_names));
        const YAML::Node& v = g->value;
        if (v.IsNull()) fail(file, g->key.Mark(), fmt::format("{} has no value", key), expected);
        if (!v.IsSequence())
            fail(file, v.Mark(), fmt::format("{} must be a list, got {}", key, describe(v)),
                 expected);
        std::array<bool, k_dof_names.size()> on{};
        for (const YAML::Node& entry : v) {
            if (!entry.IsScalar())
                fail(file, entry.Mark(),
                     fmt::format("{} entries must be names, got {}", key, describe(entry)),
                     expected);
            const auto it = std::find(k_dof_names.begin(), k_dof_names.end(), entry.Scalar());
            if (it == k_dof_names.end())
                fail(file, entry.Mark(),
                     fmt::format("{} has unknown entry '{}'{}", key, entry.Scalar(),
                                 did_you_mean(closest(entry.Scalar(), k_dof_names))),
                     expected);
            bool& flag = on[static_cast<std::size_t>(it - k_dof_names.begin())];
            if (flag)
                fail(file, entry.Mark(), fmt::format("{} lists '{}' twice", key, entry.Scalar()),
                     expected);
            flag = true;
        }
        value.x = on[0];
        value.z = on[1];
        value.alpha = on[2];
    }
};

// Rules that involve several keys. The error points at the first of `keys` that is given.
void check_consistency(const CaseSpec& c, const GivenMap& given, const std::string& file) {
    const auto mark_of = [&](std::initializer_list<std::string_view> keys) {
        for (const std::string_view key : keys) {
            const auto it = given.find(key);
            if (it != given.end())
                return it->second.value.IsNull() ? it->second.key.Mark() : it->second.value.Mark();
        }
        return YAML::Mark::null_mark();
    };
    const model::SolverSpec& n = c.solver;
    if (n.dt > n.t_end)
        fail(file, mark_of({"solver.dt", "solver.t_end"}),
             fmt::format("solver.dt must be <= solver.t_end, got dt = {} > t_end = {}",
                         format_real(n.dt), format_real(n.t_end)),
             "a time step no longer than the run");
    const model::PitchNonlinearSpec& pn = c.section.nonlinear.alpha;
    if (pn.offset_deg != 0.0 && !(pn.freeplay_deg > 0.0))
        fail(file, mark_of({"section.nonlinear.alpha.offset_deg"}),
             fmt::format("section.nonlinear.alpha.offset_deg = {} needs a freeplay gap, got "
                         "section.nonlinear.alpha.freeplay_deg = {}",
                         format_real(pn.offset_deg), format_real(pn.freeplay_deg)),
             "freeplay_deg > 0 with an offset (the offset is the centre of the gap; move "
             "section.equilibrium.alpha_deg to shift the spring)");
    if (c.motion.type == model::MotionType::aeroelastic) {
        const model::SectionSpec& s = c.section;
        if (c.motion.free.z && !(s.f_z_hz > 0.0))
            fail(file, mark_of({"section.f_z_hz", "motion.free", "motion.type"}),
                 fmt::format("section.f_z_hz must be > 0 in an aeroelastic case with z in "
                             "motion.free, got {}",
                             format_real(s.f_z_hz)),
                 "a positive plunge frequency, or z left out of motion.free");
        if (c.motion.free.alpha && !(s.f_alpha_hz > 0.0))
            fail(file, mark_of({"section.f_alpha_hz", "motion.free", "motion.type"}),
                 fmt::format("section.f_alpha_hz must be > 0 in an aeroelastic case with alpha "
                             "in motion.free, got {}",
                             format_real(s.f_alpha_hz)),
                 "a positive pitch frequency, or alpha left out of motion.free");
    }
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

// The schema visitor of flatten(): canonical value strings, each a valid YAML plain scalar
// or flow list that parses back to the same value.
struct Flattener {
    Parameters& out;
    void add(std::string_view key, std::string value) { out.emplace_back(key, std::move(value)); }
    void real(std::string_view key, double& value, Bound) { add(key, format_real(value)); }
    void optional_real(std::string_view key, std::optional<double>& value, Bound) {
        add(key, value ? format_real(*value) : std::string("null"));
    }
    void integer(std::string_view key, int& value, int) { add(key, fmt::format("{}", value)); }
    template <class E, std::size_t N>
    void choice(std::string_view key, E& value, const std::array<std::string_view, N>& names) {
        add(key, std::string(names.at(static_cast<std::size_t>(value))));
    }
    void dofs(std::string_view key, model::FreeDofs& value) {
        const std::array<bool, k_dof_names.size()> on{value.x, value.z, value.alpha};
        std::vector<std::string> listed;
        for (std::size_t i = 0; i < on.size(); ++i)
            if (on[i]) listed.emplace_back(k_dof_names[i]);
        add(key, fmt::format("[{}]", join_list(listed)));
    }
};

std::vector<std::string> split_key(const std::string& key) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t dot = key.find('.', start);
        parts.push_back(key.substr(start, dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    return parts;
}

// A short hint after yaml-cpp's own message, for the syntax errors people make most.
std::string expected_for_syntax_error(const std::string& msg) {
    if (msg.find("end of sequence flow") != std::string::npos) return "a ']' closing the list";
    if (msg.find("end of map flow") != std::string::npos) return "a '}' closing the map";
    if (msg.find("illegal map value") != std::string::npos ||
        msg.find("end of map not found") != std::string::npos)
        return "'key: value' lines, each nested map indented consistently";
    if (msg.find("end of sequence not found") != std::string::npos)
        return "'- item' lines indented consistently";
    if (msg.find("unknown escape") != std::string::npos)
        return "a valid escape sequence in a double-quoted string";
    return "well-formed YAML";
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Public API
// ---------------------------------------------------------------------------------------------

model::CaseSpec parse_case(const YAML::Node& root, const std::string& filename) {
    CaseSpec spec;
    if (!root.IsDefined() || root.IsNull()) return spec;
    if (!root.IsMap())
        fail(filename, root.Mark(), fmt::format("the case must be a map, got {}", describe(root)),
             fmt::format("a map with keys {}", join_list(schema_index().children.at(""))));
    GivenMap given;
    collect(root, "", filename, given);
    const Reader reader{filename, given};
    visit_schema(spec, reader);
    check_consistency(spec, given, filename);
    return spec;
}

model::CaseSpec parse_case_text(const std::string& text, const std::string& filename) {
    std::vector<YAML::Node> documents;
    try {
        documents = YAML::LoadAll(text);
    } catch (const YAML::Exception& e) {
        fail(filename, e.mark, "invalid YAML: " + e.msg, expected_for_syntax_error(e.msg));
    }
    if (documents.size() > 1)
        fail(filename, documents[1].Mark(), "a second YAML document ('---') in the case file",
             "one case per file");
    return parse_case(documents.empty() ? YAML::Node() : documents.front(), filename);
}

model::CaseSpec load_case_file(const std::string& path) {
    return parse_case_text(detail::read_input_file(path, "case"), path);
}

Parameters flatten(const model::CaseSpec& spec) {
    Parameters out;
    CaseSpec copy = spec; // the schema visits mutable storage; writing only reads it
    Flattener flattener{out};
    visit_schema(copy, flattener);
    // No gust (type none, the default) is the case as it was before the gust keys existed:
    // they stay out of parameters, canonical YAML and case id (outputs bit-identical).
    if (spec.gust.type == model::GustType::none)
        std::erase_if(out, [](const auto& kv) { return kv.first.rfind("gust.", 0) == 0; });
    return out;
}

Parameters canonical_parameters(const model::CaseSpec& spec) {
    Parameters out = flatten(spec);
    std::erase_if(out, [](const auto& kv) { return kv.first.rfind("output.", 0) == 0; });
    // The far wake off (distance 0, its default) is the case as it was before the keys
    // existed, whatever the spacing: its keys then stay out of the id (existing studies keep
    // their case ids).
    if (spec.solver.far_wake.distance == 0.0)
        std::erase_if(out,
                      [](const auto& kv) { return kv.first.rfind("solver.far_wake.", 0) == 0; });
    // -0.0 is the same case as 0.0 (to_yaml keeps the sign: a file reads back bit for bit).
    for (auto& kv : out)
        if (kv.second == "-0.0") kv.second = "0.0";
    // A zero structural nonlinearity is the linear spring bit for bit (tests/engine/
    // test_nonlinear_springs.cpp): such a case keeps the id it had before the keys existed.
    std::erase_if(out, [](const auto& kv) {
        return kv.first.rfind("section.nonlinear.", 0) == 0 && kv.second == "0.0";
    });
    return out;
}

std::string to_yaml(const model::CaseSpec& spec) {
    std::string out;
    std::vector<std::string> open; // the groups of the previous line
    for (const auto& [key, value] : flatten(spec)) {
        std::vector<std::string> parts = split_key(key);
        const std::string leaf = parts.back();
        parts.pop_back();
        std::size_t common = 0;
        while (common < open.size() && common < parts.size() && open[common] == parts[common])
            ++common;
        open.resize(common);
        for (std::size_t level = common; level < parts.size(); ++level) {
            out += std::string(2 * level, ' ') + parts[level] + ":\n";
            open.push_back(parts[level]);
        }
        out += std::string(2 * parts.size(), ' ') + leaf + ": " + value + "\n";
    }
    return out;
}

void apply_override(YAML::Node& base, const std::string& dotted_key, const YAML::Node& value) {
    const std::vector<std::string> parts = split_key(dotted_key);
    if (std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }))
        throw std::invalid_argument(
            fmt::format("override key '{}' has an empty component", dotted_key));
    if (!value.IsDefined())
        throw std::invalid_argument(fmt::format("override of '{}' has no value", dotted_key));
    if (!base.IsDefined() || base.IsNull()) base = YAML::Node(YAML::NodeType::Map);
    if (!base.IsMap())
        throw std::invalid_argument(
            fmt::format("cannot set '{}': the case tree is not a map", dotted_key));
    YAML::Node current(base); // shares base's node
    std::string path;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        path = join_key(path, parts[i]);
        YAML::Node next = current[parts[i]];
        if (!next.IsDefined() || next.IsNull()) next = YAML::Node(YAML::NodeType::Map);
        if (!next.IsMap())
            throw std::invalid_argument(fmt::format("cannot set '{}': '{}' is {}, not a map",
                                                    dotted_key, path, describe(next)));
        current.reset(next); // rebind (operator= would overwrite the node's content)
    }
    current[parts.back()] = value; // shared, not cloned: Clone would lose its position
}

bool is_case_key(const std::string& dotted_key) {
    return schema_index().leaf_set.count(dotted_key) != 0;
}

const std::vector<std::string>& case_keys() {
    return schema_index().leaves;
}

std::optional<std::string> closest_case_key(const std::string& dotted_key) {
    const std::vector<std::string>& leaves = schema_index().leaves;
    // Typos anywhere in the key, as many as the leaf name alone would allow (the allowance of
    // the whole key's length would match unrelated short leaves of the same group).
    const std::string leaf_name = last_component(dotted_key);
    if (std::optional<std::string> near =
            closest(dotted_key, leaves, typo_allowance(leaf_name.size())))
        return near;
    // Same leaf name under another group ("section.dt" -> "solver.dt"): prefer the candidate
    // sharing the longest leading part with the given key.
    const std::string leaf = lower(leaf_name);
    std::optional<std::string> best;
    std::size_t best_shared = 0;
    for (const std::string& candidate : leaves) {
        if (lower(last_component(candidate)) != leaf) continue;
        const auto mismatch =
            std::mismatch(candidate.begin(), candidate.end(), dotted_key.begin(), dotted_key.end());
        const auto shared = static_cast<std::size_t>(mismatch.first - candidate.begin());
        if (!best || shared > best_shared) {
            best = candidate;
            best_shared = shared;
        }
    }
    return best;
}

} // namespace wakesweep::io
