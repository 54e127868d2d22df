#include "wakesweep/io/config.hpp"

#include "case_values.hpp"
#include "yaml_messages.hpp"
#include "yaml_scalars.hpp"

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
    v.integer("solver.far_wake.skip", n.far_wake.skip, 0);
    v.integer("solver.far_wake.max_vortices", n.far_wake.max_vortices, 0);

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
// Scalars, suggestions and messages: the scalar layer shared with study files (yaml_scalars.hpp)
// ---------------------------------------------------------------------------------------------

using detail::closest;
using detail::describe;
using detail::did_you_mean;
using detail::fail;
using detail::format_real;
using detail::lower;
using detail::typo_allowance;

// The closest of the names of an enumeration (closest() on their copies).
template <std::size_t N>
std::optional<std::string> closest_name(std::string_view word,
                                        const std::array<std::string_view, N>& names) {
    return closest(word, std::vector<std::string>(names.begin(), names.end()));
}

std::string last_component(std::string_view key) {
    const std::size_t dot = key.rfind('.');
    return std::string(dot == std::string_view::npos ? key : key.substr(dot + 1));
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
    const detail::MapContext context{prefix.empty() ? "" : "'" + prefix + "'", prefix, valid_keys};
    for (const detail::MapEntry& entry : detail::unique_entries(map, file, context)) {
        const YAML::Node& key = entry.key;
        const YAML::Node& value = entry.value;
        const std::string& name = entry.name;
        const std::string path = join_key(prefix, name);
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

    // A null value is reported at its key; the number itself by the scalar layer.
    const YAML::Node& value_of(std::string_view key, const Given& g,
                               const std::string& expected) const {
        if (g.value.IsNull())
            fail(file, g.key.Mark(), fmt::format("{} has no value", key), expected);
        return g.value;
    }

    double read_real(std::string_view key, const Given& g, Bound bound) const {
        const std::string expected = expected_real(bound);
        const YAML::Node& v = value_of(key, g, expected);
        const double value = detail::finite_real(v, file, key, expected);
        if (!within(bound, value))
            fail(file, v.Mark(),
                 fmt::format("{} must be {} {}, got {}", key,
                             bound.kind == Bound::Kind::greater ? ">" : ">=", bound.limit,
                             v.Scalar()),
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
        const YAML::Node& v = value_of(key, *g, fmt::format("an integer >= {}", min));
        value = static_cast<int>(detail::bounded_integer(v, file, key, min, detail::k_int_range));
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
                             did_you_mean(closest_name(v.Scalar(), names))),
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
                                 did_you_mean(closest_name(entry.Scalar(), k_dof_names))),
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
    // skip 0 is the far wake as it was before the key existed (neighbours only): such a case
    // keeps its id.
    if (spec.solver.far_wake.skip == 0)
        std::erase_if(out, [](const auto& kv) { return kv.first == "solver.far_wake.skip"; });
    // max_vortices 0 is the spacing law, as before the key existed: such a case keeps its id.
    if (spec.solver.far_wake.max_vortices == 0)
        std::erase_if(out,
                      [](const auto& kv) { return kv.first == "solver.far_wake.max_vortices"; });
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

namespace {

// The pair of `map` whose key is `name` (the first, as yaml-cpp's lookup), or nullopt.
std::optional<Given> pair_named(const YAML::Node& map, const std::string& name) {
    for (const auto& pair : map)
        if (pair.first.IsScalar() && pair.first.Scalar() == name)
            return Given{pair.first, pair.second};
    return std::nullopt;
}

// The leaf at parts[i..] of a tree of maps, or nullopt. (Nodes are never assigned here: a
// YAML::Node's operator= overwrites the node it refers to, in the tree.)
std::optional<Given> leaf_at(const YAML::Node& tree, const std::vector<std::string>& parts,
                             std::size_t i) {
    if (!tree.IsMap()) return std::nullopt;
    std::optional<Given> pair = pair_named(tree, parts[i]);
    if (!pair || i + 1 == parts.size()) return pair;
    return leaf_at(pair->value, parts, i + 1);
}

} // namespace

void detail::check_case_values(const YAML::Node& tree, const std::vector<std::string>& keys,
                               const std::string& file) {
    GivenMap given;
    for (const std::string& key : keys)
        if (is_case_key(key))
            if (std::optional<Given> at = leaf_at(tree, split_key(key), 0)) given.emplace(key, *at);
    CaseSpec scratch;
    const Reader reader{file, given};
    visit_schema(scratch, reader);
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
