#pragma once
// The `wakesweep` command: each subcommand lives in its own src/cli/cmd_*.cpp and registers
// itself here, so main.cpp stays a dispatcher.

#include <CLI/CLI.hpp>

#include <functional>

namespace wakesweep::cli {

// Exit codes of every subcommand (docs/cli.md).
enum ExitCode : int {
    k_exit_ok = 0,          // every case completed or diverged
    k_exit_failed = 1,      // some case failed
    k_exit_bad_input = 2,   // the case or study file is invalid (nothing ran)
    k_exit_interrupted = 3, // stopped by SIGINT/SIGTERM; re-run the same command to resume
    k_exit_busy = 4,        // `run`: another run holds the output directory's lock (nothing ran)
};

// Adds a subcommand to `app`; the returned function runs it after parsing.
using CommandRunner = std::function<int()>;
struct Command {
    const char* name;
    CommandRunner (*add)(CLI::App& app);
};

void register_command(Command c);

// Installs SIGINT/SIGTERM handlers that set the flag (first signal) and returns it.
const std::atomic<bool>* install_stop_handlers();

} // namespace wakesweep::cli

// Registers a command at static-initialisation time from its translation unit.
#define WAKESWEEP_REGISTER_COMMAND(name, fn)                                                       \
    namespace {                                                                                    \
    const bool wakesweep_registered_##fn = [] {                                                    \
        ::wakesweep::cli::register_command({name, &fn});                                           \
        return true;                                                                               \
    }();                                                                                           \
    }
