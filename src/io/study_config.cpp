#include "wakesweep/io/study_config.hpp"

#include "case_values.hpp"
#include "yaml_messages.hpp"
#include "yaml_scalars.hpp"

#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/provenance.hpp"
#include "wakesweep/study/case_id.hpp"
#include "wakesweep/study/cost.hpp"
#include "wakesweep/study/doe.hpp"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>
#include <variant>

namespace wakesweep::io {

namespace {

// ---------------------------------------------------------------------------------------------
// Messages
// ---------------------------------------------------------------------------------------------

using detail::describe;
using detail::fail;
using detail::join;
using detail::position;

// Short text of a value for messages and plans ("5.0", "[x, z]").
std::string value_text(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    YAML::Emitter out;
    out << YAML::Flow << node;
    return out.c_str();
}

// ---------------------------------------------------------------------------------------------
// Scalars: the rules of case files (yaml_scalars.hpp): no quoted numbers, no booleans, finite
// ---------------------------------------------------------------------------------------------

using detail::format_real;

double real_value(const YAML::Node& node, const std::string& file, const std::string& what) {
    return detail::finite_real(node, file, what,
                               detail::number_tagged(node) ? "a finite number"
                                                           : "a finite number (unquoted)");
}

std::int64_t integer_value(const YAML::Node& node, const std::string& file, const std::string& what,
                           std::int64_t minimum) {
    return detail::bounded_integer(node, file, what, minimum);
}

// The integer a node holds, if it is one (the arguments of range).
std::optional<std::int64_t> integer_if_any(const YAML::Node& node) {
    std::int64_t value = 0;
    if (!detail::number_tagged(node) ||
        detail::parse_integer(node.Scalar(), value) != detail::NumberStatus::ok)
        return std::nullopt;
    return value;
}

std::string string_value(const YAML::Node& node, const std::string& file, const std::string& what) {
    if (!node.IsScalar())
        fail(file, node.Mark(), fmt::format("{} must be a text, got {}", what, describe(node)),
             "a text");
    if (const std::size_t at = node.Scalar().find('\0'); at != std::string::npos)
        fail(file, node.Mark(),
             fmt::format("{} holds a NUL character (at character {})", what, at + 1),
             "a text without NUL");
    return node.Scalar();
}

// ---------------------------------------------------------------------------------------------
// Maps
// ---------------------------------------------------------------------------------------------

using Entry = detail::MapEntry;

// The pairs of a map, keys checked to be unique scalars and, when `allowed` is not empty,
// among `allowed`.
std::vector<Entry> entries(const YAML::Node& map, const std::string& file, const std::string& where,
                           const std::vector<std::string>& allowed) {
    const std::string expected =
        allowed.empty() ? std::string("a dotted case key") : "one of the keys " + join(allowed);
    std::vector<Entry> out = detail::unique_entries(map, file, {where, "", expected});
    if (!allowed.empty())
        for (const Entry& e : out)
            if (std::find(allowed.begin(), allowed.end(), e.name) == allowed.end())
                fail(file, e.key.Mark(),
                     fmt::format("unknown key '{}' in {}{}", e.name, where,
                                 detail::did_you_mean(detail::closest(e.name, allowed))),
                     expected);
    return out;
}

const Entry* find(const std::vector<Entry>& list, std::string_view name) {
    for (const Entry& e : list)
        if (e.name == name) return &e;
    return nullptr;
}

// ---------------------------------------------------------------------------------------------
// The sweep
// ---------------------------------------------------------------------------------------------

// A value a level sets: written in the file, or generated.
// Where a value sits in the study document: map keys and list positions from the root.
using Path = std::vector<std::variant<std::string, std::size_t>>;

Path extend(Path path, std::variant<std::string, std::size_t> step) {
    path.push_back(std::move(step));
    return path;
}

// The node at `path` of a document (every step exists: the path was taken from that text).
YAML::Node at_path(const YAML::Node& root, const Path& path) {
    YAML::Node node = root;
    for (const auto& step : path) {
        const YAML::Node& parent = node;
        const YAML::Node child = std::holds_alternative<std::string>(step)
                                     ? parent[std::get<std::string>(step)]
                                     : parent[std::get<std::size_t>(step)];
        node.reset(child);
    }
    return node;
}

struct ValueRef {
    YAML::Node node;       // the value node (a file node keeps its position)
    Path path;             // its place in the document; empty for a generated value
    YAML::Mark key_mark;   // position of the swept key
    YAML::Mark origin;     // where a rejected generated value points (the generator)
    std::string generated; // "" for a written value, else what made it ("value 3 of linspace")
};

const std::vector<std::string> k_generators{"linspace", "logspace", "geomspace", "range"};
const std::vector<std::string> k_sweep_kinds{"grid", "zip", "list", "lhs"};

class SweepReader {
  public:
    SweepReader(std::string file, std::uint64_t seed) : m_file(std::move(file)), m_seed(seed) {}

    void read(const YAML::Node& sweep_key, const YAML::Node& sweep) {
        if (!sweep.IsDefined() || sweep.IsNull())
            fail(m_file, sweep_key.Mark(), "the sweep is empty",
                 "a map with at least one of grid, zip, list, lhs");
        if (!sweep.IsMap())
            fail(m_file, sweep.Mark(), fmt::format("sweep must be a map, got {}", describe(sweep)),
                 "a map with at least one of grid, zip, list, lhs");
        const std::vector<Entry> kinds = entries(sweep, m_file, "sweep", k_sweep_kinds);
        if (kinds.empty())
            fail(m_file, sweep.Mark(), "the sweep is empty",
                 "a map with at least one of grid, zip, list, lhs");
        for (const Entry& kind : kinds) {
            if (kind.name == "grid") read_grid(kind);
            if (kind.name == "zip") read_zip(kind);
            if (kind.name == "list") read_list(kind);
            if (kind.name == "lhs") read_lhs(kind);
        }
    }

    const study::Design& design() const { return m_design; }
    const std::vector<ValueRef>& values() const { return m_values; }
    const std::vector<std::string>& swept_keys() const { return m_order; }
    const std::vector<std::string>& factor_lines() const { return m_lines; }
    const std::map<std::string, YAML::Mark>& swept_at() const { return m_swept_at; }

    // The values of the bifurcation's continuation parameter `key` (a list or a generator at
    // `values`, whose place in the document is `where`), added to values().
    std::vector<std::size_t> parameter_values(const Entry& values, const std::string& key,
                                              const Path& where) {
        return read_values(Entry{key, values.key, values.value}, where);
    }

