#pragma once
// The engine tests' way of running the `wakesweep` command: a scratch directory per test under
// the build tree, and the command run through /bin/sh with its output captured.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace wakesweep::test {

// BUILD/test-output/SUITE/NAME, emptied.
inline std::filesystem::path scratch_dir(const std::string& suite, const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::path(WAKESWEEP_BINARY_DIR) / "test-output" / suite / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// The whole content of a file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

struct CliResult {
    int code = -1;      // exit code; -1 when killed by a signal
    std::string output; // stdout and stderr
};

// `env_prefix wakesweep arguments` (e.g. env_prefix "SLURM_STEP_NUM_TASKS=4 "), the log kept
// in BUILD/test-output/SUITE/log-PID.txt.
inline CliResult run_cli(const std::string& suite, const std::string& arguments,
                         const std::string& env_prefix = "") {
    const std::filesystem::path log = std::filesystem::path(WAKESWEEP_BINARY_DIR) / "test-output" /
                                      suite / ("log-" + std::to_string(::getpid()) + ".txt");
    std::filesystem::create_directories(log.parent_path());
    const std::string command =
        env_prefix + "'" + WAKESWEEP_CLI + "' " + arguments + " > '" + log.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.output = read_text(log);
    return r;
}

} // namespace wakesweep::test
