#pragma once
// The bad-input corpora (tests/engine/data/bad_cases, bad_studies). Each file starts with
//   # expect: LINE:COL
//   # message: <substring> | <substring> ...
// and must be rejected with an InputError at exactly that position whose text holds every
// substring.

#include "wakesweep/io/input_error.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace wakesweep::testing {

struct ExpectedError {
    int line = 0;
    int column = 0;
    std::vector<std::string> messages;
};

// The .yaml files of a corpus directory, sorted.
inline std::vector<std::filesystem::path> corpus_files(const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
        if (entry.path().extension() == ".yaml") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

// The two header lines of a corpus file (REQUIREs them well formed).
inline ExpectedError read_expected_error(const std::filesystem::path& path) {
    std::ifstream in(path);
    std::string first, second;
    std::getline(in, first);
    std::getline(in, second);
    ExpectedError x;
    char colon = 0;
    std::istringstream expect(first);
    std::string hash, label;
    expect >> hash >> label >> x.line >> colon >> x.column;
    REQUIRE((hash == "#" && label == "expect:" && colon == ':' && x.line > 0 && x.column > 0));
    const std::string prefix = "# message: ";
    REQUIRE(second.rfind(prefix, 0) == 0);
    std::stringstream rest(second.substr(prefix.size()));
    for (std::string part; std::getline(rest, part, '|');) {
        part.erase(0, part.find_first_not_of(' '));
        part.erase(part.find_last_not_of(' ') + 1);
        x.messages.push_back(part);
    }
    REQUIRE_FALSE(x.messages.empty());
    return x;
}

// The error names the file, the position ("FILE:LINE:COL: error: ..." first) and every
// expected substring.
inline void check_rejection(const io::InputError& e, const std::filesystem::path& path,
                            const ExpectedError& x) {
    const std::string what = e.what();
    INFO(what);
    CHECK(e.file() == path.string());
    CHECK(e.line() == x.line);
    CHECK(e.column() == x.column);
    CHECK(what.rfind(path.string() + ":" + std::to_string(x.line) + ":" + std::to_string(x.column) +
                         ": error: ",
                     0) == 0);
    for (const std::string& m : x.messages) CHECK(what.find(m) != std::string::npos);
}

} // namespace wakesweep::testing
