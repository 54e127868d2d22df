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
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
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
    bool no_probe = false;
    std::string output; // a directory of this study: calibrate on its finished cases
};

// What the streamed plan keeps of each case for the calibration: its cost, whether it is
// finished in the output directory, and the most expensive case (the probe's subject).
struct Streamed {
    std::vector<double> cost;
    std::vector<char> done; // case finished in the output directory (not to be run again)
    double measured = 0.0;  // wall_time of the completed cases of the output directory [s]
    double expected = 0.0;  // their expected cost [s]
    std::size_t finished = 0;
    std::optional<wakesweep::model::CaseSpec> longest;
    std::string longest_id;
    double longest_cost = -1.0;
};

// Adds one case to `st`, looking up its file in the output directory when there is one.
void note_case(Streamed& st, const PlanArgs& args, const wakesweep::io::StudyCase& c, double cost,
               bool flutter) {
    using namespace wakesweep;
    if (cost > st.longest_cost) {
        st.longest = c.spec;
        st.longest_id = c.id;
        st.longest_cost = cost;
    }
    st.cost.push_back(cost);
    st.done.push_back(0);
    if (args.output.empty() || flutter) return;
    const std::string path =
        (std::filesystem::path(args.output) / "cases" / (c.id + ".h5")).string();
    const io::CaseFileInfo info = io::read_case_info(path);
    if (!info.ok || (info.status != "completed" && info.status != "diverged")) return;
    const auto hash = info.strings.find("case_hash");
    const auto wall = info.numbers.find("wall_time");
    if (hash == info.strings.end() || hash->second != c.id || wall == info.numbers.end() ||
        !(wall->second > 0.0))
        return;
    st.done.back() = 1;
    ++st.finished;
    // A diverged case stopped early: only completed ones measure the full cost.
    if (info.status != "completed") return;
    st.measured += wall->second;
    st.expected += cost;
}

// The calibration of the costs (study/calibration.hpp) and what to say about it.
struct Calibrated {
    double factor = 1.0;
    std::string how;
};

Calibrated calibrate(const PlanArgs& args, const Streamed& st, int pool, int kernel_threads) {
    using namespace wakesweep;
    Calibrated c;
    if (st.expected > 0.0) {
        c.factor = st.measured / st.expected;
        c.how = fmt::format("calibrated on the {} finished cases in {}: they took {:.2f} x "
                            "the reference model's time",
                            st.finished, args.output, c.factor);
        return c;
    }
    if (args.no_probe || !st.longest) {
        c.how = "reference model, not calibrated (--no-probe); see docs/study-file.md";
        return c;
    }
    const study::ProbeResult r = study::probe_speed(*st.longest, pool, kernel_threads);
    c.factor = r.factor;
    c.how = fmt::format("calibrated by a {:.2f} s probe ({} steps of case {}, {} at a time): "
                        "this machine takes {:.2f} x the reference model's time",
                        r.seconds, r.steps, st.longest_id, r.copies, r.factor);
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
    sub->add_flag("--ignore-limits", args->ignore_limits,
                  "plan even cases over the study's limits (steps, memory per case, cases)");
    sub->add_flag("--no-probe", args->no_probe,
                  "do not time a short probe of the longest case (reference-machine model)");
    sub->add_option("-o,--output", args->output,
                    "the study's output directory: calibrate on its finished cases and "
                    "estimate what is left to run");
    return [args]() -> int {
        using namespace wakesweep;
        const int jobs = args->jobs > 0 ? args->jobs : study::default_threads(1);
        // The table is streamed: each case is printed as it is resolved, none is kept (the
        // costs are, 8 bytes a case, for the makespan).
        Streamed st;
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
            if (study.bifurcation) {
                const study::BifurcationSettings& b = *study.bifurcation;
                fmt::print("bifurcation map: the cases below are its points; each runs {} "
                           "branch{} over {} values of {}, every value in segments of {} "
                           "cycles until the amplitude settles within {} (at most {} s of "
                           "simulated time per value); the estimate below is for the points "
                           "at their base t_end only\n",
                           b.direction == study::BifurcationDirection::up_down ? 2 : 1,
                           b.direction == study::BifurcationDirection::up_down ? "es" : "",
                           b.values.size(), b.parameter, b.cycles, b.tolerance, b.max_time);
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
            note_case(st, *args, c, study::expected_cost(c.spec), study.flutter.has_value());
            const std::int64_t n = study::expected_steps(c.spec);
            steps = n > std::numeric_limits<std::int64_t>::max() - steps
                        ? std::numeric_limits<std::int64_t>::max()
                        : steps + n;
            if (!args->quiet) {
                std::string line = fmt::format("{:>6}  {:<16}", c.index, c.id);
                for (std::size_t k = 0; k < width.size(); ++k)
                    line += fmt::format("  {:<{}}", c.swept[k], width[k]);
                line += fmt::format("  {:>8}  {:>10.3g}", n, st.cost.back());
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
        const std::size_t n_cases = study.case_count;
        const study::ThreadPlan plan = study::plan_threads(jobs, n_cases);
        // The probe runs as many copies at once as `run` would run cases (flutter: the
        // evaluations of a round, `scan` per point).
        const study::ThreadPlan probe_plan =
            study.flutter ? study::plan_threads(jobs, n_cases * study.flutter->scan) : plan;
        const Calibrated cal = calibrate(*args, st, probe_plan.pool, probe_plan.kernel_threads);
        std::vector<double> left;
        for (std::size_t i = 0; i < st.cost.size(); ++i)
            if (!st.done[i]) left.push_back(st.cost[i] * cal.factor);
        const std::size_t finished = st.cost.size() - left.size();
        if (study.flutter) {
            // Each point runs its evaluations in rounds; a round's evaluations of all points
            // run at once, so the wall time is the sum of the rounds' makespans.
            const study::FlutterSettings& f = *study.flutter;
            const std::size_t evaluations = study::expected_flutter_evaluations(f);
            const std::size_t rounds = study::expected_flutter_rounds(f);
            double total = 0.0, wall = 0.0;
            const study::ThreadPlan eval_plan = study::plan_threads(jobs, n_cases * evaluations);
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
                       n_cases, evaluations, rounds, f.max_evaluations, seconds_text(total),
                       seconds_text(wall), jobs, cal.how);
        } else {
            const double total = std::accumulate(left.begin(), left.end(), 0.0);
            fmt::print(
                "{} cases{}, {} time steps; expected cost {} on one core, about {} wall "
                "with -j {} ({} cases at a time, {} kernel thread{} each; {})\n",
                n_cases,
                finished > 0 ? fmt::format(" ({} finished, {} to run)", finished, left.size())
                             : std::string(),
                steps, seconds_text(total),
                seconds_text(makespan(left, plan.pool) / plan.kernel_threads), jobs, plan.pool,
                plan.kernel_threads, plan.kernel_threads == 1 ? "" : "s", cal.how);
        }
        if (!args->write_cases.empty())
            fmt::print("wrote {} case files to {}\n", study.case_count, args->write_cases);
        return cli::k_exit_ok;
    };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("plan", add_plan)
