// `wakesweep plan STUDY.yaml`: validates a study and prints its cases, their count and the
// expected cost. Writes nothing (unless --write-cases, which exports one case file per case).
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/checkpoint_file.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/bifurcation.hpp"
#include "wakesweep/study/calibration.hpp"
#include "wakesweep/study/cost.hpp"
#include "wakesweep/study/resources.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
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
    std::size_t resumed = 0; // interrupted cases that continue from their checkpoint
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
    if (!info.ok) return;
    const auto hash = info.strings.find("case_hash");
    if (hash == info.strings.end() || hash->second != c.id) return;
    if (info.status == "interrupted") {
        // `run` continues it from its checkpoint: only the steps after it are left, with the
        // wake the case has there.
        try {
            const double from = static_cast<double>(io::read_checkpoint(path).step);
            st.cost.back() = study::expected_cost(c.spec) -
                             study::expected_cost_between(c.spec, 0.0, std::max(from, 0.0));
            ++st.resumed;
        } catch (const std::exception&) {
            // no readable checkpoint: `run` runs it again from t = 0
        }
        return;
    }
    const auto wall = info.numbers.find("wall_time");
    if ((info.status != "completed" && info.status != "diverged") || wall == info.numbers.end() ||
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

// The study's lines before the case table, and the table's header (its column widths in
// `width`: a column is as wide as its key, at least 10; longer values overflow).
void print_header(const wakesweep::io::Study& study, bool quiet, std::vector<std::size_t>& width) {
    using namespace wakesweep;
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
                   "simulated time per value); the table's steps and costs are the points "
                   "at their base t_end, the estimate at the end the branches'\n",
                   b.direction == study::BifurcationDirection::up_down ? 2 : 1,
                   b.direction == study::BifurcationDirection::up_down ? "es" : "", b.values.size(),
                   b.parameter, b.cycles, b.tolerance, b.max_time);
    }
    fmt::print("factors (the cases are their product; the last varies fastest):\n");
    for (const std::string& f : study.factors) fmt::print("  {}\n", f);
    if (quiet) return;
    std::string header = fmt::format("{:>6}  {:<16}", "index", "id");
    for (const std::string& k : study.swept_keys) {
        width.push_back(std::max<std::size_t>(k.size(), 10));
        header += fmt::format("  {:<{}}", k, width.back());
    }
    header += fmt::format("  {:>8}  {:>10}", "steps", "cost [s]");
    fmt::print("{}\n", header);
}

void print_case_row(const wakesweep::io::StudyCase& c, const std::vector<std::size_t>& width,
                    std::int64_t steps, double cost) {
    std::string line = fmt::format("{:>6}  {:<16}", c.index, c.id);
    for (std::size_t k = 0; k < width.size(); ++k)
        line += fmt::format("  {:<{}}", c.swept[k], width[k]);
    line += fmt::format("  {:>8}  {:>10.3g}", steps, cost);
    fmt::print("{}\n", line);
}

void write_case_yaml(const std::string& dir, const wakesweep::io::StudyCase& c) {
    const std::filesystem::path p = std::filesystem::path(dir) / (c.id + ".yaml");
    std::ofstream out(p);
    out << wakesweep::io::to_yaml(c.spec);
    if (!out) throw std::runtime_error("cannot write " + p.string());
}

// A flutter study: each point runs its evaluations in rounds; a round's evaluations of all
// points run at once, so the wall time is the sum of the rounds' makespans.
void print_flutter_estimate(const wakesweep::io::Study& study, const std::vector<double>& left,
                            int jobs, const Calibrated& cal) {
    using namespace wakesweep;
    const study::FlutterSettings& f = *study.flutter;
    const std::size_t n_cases = study.case_count;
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
}

// The expected cost of one branch of a bifurcation point [s on one core]: its values in the
// branch's order, each `per_value` seconds of simulated time (at least one step) continuing
// the wake of the value before (each segment restarts from the checkpoint of the one before),
// plus a case's start-up per segment. A diverged step restarts the branch from t = 0; that is
// not foreseen.
double branch_cost(const std::vector<wakesweep::model::CaseSpec>& values, bool up,
                   const wakesweep::study::BifurcationSettings& settings, bool most) {
    using namespace wakesweep;
    const study::BifurcationStepTime t = study::expected_step_time(settings, values.front());
    const double per_value = most ? t.most : t.least;
    const double segments = std::max(1.0, std::ceil(2.0 * per_value / t.least - 1e-9));
    double cost = 0.0, steps = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const model::CaseSpec& spec = values[up ? i : values.size() - 1 - i];
        const double n = std::max(1.0, std::ceil(per_value / spec.solver.dt - 1e-9));
        model::CaseSpec start = spec; // a case of no step: its start-up alone
        start.solver.t_end = 0.0;
        cost += study::expected_cost_between(spec, steps, steps + n) +
                segments * study::expected_cost(start);
        steps += n;
    }
    return cost;
}