  private:
    // A swept key: a case key that defines the case, swept once in the whole sweep.
    void check_key(const Entry& e) {
        const std::string& key = e.name;
        if (!is_case_key(key)) {
            std::optional<std::string> near = closest_case_key(key);
            for (const std::string& k : case_keys()) // "flow.u_infinity" -> "flow.u_inf"
                if (!near && key.size() > k.size() && key.starts_with(k) &&
                    k.find('.') != std::string::npos)
                    near = k;
            std::string problem = fmt::format("unknown case key '{}'", key);
            if (near)
                problem += fmt::format(" (did you mean '{}'?)", *near);
            else if (key.find('.') == std::string::npos)
                problem += " (swept keys are dotted, e.g. 'flow.u_inf')";
            fail(m_file, e.key.Mark(), problem,
                 "a dotted key of the case schema (docs/study-file.md)");
        }
        if (!study::is_identity_key(key))
            fail(m_file, e.key.Mark(),
                 fmt::format("'{}' cannot be swept: it does not change a case (output cadence "
                             "and kernel threads are not part of a case's id)",
                             key),
                 "a key that defines the physics or numerics of a case; set it in base");
        if (const auto [first, inserted] = m_swept_at.emplace(key, e.key.Mark()); !inserted)
            fail(m_file, e.key.Mark(),
                 fmt::format("'{}' is swept twice (first at {})", key, position(first->second)),
                 "each key in one place of the sweep");
        m_order.push_back(key);
    }

    std::size_t add_value(YAML::Node node, const YAML::Mark& key_mark, const YAML::Mark& origin,
                          std::string generated, Path path = {}) {
        m_values.push_back(
            {std::move(node), std::move(path), key_mark, origin, std::move(generated)});
        return m_values.size() - 1;
    }

    // The canonical texts of the values a generator (linspace, logspace, geomspace, range) makes;
    // `what` names it in messages ("linspace of 'flow.u_inf'").
    std::vector<std::string> generated_texts(const Entry& g, const std::string& what,
                                             const std::string& args_expected) const {
        const YAML::Node& args = g.value;
        std::vector<std::string> texts;
        try {
            if (g.name == "range") {
                const auto i0 = integer_if_any(args[0]);
                const auto i1 = integer_if_any(args[1]);
                const auto i2 = integer_if_any(args[2]);
                if (i0 && i1 && i2) {
                    for (const std::int64_t v : study::range_integers(*i0, *i1, *i2))
                        texts.push_back(std::to_string(v));
                } else {
                    const double a = real_value(args[0], m_file, what + ": start");
                    const double b = real_value(args[1], m_file, what + ": stop");
                    const double s = real_value(args[2], m_file, what + ": step");
                    for (const double v : study::range_values(a, b, s))
                        texts.push_back(format_real(v));
                }
            } else {
                const bool log = g.name == "logspace";
                const double a =
                    real_value(args[0], m_file, what + (log ? ": start exponent" : ": start"));
                const double b =
                    real_value(args[1], m_file, what + (log ? ": stop exponent" : ": stop"));
                const std::int64_t n = integer_value(args[2], m_file, what + ": num", 1);
                const std::vector<double> v = g.name == "linspace" ? study::linspace(a, b, n)
                                              : log                ? study::logspace(a, b, n)
                                                                   : study::geomspace(a, b, n);
                for (const double x : v) texts.push_back(format_real(x));
            }
        } catch (const std::invalid_argument& error) {
            fail(m_file, args.Mark(), fmt::format("{}: {}", what, error.what()),
                 "arguments " + args_expected + " giving at least one value");
        }
        return texts;
    }

    // The values of one key: a list, or a generator map.
    std::vector<std::size_t> read_values(const Entry& e, const Path& where) {
        const YAML::Node& spec = e.value;
        const std::string expected =
            "a list of values or a generator such as {linspace: [start, stop, num]}";
        std::vector<std::size_t> out;
        if (spec.IsSequence()) {
            if (spec.size() == 0)
                fail(m_file, spec.Mark(), fmt::format("'{}' has no values", e.name), expected);
            std::size_t position_in_list = 0;
            for (const auto& item : spec) {
                if (!item.IsDefined() || item.IsNull())
                    fail(m_file, item.Mark().is_null() ? spec.Mark() : item.Mark(),
                         fmt::format("value {} of '{}' is empty (null, ~ or nothing)",
                                     position_in_list, e.name),
                         "a value for every element of the list");
                out.push_back(add_value(item, e.key.Mark(), item.Mark(), "",
                                        extend(where, position_in_list++)));
            }
            return out;
        }
        if (!spec.IsMap())
            fail(m_file, spec.IsNull() ? e.key.Mark() : spec.Mark(),
                 fmt::format("the values of '{}' must be a list or a generator, got {}", e.name,
                             describe(spec)),
                 expected);
        const std::vector<Entry> gens =
            entries(spec, m_file, fmt::format("the values of '{}'", e.name), k_generators);
        if (gens.size() != 1)
            fail(m_file, spec.Mark(),
                 fmt::format("the values of '{}' must be one generator, got {}", e.name,
                             gens.size()),
                 "one of {linspace: [start, stop, num]}, {logspace: [start_exp, stop_exp, num]}, "
                 "{geomspace: [start, stop, num]}, {range: [start, stop, step]}");
        const Entry& g = gens.front();
        const std::string args_expected =
            g.name == "range" ? "[start, stop, step]"
                              : (g.name == "logspace" ? "[start_exponent, stop_exponent, num]"
                                                      : "[start, stop, num]");
        const YAML::Node& args = g.value;
        if (!args.IsSequence() || args.size() != 3)
            fail(m_file, args.IsNull() ? g.key.Mark() : args.Mark(),
                 fmt::format("{} of '{}' takes three arguments, got {}", g.name, e.name,
                             describe(args)),
                 "a list " + args_expected);
        const std::vector<std::string> texts =
            generated_texts(g, fmt::format("{} of '{}'", g.name, e.name), args_expected);
        for (std::size_t i = 0; i < texts.size(); ++i)
            out.push_back(
                add_value(YAML::Node(texts[i]), e.key.Mark(), spec.Mark(),
                          fmt::format("value {} of {} at {}", i, g.name, position(spec.Mark()))));
        return out;
    }

    void read_grid(const Entry& grid) {
        const std::string expected = "a map of dotted case keys to values, e.g. "
                                     "{flow.u_inf: [10.0, 20.0]}";
        if (!grid.value.IsMap() || grid.value.size() == 0)
            fail(m_file,
                 grid.value.IsMap() || grid.value.IsNull() ? grid.key.Mark() : grid.value.Mark(),
                 grid.value.IsMap() || grid.value.IsNull()
                     ? std::string("grid is empty")
                     : fmt::format("grid must be a map, got {}", describe(grid.value)),
                 expected);
        for (const Entry& e : entries(grid.value, m_file, "grid", {})) {
            check_key(e);
            study::Factor factor;
            factor.kind = study::FactorKind::grid;
            factor.label = e.name;
            for (const std::size_t v : read_values(e, {"sweep", "grid", e.name}))
                factor.levels.push_back(study::Level{{study::Setting{e.name, v}}});
            m_lines.push_back(fmt::format("grid {}: {} values", e.name, factor.levels.size()));
            m_design.factors.push_back(std::move(factor));
        }
    }

