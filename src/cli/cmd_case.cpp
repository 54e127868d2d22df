// `wakesweep case CASE.yaml -o OUT.h5 [--restart OLD.h5]`: one case, no study; with --restart
// it continues OLD's final state (docs/case-file.md, "Restart").
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/checkpoint_file.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/run_case.hpp"
#include "wakesweep/io/study_config.hpp"

#include <fmt/core.h>

#include <chrono>
#include <exception>
#include <optional>
#include <string>

namespace {

struct CaseArgs {
    std::string input;
    std::string output;
    bool ignore_limits = false;
    std::string restart; // OLD.h5 to continue from, or empty
};

// OLD's checkpoint when `spec` (from `input`) may continue it; otherwise prints why and gives
// nullopt.
std::optional<wakesweep::io::RestartSource> restart_source(const CaseArgs& args,
                                                           const wakesweep::model::CaseSpec& spec) {
    using namespace wakesweep;
    io::RestartSource source;
    try {
        source = io::load_restart_source(args.restart);
    } catch (const std::exception& e) {
        fmt::print(stderr, "wakesweep case: --restart {}: {}\n", args.restart, e.what());
        return std::nullopt;
    }
    if (const std::string why = model::restart_conflict(source.spec, source.checkpoint, spec);
        !why.empty()) {
        fmt::print(stderr, "wakesweep case: {} cannot continue {} (t = {} s): {}\n", args.input,
                   args.restart, source.checkpoint.time, why);
        return std::nullopt;
    }
    return source;
}

wakesweep::cli::CommandRunner add_case(CLI::App& app) {
    auto args = std::make_shared<CaseArgs>();
    CLI::App* sub = app.add_subcommand("case", "Run one case file and write its HDF5 results");
    sub->add_option("CASE", args->input, "case file (YAML)")->required()->check(CLI::ExistingFile);
    sub->add_option("-o,--output", args->output, "output file (HDF5, netCDF-4 compatible)")
        ->required();
    sub->add_flag("--ignore-limits", args->ignore_limits,
                  "run even a case over the default limits (steps, memory; docs/study-file.md)");
    sub->add_option("--restart", args->restart,
                    "continue from the final state and time of this case file, with CASE's "
                    "parameters, up to CASE's solver.t_end (docs/case-file.md, Restart)")
        ->check(CLI::ExistingFile);
    return [args]() -> int {
        using namespace wakesweep;
        model::CaseSpec spec;
        try {
            spec = io::load_case_file(args->input);
            // The study's default limits: a typo such as t_end: 1e6 stops before it runs.
            if (!args->ignore_limits) io::check_case_limits(spec, args->input);
        } catch (const io::InputError& e) {
            fmt::print(stderr, "{}\n", e.what());
            return cli::k_exit_bad_input;
        }
        io::RunCaseOptions opt;
        std::optional<io::RestartSource> restart;
        if (!args->restart.empty()) {
            restart = restart_source(*args, spec);
            if (!restart) return cli::k_exit_bad_input;
            opt.restart = &restart->checkpoint;
            opt.attributes = {{"restart.from", args->restart},
                              {"restart.time", restart->checkpoint.time},
                              {"restart.step", static_cast<double>(restart->checkpoint.step)}};
        }
        opt.stop = cli::install_stop_handlers();
        const auto t0 = std::chrono::steady_clock::now();
        const model::CaseOutcome out = io::run_case_to_file(spec, args->output, opt);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        fmt::print("{}: {} ({} steps, {:.2f} s){}{}\n", args->output, model::to_string(out.status),
                   out.steps, wall, out.message.empty() ? "" : ": ", out.message);
        switch (out.status) {
        case model::CaseStatus::completed:
        case model::CaseStatus::diverged:
            return cli::k_exit_ok;
        case model::CaseStatus::interrupted:
            return cli::k_exit_interrupted;
        case model::CaseStatus::failed:
            return cli::k_exit_failed;
        }
        return cli::k_exit_failed;
    };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("case", add_case)