// A bifurcation map: every branch a chain of segments, the branches of all points side by side
// (a round runs one segment of each), so the wall time is the makespan of whole branches.
void print_bifurcation_estimate(const wakesweep::io::Study& study, int jobs, double factor,
                                const std::string& how) {
    using namespace wakesweep;
    const study::BifurcationSettings& b = *study.bifurcation;
    const bool both = b.direction == study::BifurcationDirection::up_down;
    const bool up = b.direction != study::BifurcationDirection::down;
    std::vector<double> least, most;
    for (const std::vector<model::CaseSpec>& point : study.bifurcation_specs) {
        if (point.empty()) continue;
        least.push_back(factor * branch_cost(point, up, b, false));
        most.push_back(factor * branch_cost(point, up, b, true));
        if (both) {
            least.push_back(factor * branch_cost(point, false, b, false));
            most.push_back(factor * branch_cost(point, false, b, true));
        }
    }
    const study::ThreadPlan plan = study::plan_threads(jobs, least.size());
    fmt::print("bifurcation map: {} branches of {} values; expected cost {} to {} on one core "
               "(two segments per value, to settle.max_time = {} s per value), about {} to {} "
               "wall with -j {} ({})\n",
               least.size(), b.values.size(),
               seconds_text(std::accumulate(least.begin(), least.end(), 0.0)),
               seconds_text(std::accumulate(most.begin(), most.end(), 0.0)), b.max_time,
               seconds_text(makespan(least, plan.pool) / plan.kernel_threads),
               seconds_text(makespan(most, plan.pool) / plan.kernel_threads), jobs, how);
}

void print_study_estimate(const wakesweep::io::Study& study, const Streamed& st,
                          const std::vector<double>& left, std::int64_t steps, int jobs,
                          const wakesweep::study::ThreadPlan& plan, const Calibrated& cal) {
    const std::size_t finished = st.cost.size() - left.size();
    std::string progress;
    if (finished > 0 || st.resumed > 0)
        progress = fmt::format(" ({} finished, {} to run{})", finished, left.size(),
                               st.resumed > 0 ? fmt::format(", {} of them continuing from "
                                                            "their checkpoint",
                                                            st.resumed)
                                              : std::string());
    const double total = std::accumulate(left.begin(), left.end(), 0.0);
    fmt::print("{} cases{}, {} time steps; expected cost {} on one core, about {} wall "
               "with -j {} ({} cases at a time, {} kernel thread{} each; {})\n",
               study.case_count, progress, steps, seconds_text(total),
               seconds_text(makespan(left, plan.pool) / plan.kernel_threads), jobs, plan.pool,
               plan.kernel_threads, plan.kernel_threads == 1 ? "" : "s", cal.how);
}

int run_plan(const PlanArgs& args) {
    using namespace wakesweep;
    const int jobs = args.jobs > 0 ? args.jobs : study::default_threads(1);
    // The table is streamed: each case is printed as it is resolved, none is kept (the costs
    // are, 8 bytes a case, for the makespan).
    Streamed st;
    std::int64_t steps = 0;
    std::vector<std::size_t> width;
    bool header_done = false;
    if (!args.write_cases.empty()) std::filesystem::create_directories(args.write_cases);
    io::StudyLoadOptions load;
    load.ignore_limits = args.ignore_limits;
    load.on_case = [&](const io::Study& study, const io::StudyCase& c) {
        if (!header_done) print_header(study, args.quiet, width);
        header_done = true;
        note_case(st, args, c, study::expected_cost(c.spec), study.flutter.has_value());
        const std::int64_t n = study::expected_steps(c.spec);
        steps = n > std::numeric_limits<std::int64_t>::max() - steps
                    ? std::numeric_limits<std::int64_t>::max()
                    : steps + n;
        if (!args.quiet) print_case_row(c, width, n, st.cost.back());
        if (!args.write_cases.empty()) write_case_yaml(args.write_cases, c);
    };
    io::Study study;
    try {
        study = io::load_study(args.input, load);
    } catch (const io::InputError& e) {
        std::fflush(stdout);
        fmt::print(stderr, "{}\n", e.what());
        return cli::k_exit_bad_input;
    }
    if (!header_done) print_header(study, args.quiet, width);
    const std::size_t n_cases = study.case_count;
    const study::ThreadPlan plan = study::plan_threads(jobs, n_cases);
    // The probe runs as many copies at once as `run` would run cases (flutter: the
    // evaluations of a round, `scan` per point).
    const study::ThreadPlan probe_plan =
        study.flutter ? study::plan_threads(jobs, n_cases * study.flutter->scan) : plan;
    const Calibrated cal = calibrate(args, st, probe_plan.pool, probe_plan.kernel_threads);
    std::vector<double> left;
    for (std::size_t i = 0; i < st.cost.size(); ++i)
        if (!st.done[i]) left.push_back(st.cost[i] * cal.factor);
    if (study.flutter)
        print_flutter_estimate(study, left, jobs, cal);
    else if (study.bifurcation)
        print_bifurcation_estimate(study, jobs, cal.factor, cal.how);
    else
        print_study_estimate(study, st, left, steps, jobs, plan, cal);
    if (!args.write_cases.empty())
        fmt::print("wrote {} case files to {}\n", study.case_count, args.write_cases);
    return cli::k_exit_ok;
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
    return [args]() -> int { return run_plan(*args); };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("plan", add_plan)
