#pragma once
// Message helpers shared by the case-file and study-file parsers (private to io): the
// located InputError, a node's position, a short description of what a node is, and the
// reading of an input file.

#include "utf8.hpp"

#include "wakesweep/io/input_error.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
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

// The whole text of an input file; an InputError without position when it cannot be opened or
// read. `kind` names the file in messages ("case", "study").
inline std::string read_input_file(const std::string& path, const char* kind) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw InputError(path, 0, 0,
                         fmt::format("cannot open the {} file ({})", kind, std::strerror(errno)),
                         fmt::format("a readable YAML {} file", kind));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
        throw InputError(path, 0, 0, fmt::format("cannot read the {} file", kind),
                         fmt::format("a readable YAML {} file", kind));
    std::string all = text.str();
    // Latin-1 or binary bytes would reach attributes declared UTF-8: refused where they are.
    if (const std::size_t at = first_bad_utf8(all); at != std::string::npos) {
        const std::size_t line_start = all.rfind('\n', at == 0 ? 0 : at - 1);
        const std::size_t begin = line_start == std::string::npos || at == 0 ? 0 : line_start + 1;
        const int line = 1 + static_cast<int>(std::count(
                                 all.begin(), all.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
        const int column = 1 + static_cast<int>(at - begin);
        throw InputError(path, line, column,
                         fmt::format("{} byte 0x{:02X} in the {} file",
                                     all[at] == '\0' ? "a NUL" : "a non-UTF-8",
                                     static_cast<unsigned char>(all[at]), kind),
                         "a text file in UTF-8");
    }
    return all;
}

} // namespace wakesweep::io::detail
