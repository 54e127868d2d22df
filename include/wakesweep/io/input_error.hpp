#pragma once
// The one error type of the input layer: a problem in a user's file, located in it.
// what() is "FILE:LINE:COL: error: <problem>; expected <expectation>" (LINE and COL 1-based),
// the format compilers use, so editors and CI logs jump to the spot. When the offending node
// has no position (a node built in code, e.g. a study override, or a file that cannot be
// read) LINE:COL is left out: "FILE: error: ...".

#include <stdexcept>
#include <string>
#include <utility>

namespace wakesweep::io {

class InputError : public std::runtime_error {
  public:
    // line, column: 1-based position in file; 0 = unknown (left out of what()).
    InputError(std::string file, int line, int column, std::string problem, std::string expected)
        : std::runtime_error(format(file, line, column, problem, expected)),
          m_file(std::move(file)), m_line(line), m_column(column), m_problem(std::move(problem)),
          m_expected(std::move(expected)) {}

    const std::string& file() const noexcept { return m_file; }
    int line() const noexcept { return m_line; }     // 1-based; 0 = unknown
    int column() const noexcept { return m_column; } // 1-based; 0 = unknown
    const std::string& problem() const noexcept { return m_problem; }
    const std::string& expected() const noexcept { return m_expected; }

  private:
    static std::string format(const std::string& file, int line, int column,
                              const std::string& problem, const std::string& expected) {
        // append() rather than "literal" + std::string: g++ 12 -Wrestrict false positive
        std::string out = file;
        if (line > 0 && column > 0)
            out.append(":").append(std::to_string(line)).append(":").append(std::to_string(column));
        return out.append(": error: ").append(problem).append("; expected ").append(expected);
    }

    std::string m_file;
    int m_line;
    int m_column;
    std::string m_problem;
    std::string m_expected;
};

} // namespace wakesweep::io