    void read_zip_group(const YAML::Node& group, const YAML::Mark& at, const Path& where) {
        const std::string expected =
            "a map of dotted case keys to lists of one length, e.g. {a.b: [1, 2], c.d: [3, 4]}";
        if (!group.IsMap() || group.size() == 0)
            fail(m_file, group.IsMap() || group.IsNull() ? at : group.Mark(),
                 group.IsMap() || group.IsNull()
                     ? std::string("zip group is empty")
                     : fmt::format("a zip group must be a map, got {}", describe(group)),
                 expected);
        study::Factor factor;
        factor.kind = study::FactorKind::zip;
        factor.label = "zip";
        std::vector<std::string> keys;
        std::size_t length = 0;
        std::string first_key;
        YAML::Mark first_mark;
        for (const Entry& e : entries(group, m_file, "zip", {})) {
            check_key(e);
            const std::vector<std::size_t> values = read_values(e, extend(where, e.name));
            if (keys.empty()) {
                length = values.size();
                first_key = e.name;
                first_mark = e.key.Mark();
                factor.levels.resize(length);
            } else if (values.size() != length) {
                fail(m_file, e.key.Mark(),
                     fmt::format("zip: '{}' has {} values but '{}' (at {}) has {}", e.name,
                                 values.size(), first_key, position(first_mark), length),
                     "the same number of values for every key of a zip group");
            }
            for (std::size_t i = 0; i < length; ++i)
                factor.levels[i].settings.push_back(study::Setting{e.name, values[i]});
            keys.push_back(e.name);
        }
        m_lines.push_back(fmt::format("zip {}: {} values", join(keys), length));
        m_design.factors.push_back(std::move(factor));
    }

    void read_zip(const Entry& zip) {
        if (zip.value.IsSequence()) {
            if (zip.value.size() == 0)
                fail(m_file, zip.value.Mark(), "zip is an empty list",
                     "a zip group (a map of keys to lists) or a list of them");
            std::size_t g = 0;
            for (const auto& group : zip.value)
                read_zip_group(group, group.Mark(), {"sweep", "zip", g++});
            return;
        }
        read_zip_group(zip.value, zip.key.Mark(), {"sweep", "zip"});
    }

    void read_list(const Entry& list) {
        const std::string expected = "a list of maps of dotted case keys to values, e.g. "
                                     "[{flow.u_inf: 10.0, section.mu: 0.05}]";
        if (!list.value.IsSequence() || list.value.size() == 0)
            fail(m_file,
                 list.value.IsSequence() || list.value.IsNull() ? list.key.Mark()
                                                                : list.value.Mark(),
                 list.value.IsSequence() || list.value.IsNull()
                     ? std::string("list is empty")
                     : fmt::format("list must be a list of cases, got {}", describe(list.value)),
                 expected);
        study::Factor factor;
        factor.kind = study::FactorKind::list;
        factor.label = "list";
        std::set<std::string> keys;
        std::size_t entry = 0;
        for (const auto& item : list.value) {
            if (!item.IsMap() || item.size() == 0)
                fail(m_file, item.Mark(),
                     item.IsMap()
                         ? std::string("an empty case in list")
                         : fmt::format("a case of list must be a map, got {}", describe(item)),
                     expected);
            study::Level level;
            for (const Entry& e : entries(item, m_file, "a case of list", {})) {
                if (keys.insert(e.name).second) {
                    check_key(e);
                } else if (!is_case_key(e.name)) {
                    check_key(e); // reports the unknown key
                }
                if (!e.value.IsDefined() || e.value.IsNull())
                    fail(m_file, e.key.Mark(), fmt::format("'{}' has no value", e.name),
                         "a value for every key of a list case");
                level.settings.push_back(
                    study::Setting{e.name, add_value(e.value, e.key.Mark(), e.value.Mark(), "",
                                                     Path{"sweep", "list", entry, e.name})});
            }
            ++entry;
            factor.levels.push_back(std::move(level));
        }
        std::vector<std::string> key_list(keys.begin(), keys.end());
        m_lines.push_back(
            fmt::format("list of {} cases setting {}", factor.levels.size(), join(key_list)));
        m_design.factors.push_back(std::move(factor));
    }

    void read_lhs(const Entry& lhs) {
        const std::string expected = "{samples: N, seed: S, bounds: {KEY: [low, high], ...}}";
        if (!lhs.value.IsMap())
            fail(m_file, lhs.value.IsNull() ? lhs.key.Mark() : lhs.value.Mark(),
                 fmt::format("lhs must be a map, got {}", describe(lhs.value)), expected);
        const std::vector<Entry> items =
            entries(lhs.value, m_file, "lhs", {"samples", "seed", "bounds"});
        const Entry* samples = find(items, "samples");
        const Entry* seed = find(items, "seed");
        const Entry* bounds = find(items, "bounds");
        if (samples == nullptr) fail(m_file, lhs.key.Mark(), "lhs has no 'samples'", expected);
        if (bounds == nullptr) fail(m_file, lhs.key.Mark(), "lhs has no 'bounds'", expected);
        const std::int64_t n = integer_value(samples->value, m_file, "lhs samples", 1);
        if (static_cast<std::uint64_t>(n) > study::k_max_generated)
            fail(m_file, samples->value.Mark(), fmt::format("lhs samples = {} is too many", n),
                 fmt::format("at most {} samples", study::k_max_generated));
        const std::uint64_t stream =
            seed == nullptr
                ? m_seed
                : static_cast<std::uint64_t>(integer_value(seed->value, m_file, "lhs seed", 0));
        if (!bounds->value.IsMap() || bounds->value.size() == 0)
            fail(m_file,
                 bounds->value.IsMap() || bounds->value.IsNull() ? bounds->key.Mark()
                                                                 : bounds->value.Mark(),
                 "lhs bounds must be a map of at least one key", "{KEY: [low, high], ...}");
        struct Dimension {
            std::string key;
            double low, high;
            YAML::Mark key_mark, origin;
        };
        std::vector<Dimension> dims;
        std::vector<std::uint64_t> seeds;
        for (const Entry& e : entries(bounds->value, m_file, "lhs bounds", {})) {
            check_key(e);
            if (!e.value.IsSequence() || e.value.size() != 2)
                fail(m_file, e.value.IsNull() ? e.key.Mark() : e.value.Mark(),
                     fmt::format("the bounds of '{}' must be [low, high], got {}", e.name,
                                 describe(e.value)),
                     "a list of two finite numbers, low < high");
            const double low = real_value(e.value[0], m_file, "lower bound of " + e.name);
            const double high = real_value(e.value[1], m_file, "upper bound of " + e.name);
            if (!(low < high))
                fail(m_file, e.value.Mark(),
                     fmt::format("the bounds of '{}' are not increasing: [{}, {}]", e.name,
                                 e.value[0].Scalar(), e.value[1].Scalar()),
                     "low < high");
            dims.push_back({e.name, low, high, e.key.Mark(), e.value.Mark()});
            seeds.push_back(study::lhs_stream_seed(stream, e.name));
        }
        const std::vector<std::vector<double>> unit =
            study::latin_hypercube(static_cast<std::size_t>(n), seeds);
        study::Factor factor;
        factor.kind = study::FactorKind::lhs;
        factor.label = "lhs";
        std::vector<std::string> keys;
        for (const Dimension& d : dims) keys.push_back(d.key);
        for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
            study::Level level;
            for (std::size_t d = 0; d < dims.size(); ++d) {
                const double value = dims[d].low + (dims[d].high - dims[d].low) * unit[d][i];
                const std::string text = format_real(value);
                level.settings.push_back(study::Setting{
                    dims[d].key, add_value(YAML::Node(text), dims[d].key_mark, dims[d].origin,
                                           fmt::format("lhs sample {} within the bounds at {}", i,
                                                       position(dims[d].origin)))});
            }
            factor.levels.push_back(std::move(level));
        }
        m_lines.push_back(fmt::format("lhs {}: {} samples (seed {})", join(keys), n, stream));
        m_design.factors.push_back(std::move(factor));
    }

