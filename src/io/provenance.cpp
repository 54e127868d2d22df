#include "wakesweep/io/provenance.hpp"

#include "wakesweep/git_commit.h"

#include <fmt/chrono.h>
#include <fmt/core.h>

#include <chrono>
#include <ctime>
#include <mutex>

#ifndef WAKESWEEP_VERSION
#define WAKESWEEP_VERSION "unknown"
#endif
#ifndef WAKESWEEP_GIT_COMMIT
#define WAKESWEEP_GIT_COMMIT "unknown"
#endif

namespace wakesweep::io {

namespace {
std::mutex g_mutex;
std::string g_command_line; // guarded by g_mutex

// A shell-readable rendering of one argument (quoted when it has blanks or quotes).
std::string quoted(const std::string& arg) {
    if (!arg.empty() && arg.find_first_of(" \t\n'\"\\$`") == std::string::npos) return arg;
    std::string out = "'";
    for (const char c : arg) {
        if (c == '\'')
            out.append("'\\''");
        else
            out.push_back(c);
    }
    out.push_back('\'');
    return out;
}
} // namespace

std::string library_version() {
    return WAKESWEEP_VERSION;
}

std::string program_version() {
    return WAKESWEEP_VERSION;
}

std::string git_commit() {
    return WAKESWEEP_GIT_COMMIT;
}

std::string build_id() {
    const std::string commit = git_commit();
    return commit == "unknown" ? program_version() : program_version() + "+" + commit;
}

std::string version_text() {
    return fmt::format("wakesweep {} (git {})", program_version(), git_commit());
}

void set_command_line(int argc, const char* const* argv) {
    std::string line;
    for (int i = 0; i < argc; ++i) {
        std::string arg = argv[i] == nullptr ? std::string() : std::string(argv[i]);
        if (i == 0) {
            const auto slash = arg.find_last_of('/');
            if (slash != std::string::npos) arg = arg.substr(slash + 1);
        }
        if (i > 0) line.push_back(' ');
        line.append(quoted(arg));
    }
    const std::lock_guard<std::mutex> lock(g_mutex);
    g_command_line = line;
}

std::string history_line() {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm utc{};
    ::gmtime_r(&now, &utc);
    std::string command;
    {
        const std::lock_guard<std::mutex> lock(g_mutex);
        command = g_command_line;
    }
    return fmt::format("{:%Y-%m-%dT%H:%M:%SZ} {}{}", utc, version_text(),
                       command.empty() ? std::string() : ": " + command);
}

void write_provenance(const hdf5::AttributeHolder& holder) {
    holder.set_attribute("Conventions", k_conventions);
    holder.set_attribute("history", history_line());
    holder.set_attribute("wakesweep_git_commit", git_commit());
    holder.set_attribute("wakesweep_build", build_id());
}

std::string stored_build_id(const std::string& path) noexcept {
    try {
        if (!hdf5::File::is_hdf5(path)) return {};
        const hdf5::File file = hdf5::File::open_read_only(path);
        for (const std::string& name : file.attribute_names())
            if (name == "wakesweep_build") return file.string_attribute(name);
        return {};
    } catch (...) {
        return {};
    }
}

} // namespace wakesweep::io
