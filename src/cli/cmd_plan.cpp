// `wakesweep plan STUDY.yaml`: validates a study and prints its cases, their count and the
// expected cost. Writes nothing (unless --write-cases, which exports one case file per case).
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/cost.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <queue>
#include <string>
#include <thread>
#include <vector>

namespace {

struct PlanArgs {
    std::string input;
    int jobs = 0;
    std::string write_cases;
    bool quiet = false;
    bool ignore_limits = false;
};

// Wall time of list scheduling, longest first, on `workers` workers (what `run` does).
double makespan(std::vector<double> cost, int workers) {
    std::sort(cost.begin(), cost.end(), std::greater<>());
    std::priority_queue<double, std::vector<double>, std::greater<>> free_at;
    for (int w = 0; w < std::max(workers, 1); ++w) free_at.push(0.0);
    double end = 0.0;
    for (const double c : cost) {
        const double start = free_at.top();
        free_at.pop();
        free_at.push(start + c);
        end = std::max(end, start + c);
    }
    return end;
}

std::string seconds_text(double s) {
    if (s < 120.0) return fmt::format("{:.1f} s", s);
    if (s < 7200.0) return fmt::format("{:.1f} min", s / 60.0);
    return fmt::format("{:.1f} h", s / 3600.0);
}

wakesweep::cli::CommandRunner add_plan(CLI::App& app) {
    auto args = std::make_shared<PlanArgs>();
    CLI::App* sub = app.add_subcommand(
        "plan", "Validate a study file and print its cases, count and expected cost");
    sub->add_option("STUDY", args->input, "study file (YAML)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("-j,--jobs", args->jobs,
                    "threads to estimate the wall time for (default: all cores)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--write-cases", args->write_cases,
                    "also write each case as DIR/<id>.yaml (a case file for `wakesweep case`)");
    sub->add_flag("-q,--quiet", args->quiet, "no case table, only the totals");
    sub->add_flag("--ignore-limits", args->ignore_limits,
                  "plan even cases over the study's limits (steps, memory per case, cases)");
    return [args]() -> int {
        using namespace wakesweep;
        const int jobs = args->jobs > 0
                             ? args->jobs
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
        // The table is streamed: each case is printed as it is resolved, none is kept (the
        // costs are, 8 bytes a case, for the makespan).
        std::vector<double> cost;
        std::int64_t steps = 0;
        std::vector<std::size_t> width;
        bool header_done = false;
        const auto print_header = [&](const io::Study& study) {
            header_done = true;
            fmt::print("study {} ({}): {} cases\n", study.name, study.file, study.case_count);
            if (!study.description.empty()) fmt::print("  {}\n", study.description);
            if (study.flutter) {
                const study::FlutterSettings& f = *study.flutter;
                fmt::print("flutter search: the cases below are boundary points; each is run at "
                           "{} speeds of flow.u_inf in [{}, {}] m/s, then about 2 per round "
                           "until the bracket is within {} of the speed (at most {} evaluations "
                           "per point; an evaluation leaving alpha_e by {} deg counts as "
                           "diverged)\n",
                           f.scan, f.speed_min, f.speed_max, f.tolerance, f.max_evaluations,
                           f.max_alpha_deg);
            }
            fmt::print("factors (the cases are their product; the last varies fastest):\n");
            for (const std::string& f : study.factors) fmt::print("  {}\n", f);
            if (args->quiet) return;
            // Streamed: a column is as wide as its key, at least 10 (longer values overflow).
            std::string header = fmt::format("{:>6}  {:<16}", "index", "id");
            for (const std::string& k : study.swept_keys) {
                width.push_back(std::max<std::size_t>(k.size(), 10));
                header += fmt::format("  {:<{}}", k, width.back());
            }
            header += fmt::format("  {:>8}  {:>10}", "steps", "cost [s]");
            fmt::print("{}\n", header);
        };
        if (!args->write_cases.empty()) std::filesystem::create_directories(args->write_cases);
        io::StudyLoadOptions load;
        load.ignore_limits = args->ignore_limits;
        load.on_case = [&](const io::Study& study, const io::StudyCase& c) {
            if (!header_done) print_header(study);
            cost.push_back(study::expected_cost(c.spec));
            const std::int64_t n = study::expected_steps(c.spec);
            steps = n > std::numeric_limits<std::int64_t>::max() - steps
                        ? std::numeric_limits<std::int64_t>::max()
                        : steps + n;
            if (!args->quiet) {
                std::string line = fmt::format("{:>6}  {:<16}", c.index, c.id);
                for (std::size_t k = 0; k < width.size(); ++k)
                    line += fmt::format("  {:<{}}", c.swept[k], width[k]);
                line += fmt::format("  {:>8}  {:>10.3g}", n, cost.back());
                fmt::print("{}\n", line);
            }
            if (!args->write_cases.empty()) {
                const std::filesystem::path p =
                    std::filesystem::path(args->write_cases) / (c.id + ".yaml");
                std::ofstream out(p);
                out << io::to_yaml(c.spec);
                if (!out) throw std::runtime_error("cannot write " + p.string());
            }
        };
        io::Study study;
        try {
            study = io::load_study(args->input, load);
        } catch (const io::InputError& e) {
            std::fflush(stdout);
            fmt::print(stderr, "{}\n", e.what());
            return cli::k_exit_bad_input;
        }
        if (!header_done) print_header(study);
        const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
        const study::ThreadPlan plan = study::plan_threads(jobs, study.case_count);
        fmt::print("{} cases, {} time steps; expected cost {} on one core, about {} wall with "
                   "-j {} ({} cases at a time, {} kernel thread{} each; estimate for the "
                   "reference machine, see docs/study-file.md)\n",
                   study.case_count, steps, seconds_text(total),
                   seconds_text(makespan(cost, plan.pool) / plan.kernel_threads), jobs, plan.pool,
                   plan.kernel_threads, plan.kernel_threads == 1 ? "" : "s");
        if (!args->write_cases.empty())
            fmt::print("wrote {} case files to {}\n", study.case_count, args->write_cases);
        return cli::k_exit_ok;
    };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("plan", add_plan)