    std::string m_file;
    std::uint64_t m_seed;
    study::Design m_design;
    std::vector<ValueRef> m_values;
    std::map<std::string, YAML::Mark> m_swept_at;
    std::vector<std::string> m_order;
    std::vector<std::string> m_lines;
};

std::string indent(const std::string& text, std::size_t by) {
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        out += (line.empty() ? "" : std::string(by, ' ') + line) + "\n";
    return out;
}

std::string emit(const YAML::Node& node) {
    YAML::Emitter out;
    out << node;
    return out.c_str();
}

std::string settings_text(const std::vector<study::Setting>& settings,
                          const std::vector<ValueRef>& values) {
    std::string out;
    for (const study::Setting& s : settings) {
        if (!out.empty()) out += ", ";
        out += s.key + " = " + value_text(values[s.value].node);
    }
    return out;
}

// The canonical value text (flatten's) of each of `keys` in the case, in the order of `keys`.
std::vector<std::string> swept_values(const model::CaseSpec& spec,
                                      const std::vector<std::string>& keys) {
    const Parameters all = flatten(spec);
    std::vector<std::string> out;
    for (const std::string& key : keys)
        for (const auto& [name, value] : all)
            if (name == key) out.push_back(value);
    return out;
}

// The `flutter:` block (grammar in study_config.hpp).
study::FlutterSettings read_flutter(const Entry& block, const std::string& file) {
    const std::string expected =
        "{speed: {min: U_MIN, max: U_MAX}, tolerance: REL, scan: N, max_evaluations: N}";
    if (!block.value.IsMap())
        fail(file, block.value.IsNull() ? block.key.Mark() : block.value.Mark(),
             fmt::format("flutter must be a map, got {}", describe(block.value)), expected);
    study::FlutterSettings f;
    const std::vector<Entry> keys =
        entries(block.value, file, "flutter",
                {"speed", "tolerance", "scan", "max_evaluations", "max_alpha_deg"});
    const Entry* speed = find(keys, "speed");
    if (speed == nullptr)
        fail(file, block.key.Mark(), "the flutter block has no speed range",
             "speed: {min: U_MIN, max: U_MAX} (flow.u_inf searched, m/s)");
    if (!speed->value.IsMap())
        fail(file, speed->value.Mark(),
             fmt::format("flutter.speed must be a map, got {}", describe(speed->value)),
             "{min: U_MIN, max: U_MAX} [m/s]");
    const std::vector<Entry> range = entries(speed->value, file, "flutter.speed", {"min", "max"});
    const Entry* lo = find(range, "min");
    const Entry* hi = find(range, "max");
    if (lo == nullptr || hi == nullptr)
        fail(file, speed->value.Mark(),
             fmt::format("flutter.speed needs both min and max, got no {}",
                         lo == nullptr ? "min" : "max"),
             "{min: U_MIN, max: U_MAX} [m/s]");
    f.speed_min = real_value(lo->value, file, "flutter.speed.min");
    f.speed_max = real_value(hi->value, file, "flutter.speed.max");
    if (f.speed_min <= 0.0)
        fail(file, lo->value.Mark(),
             fmt::format("flutter.speed.min must be > 0, got {}", lo->value.Scalar()),
             "a positive free-stream speed [m/s]");
    if (f.speed_max <= f.speed_min)
        fail(file, hi->value.Mark(),
             fmt::format("flutter.speed.max ({}) must exceed flutter.speed.min ({})",
                         hi->value.Scalar(), lo->value.Scalar()),
             "min < max");
    if (const Entry* t = find(keys, "tolerance")) {
        f.tolerance = real_value(t->value, file, "flutter.tolerance");
        if (!(f.tolerance > 0.0 && f.tolerance <= 0.5))
            fail(file, t->value.Mark(),
                 fmt::format("flutter.tolerance must be in (0, 0.5], got {}", t->value.Scalar()),
                 "a relative tolerance on the flutter speed, e.g. 0.01");
    }
    if (const Entry* n = find(keys, "scan")) {
        f.scan = static_cast<std::size_t>(integer_value(n->value, file, "flutter.scan", 2));
        if (f.scan > 100)
            fail(file, n->value.Mark(), fmt::format("flutter.scan must be <= 100, got {}", f.scan),
                 "an integer in 2..100");
    }
    f.max_evaluations = std::max<std::size_t>(f.max_evaluations, f.scan + 4);
    if (const Entry* n = find(keys, "max_evaluations")) {
        f.max_evaluations = static_cast<std::size_t>(integer_value(
            n->value, file, "flutter.max_evaluations", static_cast<std::int64_t>(f.scan)));
        if (f.max_evaluations > 1000)
            fail(file, n->value.Mark(),
                 fmt::format("flutter.max_evaluations must be <= 1000, got {}", f.max_evaluations),
                 "an integer in scan..1000");
    }
    if (const Entry* a = find(keys, "max_alpha_deg")) {
        f.max_alpha_deg = real_value(a->value, file, "flutter.max_alpha_deg");
        if (!(f.max_alpha_deg > 0.0 && f.max_alpha_deg <= 90.0))
            fail(file, a->value.Mark(),
                 fmt::format("flutter.max_alpha_deg must be in (0, 90], got {}", a->value.Scalar()),
                 "the pitch excursion [deg] that ends an evaluation as diverged, e.g. 10");
    }
    return f;
}

// Checks and completes a boundary point of a flutter study: an aeroelastic case with something
// to decay from, set about alpha_e = 0 unless given, its divergence guard at most
// flutter.max_alpha_deg.
void prepare_flutter_point(model::CaseSpec& spec, const study::FlutterSettings& flutter,
                           const std::string& file, const Entry& block, const std::string& where) {
    if (const std::optional<study::PointProblem> problem =
            study::prepare_flutter_point(spec, flutter, where))
        fail(file, block.key.Mark(), problem->message, problem->expected);
}

// bifurcation.parameter: a case key that defines the case and that the continuation may vary.
std::string read_bifurcation_parameter(const Entry& parameter, const std::string& file) {
    std::string key = string_value(parameter.value, file, "bifurcation.parameter");
    if (!is_case_key(key) || !study::is_identity_key(key) || key == "solver.t_end" ||
        key.starts_with("motion.initial."))
        fail(file, parameter.value.Mark(),
             fmt::format("bifurcation.parameter '{}' is not a case key the continuation can "
                         "vary{}",
                         key, detail::did_you_mean(closest_case_key(key))),
             "a dotted case key that defines the case, e.g. flow.u_inf (not solver.t_end or "
             "motion.initial.*, which the continuation sets)");
    return key;
}

study::BifurcationDirection read_bifurcation_direction(const Entry& d, const std::string& file) {
    const std::string text = string_value(d.value, file, "bifurcation.direction");
    if (text == "up") return study::BifurcationDirection::up;
    if (text == "down") return study::BifurcationDirection::down;
    if (text != "up_down")
        fail(file, d.value.Mark(),
             fmt::format("bifurcation.direction must be up, down or up_down, got '{}'", text),
             "up, down or up_down");
    return study::BifurcationDirection::up_down;
}

// bifurcation.settle into b: cycles, tolerance, max_time (required), floor_deg.
void read_bifurcation_settle(const Entry& settle, const std::string& file,
                             study::BifurcationSettings& b) {
    if (!settle.value.IsMap())
        fail(file, settle.value.IsNull() ? settle.key.Mark() : settle.value.Mark(),
             fmt::format("bifurcation.settle must be a map, got {}", describe(settle.value)),
             "{cycles: N, tolerance: REL, max_time: T}");
    const std::vector<Entry> st = entries(settle.value, file, "bifurcation.settle",
                                          {"cycles", "tolerance", "max_time", "floor_deg"});
    const Entry* max_time = find(st, "max_time");
    if (max_time == nullptr)
        fail(file, settle.key.Mark(), "bifurcation.settle has no max_time",
             "the simulated time one parameter value may take at most [s], e.g. max_time: 40.0");
    for (const Entry& e : st) {
        const std::string what = "bifurcation.settle." + e.name;
        if (e.name == "cycles") {
            b.cycles = static_cast<std::size_t>(integer_value(e.value, file, what, 1));
            if (b.cycles > 10000)
                fail(file, e.value.Mark(),
                     fmt::format("{} must be <= 10000, got {}", what, b.cycles),
                     "a number of periods per segment, e.g. 10");
            continue;
        }
        const double v = real_value(e.value, file, what);
        const bool bad = e.name == "tolerance" ? !(v > 0.0 && v < 1.0) : !(v > 0.0);
        if (bad)
            fail(file, e.value.Mark(),
                 fmt::format("{} must be {}, got {}", what,
                             e.name == "tolerance" ? "in (0, 1)" : "> 0", e.value.Scalar()),
                 e.name == "tolerance" ? "a relative amplitude change, e.g. 0.005"
                                       : "a positive number");
        if (e.name == "tolerance") b.tolerance = v;
        if (e.name == "max_time") b.max_time = v;
        if (e.name == "floor_deg") b.floor_deg = v;
    }
}

// bifurcation.perturbation: what is added to motion.initial of a branch's first case.
model::InitialSpec read_bifurcation_perturbation(const Entry& pert, const std::string& file) {
    if (!pert.value.IsMap())
        fail(file, pert.value.IsNull() ? pert.key.Mark() : pert.value.Mark(),
             fmt::format("bifurcation.perturbation must be a map, got {}", describe(pert.value)),
             "{alpha_deg: DEG, Hz: M, ...}: added to motion.initial of a branch's first case");
    model::InitialSpec i{};
    for (const Entry& e : entries(pert.value, file, "bifurcation.perturbation",
                                  {"alpha_deg", "Hz", "Hx", "alpha_dot_deg", "Hz_dot", "Hx_dot"})) {
        const double v = real_value(e.value, file, "bifurcation.perturbation." + e.name);
        double* field = e.name == "alpha_deg"       ? &i.alpha_deg
                        : e.name == "Hz"            ? &i.Hz
                        : e.name == "Hx"            ? &i.Hx
                        : e.name == "alpha_dot_deg" ? &i.alpha_dot_deg
                        : e.name == "Hz_dot"        ? &i.Hz_dot
                                                    : &i.Hx_dot;
        *field = v;
    }
    return i;
}

// The `bifurcation:` block without its values (grammar in study_config.hpp); the parameter is
// checked against the sweep in read_bifurcation_values.
study::BifurcationSettings read_bifurcation(const Entry& block, const std::string& file) {
    const std::string expected =
        "{parameter: KEY, values: VALUES, direction: up|down|up_down, settle: {cycles: N, "
        "tolerance: REL, max_time: T}, perturbation: {alpha_deg: DEG}}";
    if (!block.value.IsMap())
        fail(file, block.value.IsNull() ? block.key.Mark() : block.value.Mark(),
             fmt::format("bifurcation must be a map, got {}", describe(block.value)), expected);
    const std::vector<Entry> items =
        entries(block.value, file, "bifurcation",
                {"parameter", "values", "direction", "settle", "perturbation"});
    study::BifurcationSettings b;
    for (const char* required : {"parameter", "values", "settle"})
        if (find(items, required) == nullptr)
            fail(file, block.key.Mark(), fmt::format("the bifurcation block has no {}", required),
                 expected);
    b.parameter = read_bifurcation_parameter(*find(items, "parameter"), file);
    if (const Entry* d = find(items, "direction"))
        b.direction = read_bifurcation_direction(*d, file);
    read_bifurcation_settle(*find(items, "settle"), file, b);
    if (const Entry* pert = find(items, "perturbation"))
        b.perturbation = read_bifurcation_perturbation(*pert, file);
    return b;
}

// The `limits:` block (StudyLimits).
StudyLimits read_limits(const Entry& block, const std::string& file) {
    const std::string expected = "{max_steps: N, max_case_memory_mb: MB, max_cases: N}";
    StudyLimits limits;
    if (block.value.IsNull()) return limits;
    if (!block.value.IsMap())
        fail(file, block.value.Mark(),
             fmt::format("limits must be a map, got {}", describe(block.value)), expected);
    for (const Entry& e :
         entries(block.value, file, "limits", {"max_steps", "max_case_memory_mb", "max_cases"})) {
        if (e.name == "max_steps")
            limits.max_steps = integer_value(e.value, file, "limits.max_steps", 1);
        if (e.name == "max_cases")
            limits.max_cases =
                static_cast<std::size_t>(integer_value(e.value, file, "limits.max_cases", 1));
        if (e.name == "max_case_memory_mb") {
            limits.max_case_memory_mb = real_value(e.value, file, "limits.max_case_memory_mb");
            if (!(limits.max_case_memory_mb > 0.0))
                fail(file, e.value.Mark(),
                     fmt::format("limits.max_case_memory_mb must be > 0, got {}", e.value.Scalar()),
                     "a positive size in MB");
        }
    }
    return limits;
}

// Where a case's solver.t_end (or dt) comes from: the swept value that set it, else the base.
YAML::Mark solver_mark(const YAML::Node& base, const std::vector<study::Setting>& settings,
                       const std::vector<ValueRef>& values, const YAML::Mark& fallback) {
    for (const char* key : {"solver.t_end", "solver.dt"})
        for (const study::Setting& s : settings)
            if (s.key == key) {
                const ValueRef& ref = values[s.value];
                return ref.path.empty() ? ref.origin : ref.node.Mark();
            }
    const YAML::Node& b = base;
    if (b.IsMap() && b["solver"].IsMap()) {
        for (const char* key : {"t_end", "dt"}) {
            const YAML::Node n = b["solver"][key];
            if (n.IsDefined() && !n.Mark().is_null()) return n.Mark();
        }
    }
    return fallback;
}

void check_limits(const model::CaseSpec& spec, const StudyLimits& limits, const std::string& file,
                  const YAML::Node& base, const std::vector<study::Setting>& settings,
                  const std::vector<ValueRef>& values, const YAML::Mark& fallback, std::size_t k) {
    const double steps = study::step_count(spec);
    const double memory_mb = study::expected_memory(spec) / 1.0e6;
    const std::string where = settings.empty() ? std::string()
                                               : fmt::format(" (case #{} of the sweep: {})", k,
                                                             settings_text(settings, values));
    if (steps > static_cast<double>(limits.max_steps))
        fail(file, solver_mark(base, settings, values, fallback),
             fmt::format("solver.t_end / solver.dt = {:.4g} / {:.4g} = {:.4g} steps, over "
                         "limits.max_steps = {}{}",
                         spec.solver.t_end, spec.solver.dt, steps, limits.max_steps, where),
             "fewer steps (a larger dt or a shorter t_end), a larger limits.max_steps, or "
             "--ignore-limits");
    if (memory_mb > limits.max_case_memory_mb)
        fail(file, solver_mark(base, settings, values, fallback),
             fmt::format("a case of {:.4g} steps needs about {:.0f} MB (vortex arrays, "
                         "histories, wake snapshot), over limits.max_case_memory_mb = {}{}",
                         steps, memory_mb, limits.max_case_memory_mb, where),
             "fewer steps, a larger limits.max_case_memory_mb, or --ignore-limits");
}

// The values of the base that the sweep overrides: no case reads them, but a NaN or a bad value
// written in the file is an error wherever it is (detail::check_case_values).
void check_overridden(const YAML::Node& base, const std::vector<std::string>& swept,
                      const std::string& file) {
    try {
        detail::check_case_values(base, swept, file);
    } catch (const InputError& e) {
        throw InputError(e.file(), e.line(), e.column(),
                         e.problem() + " (in base, where the sweep overrides it)", e.expected());
    }
}

} // namespace

