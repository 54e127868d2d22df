#pragma once
// Message helpers shared by the case-file and study-file parsers (private to io): the
// located InputError, a node's position and a short description of what a node is.

#include "wakesweep/io/input_error.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace wakesweep::io::detail {

[[noreturn]] inline void fail(const std::string& file, const YAML::Mark& mark, std::string problem,
                              std::string expected) {
    const int line = mark.is_null() ? 0 : mark.line + 1;
    const int column = mark.is_null() ? 0 : mark.column + 1;
    throw InputError(file, line, column, std::move(problem), std::move(expected));
}

inline std::string position(const YAML::Mark& mark) {
    return mark.is_null() ? std::string("an unknown position")
                          : fmt::format("{}:{}", mark.line + 1, mark.column + 1);
}

// What a node is, for "got ..." in messages.
inline std::string describe(const YAML::Node& node) {
    switch (node.Type()) {
    case YAML::NodeType::Null:
        return "no value";
    case YAML::NodeType::Map:
        return "a map";
    case YAML::NodeType::Sequence:
        return "a list";
    case YAML::NodeType::Scalar:
        if (node.Tag() == "!") return fmt::format("the quoted string '{}'", node.Scalar());
        return fmt::format("'{}'", node.Scalar());
    case YAML::NodeType::Undefined:
        break;
    }
    return "nothing";
}

// "a, b, c"
inline std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
    return out;
}

} // namespace wakesweep::io::detail
