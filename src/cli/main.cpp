#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/provenance.hpp"

#include <fmt/core.h>

#include <atomic>
#include <csignal>
#include <exception>
#include <map>
#include <string>
#include <vector>

namespace wakesweep::cli {

namespace {
std::vector<Command>& registry() {
    static std::vector<Command> commands;
    return commands;
}
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
    g_stop.store(true);
}
} // namespace

void register_command(Command c) {
    registry().push_back(c);
}

const std::atomic<bool>* install_stop_handlers() {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    return &g_stop;
}

} // namespace wakesweep::cli

int main(int argc, char** argv) {
    using namespace wakesweep::cli;
    CLI::App app{"wakesweep: nonlinear free-wake aeroelastic simulations of a typical section, "
                 "run by the thousand"};
    app.require_subcommand(1);
    wakesweep::io::set_command_line(argc, argv);
    app.set_version_flag("--version", wakesweep::io::version_text());
    std::map<CLI::App*, CommandRunner> runners;
    for (const Command& c : registry()) {
        CommandRunner run = c.add(app);
        runners[app.get_subcommand(c.name)] = std::move(run);
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : k_exit_bad_input;
    }
    for (auto& [sub, run] : runners)
        if (sub->parsed()) {
            try {
                return run();
            } catch (const std::exception& e) {
                fmt::print(stderr, "wakesweep: error: {}\n", e.what());
                return k_exit_failed;
            }
        }
    return k_exit_bad_input;
}