void check_case_limits(const model::CaseSpec& spec, const std::string& path,
                       const StudyLimits& limits) {
    YAML::Node root;
    try {
        root = YAML::Load(detail::read_input_file(path, "case"));
    } catch (const YAML::Exception&) {
        // The case was parsed already: a file that no longer parses has no better position.
    }
    const YAML::Mark first; // line 1, column 1
    check_limits(spec, limits, path, root, {}, {}, first, 0);
}

namespace {

// The one YAML document of a study file, a map.
YAML::Node study_root(const std::string& text, const std::string& filename) {
    std::vector<YAML::Node> documents;
    try {
        documents = YAML::LoadAll(text);
    } catch (const YAML::Exception& e) {
        fail(filename, e.mark, "invalid YAML: " + e.msg, "well-formed YAML");
    }
    if (documents.size() > 1)
        fail(filename, documents[1].Mark(), "a second YAML document ('---') in the study file",
             "one study per file");
    const std::string top_expected =
        "a map with the keys study (optional), base, sweep and/or flutter, limits (optional)";
    if (documents.empty() || documents.front().IsNull())
        throw InputError(filename, 0, 0, "the study file is empty", top_expected);
    const YAML::Node root = documents.front();
    if (!root.IsMap())
        fail(filename, root.Mark(), fmt::format("the study must be a map, got {}", describe(root)),
             top_expected);
    return root;
}

// The `study:` block (name, seed, description) into `study`.
void read_study_block(const Entry& meta, const std::string& filename, Study& study) {
    if (meta.value.IsNull()) return;
    if (!meta.value.IsMap())
        fail(filename, meta.value.Mark(),
             fmt::format("study must be a map, got {}", describe(meta.value)),
             "{name: TEXT, seed: INTEGER, description: TEXT}");
    for (const Entry& e : entries(meta.value, filename, "study", {"name", "seed", "description"})) {
        if (e.name == "name") {
            study.name = string_value(e.value, filename, "study.name");
            if (study.name.empty() || study.name.find_first_of("/\\\n") != std::string::npos)
                fail(filename, e.value.Mark(),
                     fmt::format("study.name '{}' is empty or has a '/', '\\' or newline",
                                 study.name),
                     "a non-empty one-line name");
        }
        if (e.name == "seed")
            study.seed =
                static_cast<std::uint64_t>(integer_value(e.value, filename, "study.seed", 0));
        if (e.name == "description")
            study.description = string_value(e.value, filename, "study.description");
    }
}

// The entries of a study file's top-level map and the sweep read from them.
struct StudyParts {
    const Entry* base = nullptr;
    const Entry* sweep = nullptr;
    const Entry* flutter = nullptr;
    const Entry* bifurcation = nullptr;
    YAML::Mark count_mark; // where an error about the cases as a whole points
};

// The case tree of case `settings` of the sweep: the base of a fresh parse of the text (YAML::
// Clone would reset the positions) with the case's overrides, so that each case sees only its
// own overrides and every error points into the file. The written values are taken from the
// same fresh tree: a node of another document would make yaml-cpp merge that document's whole
// memory into this one, per case.
YAML::Node case_tree(const std::string& text, const std::string& filename,
                     const std::vector<study::Setting>& settings,
                     const std::vector<ValueRef>& values) {
    const YAML::Node fresh_root = YAML::Load(text);
    // No `base:` (optional: all defaults): a fresh map, not the invalid node operator[]
    // gives for a missing key (assigning to that throws yaml-cpp's "invalid node").
    const YAML::Node given = fresh_root["base"];
    YAML::Node base = given.IsDefined() ? given : YAML::Node(YAML::NodeType::Map);
    for (const study::Setting& s : settings) {
        const ValueRef& ref = values[s.value];
        try {
            apply_override(base, s.key,
                           ref.path.empty() ? YAML::Node(ref.node.Scalar())
                                            : at_path(fresh_root, ref.path));
        } catch (const std::invalid_argument& e) {
            fail(filename, values[s.value].key_mark, e.what(),
                 "base to have maps where the swept key's groups are");
        }
    }
    return base;
}

// parse_case of case #k's tree, its errors completed with the case and, for a generated
// value (which has no position of its own), pointed at its generator.
model::CaseSpec parse_sweep_case(const YAML::Node& tree, const std::string& filename, std::size_t k,
                                 const std::vector<study::Setting>& settings,
                                 const std::vector<ValueRef>& values) {
    try {
        return parse_case(tree, filename);
    } catch (const InputError& e) {
        const std::string where =
            fmt::format("in case #{} of the sweep: {}", k, settings_text(settings, values));
        if (e.line() == 0) { // a generated value: point at its generator
            const ValueRef* culprit = nullptr;
            for (const study::Setting& s : settings)
                if (!values[s.value].generated.empty() &&
                    e.problem().find(s.key) != std::string::npos)
                    culprit = &values[s.value];
            for (const study::Setting& s : settings)
                if (culprit == nullptr && !values[s.value].generated.empty())
                    culprit = &values[s.value];
            if (culprit != nullptr) {
                const YAML::Mark& m = culprit->origin;
                throw InputError(
                    filename, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1,
                    e.problem() + " (" + culprit->generated + ", " + where + ")", e.expected());
            }
        }
        throw InputError(e.file(), e.line(), e.column(), e.problem() + " (" + where + ")",
                         e.expected());
    }
}

// The resolved study: the base in full when it is a valid case by itself.
std::string resolved_study_yaml(const Study& study, const StudyParts& parts,
                                const std::string& filename) {
    std::string base_text;
    const YAML::Node written_base =
        parts.base != nullptr ? parts.base->value : YAML::Node(YAML::NodeType::Null);
    try {
        base_text = to_yaml(parse_case(written_base, filename));
    } catch (const InputError&) {
        base_text = emit(written_base) + "\n";
    }
    YAML::Emitter meta;
    meta << YAML::BeginMap << YAML::Key << "name" << YAML::Value << study.name << YAML::Key
         << "seed" << YAML::Value << study.seed;
    if (!study.description.empty())
        meta << YAML::Key << "description" << YAML::Value << study.description;
    meta << YAML::EndMap;
    std::string out =
        fmt::format("# Resolved study, written by wakesweep {} from {}: {} {}.\n"
                    "# A study file itself: running it gives the same cases and ids. The base "
                    "has\n# every key; the sweep{} as given.\n",
                    library_version(), filename, study.case_count,
                    study.flutter ? "flutter boundary points" : "cases",
                    study.flutter ? " and the flutter block are" : " is") +
        "study:\n" + indent(meta.c_str(), 2) + "base:\n" + indent(base_text, 2);
    if (parts.sweep != nullptr) out += "sweep:\n" + indent(emit(parts.sweep->value), 2);
    if (parts.flutter != nullptr) out += "flutter:\n" + indent(emit(parts.flutter->value), 2);
    if (parts.bifurcation != nullptr)
        out += "bifurcation:\n" + indent(emit(parts.bifurcation->value), 2);
    return out;
}

// The number of cases of the sweep (1 without one: a flutter study's base), within the limits.
std::size_t checked_case_count(const Study& study, const StudyParts& parts,
                               const study::Design& design, const std::string& filename,
                               const StudyLoadOptions& options) {
    std::size_t count = 1;
    if (parts.sweep != nullptr) {
        try {
            count = study::case_count(design);
        } catch (const std::exception& e) {
            fail(filename, parts.sweep->key.Mark(), e.what(),
                 fmt::format("at most {} cases", study::k_max_cases));
        }
    }
    if (!options.ignore_limits && count > study.limits.max_cases)
        fail(filename, parts.count_mark,
             fmt::format("the sweep makes {} cases (the product of its factors), over "
                         "limits.max_cases = {}",
                         count, study.limits.max_cases),
             "a smaller sweep, a larger limits.max_cases, or --ignore-limits");
    return count;
}

// Each case of a study differs from the others: case c's id is new in `by_id` (case index by
// id), else an error at `mark` naming both cases (or an FNV-1a collision, when the study keeps
// its cases to compare them; a streamed study cannot tell).
void check_new_id(std::unordered_map<std::string, std::size_t>& by_id, const Study& study,
                  const StudyCase& c, const Parameters& parameters, bool streamed,
                  const std::string& filename, const YAML::Mark& mark,
                  const std::string& settings_line) {
    const std::size_t k = c.index;
    if (const auto [first, inserted] = by_id.emplace(c.id, k); !inserted) {
        const bool same =
            streamed
                ? true
                : study::canonical_text(canonical_parameters(study.cases[first->second].spec)) ==
                      study::canonical_text(parameters);
        fail(filename, mark,
             same ? fmt::format("cases #{} and #{} of the sweep are the same case (id {}): "
                                "#{} sets {}",
                                first->second, k, c.id, k, settings_line)
                  : fmt::format("cases #{} and #{} have different parameters but the same "
                                "hash {} (an FNV-1a collision)",
                                first->second, k, c.id),
             "every case of a study to differ in a key that defines it");
    }
}

// The values of the bifurcation's parameter (SweepReader::parameter_values), checked (numbers,
// distinct, the parameter not swept) and sorted increasing into `b.values`; their value refs in
// that order.
std::vector<std::size_t> bifurcation_values(SweepReader& reader, study::BifurcationSettings& b,
                                            const Entry& block, const std::string& filename) {
    const std::vector<Entry> items = entries(block.value, filename, "bifurcation", {});
    const Entry* values = find(items, "values");
    if (const auto at = reader.swept_at().find(b.parameter); at != reader.swept_at().end())
        fail(filename, find(items, "parameter")->value.Mark(),
             fmt::format("bifurcation.parameter '{}' is also swept (at {})", b.parameter,
                         position(at->second)),
             "the continuation parameter only in the bifurcation block");
    std::vector<std::size_t> refs = reader.parameter_values(
        *values, b.parameter, Path{std::string("bifurcation"), std::string("values")});
    std::vector<std::pair<double, std::size_t>> sorted;
    for (const std::size_t r : refs) {
        const ValueRef& v = reader.values()[r];
        const YAML::Mark at = v.path.empty() ? v.origin : v.node.Mark();
        double x = 0.0;
        try {
            x = real_value(v.node, filename, "a value of bifurcation.values");
        } catch (const InputError& e) {
            throw InputError(filename, at.is_null() ? 0 : at.line + 1,
                             at.is_null() ? 0 : at.column + 1, e.problem(), e.expected());
        }
        for (const auto& [y, other] : sorted)
            if (y == x)
                fail(filename, at, fmt::format("bifurcation.values has {} twice", v.node.Scalar()),
                     "distinct values");
        sorted.emplace_back(x, r);
    }
    std::sort(sorted.begin(), sorted.end());
    refs.clear();
    b.values.clear();
    for (const auto& [x, r] : sorted) {
        b.values.push_back(x);
        refs.push_back(r);
    }
    return refs;
}

// Point k of a bifurcation study at each value of its parameter: the case of the sweep's
// settings plus the parameter, parsed (errors located), aeroelastic.
std::vector<model::CaseSpec>
bifurcation_point(const std::string& text, const std::string& filename, std::size_t k,
                  const std::vector<study::Setting>& settings, const std::vector<ValueRef>& values,
                  const std::vector<std::size_t>& refs, const Entry& block) {
    const std::vector<Entry> items = entries(block.value, filename, "bifurcation", {});
    const std::string parameter = find(items, "parameter")->value.Scalar();
    std::vector<model::CaseSpec> out;
    for (const std::size_t r : refs) {
        std::vector<study::Setting> with = settings;
        with.push_back(study::Setting{parameter, r});
        const YAML::Node tree = case_tree(text, filename, with, values);
        model::CaseSpec spec = parse_sweep_case(tree, filename, k, with, values);
        if (spec.motion.type != model::MotionType::aeroelastic)
            fail(filename, block.key.Mark(),
                 fmt::format("a bifurcation map needs an aeroelastic case, got motion.type "
                             "prescribed (case #{} of the sweep)",
                             k),
                 "base with motion.type: aeroelastic");
        out.push_back(std::move(spec));
    }
    return out;
}

} // namespace

