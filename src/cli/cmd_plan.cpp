// `wakesweep plan STUDY.yaml`: validates a study and prints its cases, their count and the
// expected cost. Writes nothing (unless --write-cases, which exports one case file per case).
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/cost.hpp"
#include "wakesweep/study/resources.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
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
    sub->add_option(
           "-j,--jobs", args->jobs,
           "threads to estimate the wall time for (default: the CPUs this process may use)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--write-cases", args->write_cases,
                    "also write each case as DIR/<id>.yaml (a case file for `wakesweep case`)");
    sub->add_flag("-q,--quiet", args->quiet, "no case table, only the totals");
    return [args]() -> int {
        using namespace wakesweep;
        io::Study study;
        try {
            study = io::load_study(args->input);
        } catch (const io::InputError& e) {
            fmt::print(stderr, "{}\n", e.what());
            return cli::k_exit_bad_input;
        }
        const int jobs = args->jobs > 0 ? args->jobs : study::default_threads(1);
        std::vector<double> cost;
        std::int64_t steps = 0;
        for (const io::StudyCase& c : study.cases) {
            cost.push_back(study::expected_cost(c.spec));
            steps += study::expected_steps(c.spec);
        }
        fmt::print("study {} ({}): {} cases\n", study.name, study.file, study.cases.size());
        if (!study.description.empty()) fmt::print("  {}\n", study.description);
        if (study.flutter) {
            const study::FlutterSettings& f = *study.flutter;
            fmt::print("flutter search: the cases below are boundary points; each is run at "
                       "{} speeds of flow.u_inf in [{}, {}] m/s, then about 2 per round until "
                       "the bracket is within {} of the speed (at most {} evaluations per point; "
                       "an evaluation leaving alpha_e by {} deg counts as diverged)\n",
                       f.scan, f.speed_min, f.speed_max, f.tolerance, f.max_evaluations,
                       f.max_alpha_deg);
        }
        fmt::print("factors (the cases are their product; the last varies fastest):\n");
        for (const std::string& f : study.factors) fmt::print("  {}\n", f);
        if (!args->quiet) {
            std::vector<std::size_t> width;
            for (const std::string& k : study.swept_keys) {
                std::size_t w = k.size();
                for (const io::StudyCase& c : study.cases)
                    w = std::max(w, c.swept[width.size()].size());
                width.push_back(w);
            }
            std::string header = fmt::format("{:>6}  {:<16}", "index", "id");
            for (std::size_t k = 0; k < width.size(); ++k)
                header += fmt::format("  {:<{}}", study.swept_keys[k], width[k]);
            header += fmt::format("  {:>8}  {:>10}", "steps", "cost [s]");
            fmt::print("{}\n", header);
            for (std::size_t i = 0; i < study.cases.size(); ++i) {
                const io::StudyCase& c = study.cases[i];
                std::string line = fmt::format("{:>6}  {:<16}", c.index, c.id);
                for (std::size_t k = 0; k < width.size(); ++k)
                    line += fmt::format("  {:<{}}", c.swept[k], width[k]);
                line += fmt::format("  {:>8}  {:>10.3g}", study::expected_steps(c.spec), cost[i]);
                fmt::print("{}\n", line);
            }
        }
        const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
        const study::ThreadPlan plan = study::plan_threads(jobs, study.cases.size());
        fmt::print("{} cases, {} time steps; expected cost {} on one core, about {} wall with "
                   "-j {} ({} cases at a time, {} kernel thread{} each; estimate for the "
                   "reference machine, see docs/study-file.md)\n",
                   study.cases.size(), steps, seconds_text(total),
                   seconds_text(makespan(cost, plan.pool) / plan.kernel_threads), jobs, plan.pool,
                   plan.kernel_threads, plan.kernel_threads == 1 ? "" : "s");
        if (!args->write_cases.empty()) {
            std::filesystem::create_directories(args->write_cases);
            for (const io::StudyCase& c : study.cases) {
                const std::filesystem::path p =
                    std::filesystem::path(args->write_cases) / (c.id + ".yaml");
                std::ofstream out(p);
                out << io::to_yaml(c.spec);
                if (!out) throw std::runtime_error("cannot write " + p.string());
            }
            fmt::print("wrote {} case files to {}\n", study.cases.size(), args->write_cases);
        }
        return cli::k_exit_ok;
    };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("plan", add_plan)
