// `wakesweep case CASE.yaml -o OUT.h5`: one case, no study.
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/run_case.hpp"
#include "wakesweep/io/study_config.hpp"

#include <fmt/core.h>

#include <chrono>
#include <string>

namespace {

struct CaseArgs {
    std::string input;
    std::string output;
    bool ignore_limits = false;
};

wakesweep::cli::CommandRunner add_case(CLI::App& app) {
    auto args = std::make_shared<CaseArgs>();
    CLI::App* sub = app.add_subcommand("case", "Run one case file and write its HDF5 results");
    sub->add_option("CASE", args->input, "case file (YAML)")->required()->check(CLI::ExistingFile);
    sub->add_option("-o,--output", args->output, "output file (HDF5, netCDF-4 compatible)")
        ->required();
    sub->add_flag("--ignore-limits", args->ignore_limits,
                  "run even a case over the default limits (steps, memory; docs/study-file.md)");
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