Study parse_study_text(const std::string& text, const std::string& filename,
                       const StudyLoadOptions& options) {
    const YAML::Node root = study_root(text, filename);
    const std::vector<Entry> top =
        entries(root, filename, "the study file",
                {"study", "base", "sweep", "flutter", "bifurcation", "limits"});
    Study study;
    study.file = filename;
    study.name = std::filesystem::path(filename).stem().string();
    if (const Entry* meta = find(top, "study")) read_study_block(*meta, filename, study);
    if (const Entry* limits = find(top, "limits")) study.limits = read_limits(*limits, filename);
    StudyParts parts{find(top, "base"), find(top, "sweep"), find(top, "flutter"),
                     find(top, "bifurcation"), root.Mark()};
    if (parts.flutter != nullptr && parts.bifurcation != nullptr)
        fail(filename, parts.bifurcation->key.Mark(),
             "a study has either a flutter block or a bifurcation block, not both",
             "one study per kind");
    if (parts.base != nullptr && !parts.base->value.IsNull() && !parts.base->value.IsMap())
        fail(filename, parts.base->value.Mark(),
             fmt::format("base must be a case (a map), got {}", describe(parts.base->value)),
             "a map with the keys of a case file");
    if (parts.sweep == nullptr && parts.flutter == nullptr && parts.bifurcation == nullptr)
        fail(filename, root.Mark(), "the study has no sweep",
             "a 'sweep:' map with at least one of grid, zip, list, lhs (or a 'flutter:' block)");
    if (parts.sweep != nullptr) parts.count_mark = parts.sweep->key.Mark();
    if (parts.flutter != nullptr) study.flutter = read_flutter(*parts.flutter, filename);
    if (parts.bifurcation != nullptr)
        study.bifurcation = read_bifurcation(*parts.bifurcation, filename);

    SweepReader reader(filename, study.seed);
    if (parts.sweep != nullptr) reader.read(parts.sweep->key, parts.sweep->value);
    if (parts.base != nullptr) check_overridden(parts.base->value, reader.swept_keys(), filename);
    const study::Design& design = reader.design();
    const std::vector<ValueRef>& values = reader.values();
    const std::size_t count = checked_case_count(study, parts, design, filename, options);
    study.case_count = count;
    if (study.flutter) {
        if (const auto u = reader.swept_at().find("flow.u_inf"); u != reader.swept_at().end())
            fail(filename, u->second,
                 "flow.u_inf is swept in a flutter study, whose search sets it",
                 "the other parameters in the sweep; the speed range in flutter.speed");
    }

    std::vector<std::size_t> parameter_refs; // the bifurcation's values, increasing
    if (study.bifurcation) {
        parameter_refs =
            bifurcation_values(reader, *study.bifurcation, *parts.bifurcation, filename);
        if (parts.base != nullptr)
            check_overridden(parts.base->value, {study.bifurcation->parameter}, filename);
    }
    study.swept_keys = reader.swept_keys();
    study.factors = reader.factor_lines();
    if (!options.on_case) study.cases.reserve(count);
    std::unordered_map<std::string, std::size_t> by_id;
    for (std::size_t k = 0; k < count; ++k) {
        const std::vector<study::Setting> settings = parts.sweep != nullptr
                                                         ? study::case_settings(design, k)
                                                         : std::vector<study::Setting>{};
        const YAML::Node base = case_tree(text, filename, settings, values);
        StudyCase c;
        c.index = k;
        c.spec = parse_sweep_case(base, filename, k, settings, values);
        if (study.flutter)
            prepare_flutter_point(c.spec, *study.flutter, filename, *parts.flutter,
                                  parts.sweep != nullptr
                                      ? fmt::format(" (case #{} of the sweep: {})", k,
                                                    settings_text(settings, values))
                                      : std::string());
        if (study.bifurcation)
            study.bifurcation_specs.push_back(bifurcation_point(
                text, filename, k, settings, reader.values(), parameter_refs, *parts.bifurcation));
        if (!options.ignore_limits)
            check_limits(c.spec, study.limits, filename, base, settings, values, parts.count_mark,
                         k);
        const Parameters parameters = canonical_parameters(c.spec);
        c.id = study::case_hash(parameters);
        check_new_id(by_id, study, c, parameters, static_cast<bool>(options.on_case), filename,
                     parts.count_mark, settings_text(settings, values));
        c.swept = swept_values(c.spec, study.swept_keys);
        if (options.on_case)
            options.on_case(study, c);
        else
            study.cases.push_back(std::move(c));
    }
    study.resolved_yaml = resolved_study_yaml(study, parts, filename);
    return study;
}

