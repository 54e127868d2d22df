#pragma once
// The study's CSV tables (summary.csv, flutter.csv, bifurcation.csv) read back in the engine
// tests: rows of fields, header first, RFC 4180 quotes.

#include <catch2/catch.hpp>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace wakesweep::test {

inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> row;
    std::string field;
    bool quoted = false;
    char c = 0;
    while (in.get(c)) {
        if (quoted) {
            if (c == '"') {
                if (in.peek() == '"') {
                    field += '"';
                    in.get(c);
                } else {
                    quoted = false;
                }
            } else {
                field += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            row.push_back(field);
            field.clear();
        } else if (c == '\n') {
            row.push_back(field);
            field.clear();
            rows.push_back(row);
            row.clear();
        } else {
            field += c;
        }
    }
    return rows;
}

// The index of the header's column `name` (a test failure if there is none).
inline std::size_t column(const std::vector<std::vector<std::string>>& csv,
                          const std::string& name) {
    for (std::size_t i = 0; i < csv.at(0).size(); ++i)
        if (csv[0][i] == name) return i;
    FAIL("no column " << name);
    return 0;
}

} // namespace wakesweep::test
