// `wakesweep plan STUDY.yaml`: validates a study and prints its cases, their count and the
// expected cost. Writes nothing (unless --write-cases, which exports one case file per case).
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/calibration.hpp"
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
    bool no_probe = false;
    std::string output; // a directory of this study: calibrate on its finished cases
};

// The calibration of the costs (study/calibration.hpp) and what to say about it.
struct Calibrated {
    double factor = 1.0;
    std::string how;
    std::vector<char> done; // case finished in the output directory (not to be run again)
};

Calibrated calibrate(const PlanArgs& args, const wakesweep::io::Study& study,
                     const std::vector<double>& cost, int pool, int kernel_threads) {
    using namespace wakesweep;
    Calibrated c;
    c.done.assign(study.cases.size(), 0);
    if (!args.output.empty() && !study.flutter) {
        double measured = 0.0, expected = 0.0;
        std::size_t n = 0;
        for (std::size_t i = 0; i < study.cases.size(); ++i) {
            const std::string path =
                (std::filesystem::path(args.output) / "cases" / (study.cases[i].id + ".h5"))
                    .string();
            const io::CaseFileInfo info = io::read_case_info(path);
            if (!info.ok || (info.status != "completed" && info.status != "diverged")) continue;
            const auto hash = info.strings.find("case_hash");
            const auto wall = info.numbers.find("wall_time");
            if (hash == info.strings.end() || hash->second != study.cases[i].id ||
                wall == info.numbers.end() || !(wall->second > 0.0))
                continue;
            c.done[i] = 1;
            ++n;
            // A diverged case stopped early: only completed ones measure the full cost.
            if (info.status != "completed") continue;
            measured += wall->second;
            expected += cost[i];
        }
        if (expected > 0.0) {
            c.factor = measured / expected;
            c.how = fmt::format("calibrated on the {} finished cases in {}: they took {:.2f} x "
                                "the reference model's time",
                                n, args.output, c.factor);
            return c;
        }
    }
    if (args.no_probe || study.cases.empty()) {
        c.how = "reference model, not calibrated (--no-probe); see docs/study-file.md";
        return c;
    }
    const std::size_t longest =
        static_cast<std::size_t>(std::max_element(cost.begin(), cost.end()) - cost.begin());
    const study::ProbeResult r =
        study::probe_speed(study.cases[longest].spec, pool, kernel_threads);
    c.factor = r.factor;
    c.how = fmt::format("calibrated by a {:.2f} s probe ({} steps of case {}, {} at a time): "
                        "this machine takes {:.2f} x the reference model's time",
                        r.seconds, r.steps, study.cases[longest].id, r.copies, r.factor);
    return c;
}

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
    sub->add_flag("--no-probe", args->no_probe,
                  "do not time a short probe of the longest case (reference-machine model)");
    sub->add_option("-o,--output", args->output,
                    "the study's output directory: calibrate on its finished cases and "
                    "estimate what is left to run");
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
        const study::ThreadPlan plan = study::plan_threads(jobs, study.cases.size());
        // The probe runs as many copies at once as `run` would run cases (flutter: the
        // evaluations of a round, `scan` per point).
        const study::ThreadPlan probe_plan =
            study.flutter ? study::plan_threads(jobs, study.cases.size() * study.flutter->scan)
                          : plan;
        const Calibrated cal =
            calibrate(*args, study, cost, probe_plan.pool, probe_plan.kernel_threads);
        std::vector<double> left;
        for (std::size_t i = 0; i < cost.size(); ++i)
            if (!cal.done[i]) left.push_back(cost[i] * cal.factor);
        const std::size_t finished = cost.size() - left.size();
        if (study.flutter) {
            // Each point runs its evaluations in rounds; a round's evaluations of all points
            // run at once, so the wall time is the sum of the rounds' makespans.
            const study::FlutterSettings& f = *study.flutter;
            const std::size_t evaluations = study::expected_flutter_evaluations(f);
            const std::size_t rounds = study::expected_flutter_rounds(f);
            double total = 0.0, wall = 0.0;
            const study::ThreadPlan eval_plan =
                study::plan_threads(jobs, study.cases.size() * evaluations);
            for (std::size_t r = 0; r < rounds; ++r) {
                const std::size_t per_point =
                    r == 0 ? std::min(f.scan, evaluations)
                           : std::min<std::size_t>(2, evaluations - f.scan - 2 * (r - 1));
                std::vector<double> round;
                for (const double c : left)
                    for (std::size_t k = 0; k < per_point; ++k) round.push_back(c);
                total += std::accumulate(round.begin(), round.end(), 0.0);
                wall += makespan(round, eval_plan.pool) / eval_plan.kernel_threads;
            }
            fmt::print("{} boundary points x about {} evaluations ({} rounds; at most {}): "
                       "expected cost {} on one core, about {} wall with -j {} ({})\n",
                       study.cases.size(), evaluations, rounds, f.max_evaluations,
                       seconds_text(total), seconds_text(wall), jobs, cal.how);
        } else {
            const double total = std::accumulate(left.begin(), left.end(), 0.0);
            fmt::print(
                "{} cases{}, {} time steps; expected cost {} on one core, about {} wall "
                "with -j {} ({} cases at a time, {} kernel thread{} each; {})\n",
                study.cases.size(),
                finished > 0 ? fmt::format(" ({} finished, {} to run)", finished, left.size())
                             : std::string(),
                steps, seconds_text(total),
                seconds_text(makespan(left, plan.pool) / plan.kernel_threads), jobs, plan.pool,
                plan.kernel_threads, plan.kernel_threads == 1 ? "" : "s", cal.how);
        }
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