StudyCase evaluation_case(const model::CaseSpec& spec, std::size_t index,
                          const std::vector<std::string>& keys) {
    StudyCase c;
    c.index = index;
    c.spec = spec;
    c.id = study::case_hash(canonical_parameters(c.spec));
    c.swept = swept_values(c.spec, keys);
    return c;
}

StudyCase continuation_case(const model::CaseSpec& spec, std::size_t index,
                            const std::vector<std::string>& keys, const std::string& restart_id) {
    StudyCase c = evaluation_case(spec, index, keys);
    if (!restart_id.empty()) {
        Parameters parameters = canonical_parameters(spec);
        parameters.emplace_back("restart.from", restart_id);
        c.id = study::case_hash(parameters);
    }
    return c;
}

std::vector<std::string> bifurcation_evaluation_keys(const Study& study) {
    std::vector<std::string> keys = study.swept_keys;
    if (study.bifurcation) keys.push_back(study.bifurcation->parameter);
    keys.emplace_back("solver.t_end");
    return keys;
}

StudyCase flutter_evaluation(const Study& study, std::size_t point, double speed,
                             std::size_t index) {
    if (point >= study.cases.size())
        throw std::out_of_range("flutter_evaluation: no such boundary point");
    model::CaseSpec spec = study.cases[point].spec;
    spec.flow.u_inf = speed;
    return evaluation_case(spec, index, flutter_evaluation_keys(study));
}

std::vector<std::string> flutter_evaluation_keys(const Study& study) {
    std::vector<std::string> keys = study.swept_keys;
    keys.emplace_back("flow.u_inf");
    return keys;
}

Study load_study(const std::string& path, const StudyLoadOptions& options) {
    return parse_study_text(detail::read_input_file(path, "study"), path, options);
}

} // namespace wakesweep::io
