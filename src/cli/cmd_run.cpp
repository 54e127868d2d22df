// `wakesweep run STUDY.yaml -o DIR`: runs a study (resumable) on threads, or on MPI ranks when
// started by mpirun/srun, into DIR/study.resolved.yaml, DIR/cases/<id>.h5, DIR/study.h5,
// DIR/summary.csv.
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/checkpoint_file.hpp"
#include "wakesweep/io/hdf5.hpp"
#include "wakesweep/io/output_dir.hpp"
#include "wakesweep/io/provenance.hpp"
#include "wakesweep/io/study_case.hpp"
#include "wakesweep/io/study_config.hpp"
#include "wakesweep/io/study_index.hpp"
#include "wakesweep/study/adaptive_study.hpp"
#include "wakesweep/study/bifurcation.hpp"
#include "wakesweep/study/cost.hpp"
#include "wakesweep/study/flutter_search.hpp"
#include "wakesweep/study/metrics.hpp"
#include "wakesweep/study/mpi_farm.hpp"
#include "wakesweep/study/resources.hpp"
#include "wakesweep/study/study_runner.hpp"

#include <fmt/core.h>
#include <fmt/ranges.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace wakesweep;

struct RunArgs {
    std::string input;
    std::string output;
    int jobs = 0;
    bool force = false;
    bool retry_failed = false;
    bool accept_version = false;
    std::string shard;
    bool no_fsync = false;
    double progress_every = 0.0;
    bool verify = false;
    bool ignore_limits = false;
};

std::string duration_text(double s) {
    if (!std::isfinite(s)) return "--";
    const auto total = static_cast<long long>(std::llround(s));
    if (total < 60) return fmt::format("{}s", total);
    if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
    return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
}

// Progress on the root: a bar redrawn in place on a terminal, a plain line otherwise.
class ProgressPrinter {
  public:
    explicit ProgressPrinter(bool tty) : m_tty(tty) {}
    void operator()(const study::StudyProgress& p) {
        const std::size_t ended = p.done + p.interrupted;
        if (m_tty) {
            constexpr std::size_t k_width = 30;
            const std::size_t filled = p.to_run == 0 ? k_width : k_width * ended / p.to_run;
            std::string bar(filled, '#');
            bar.resize(k_width, '.');
            fmt::print(stderr,
                       "\r[{}] {}/{}  completed {}  diverged {}  failed {}  running {}  ETA {}   ",
                       bar, ended, p.to_run, p.completed, p.diverged, p.failed, p.running,
                       duration_text(p.eta));
            if (p.final) fmt::print(stderr, "\n");
        } else {
            fmt::print(stderr,
                       "wakesweep: {}/{} cases ended ({:.0f}%): {} completed, {} diverged, {} "
                       "failed, {} interrupted, {} running; {} elapsed, ETA {}\n",
                       ended, p.to_run,
                       p.to_run == 0
                           ? 100.0
                           : 100.0 * static_cast<double>(ended) / static_cast<double>(p.to_run),
                       p.completed, p.diverged, p.failed, p.interrupted, p.running,
                       duration_text(p.elapsed), duration_text(p.eta));
        }
        std::fflush(stderr);
    }

  private:
    bool m_tty;
};

// The root's preparation of DIR (before any case runs): lock it, check that it holds no other
// study (unless --force), write DIR/study.resolved.yaml. Returns "" or "CODE message".
std::string prepare_output(const RunArgs& args, const io::Study& s, const study::Shard& shard,
                           io::OutputLock& lock) {
    const fs::path dir(args.output);
    io::LockResult taken = io::lock_output_dir(dir.string(), shard.index, shard.count);
    if (!taken.error.empty())
        return fmt::format("{} {}", taken.busy ? cli::k_exit_busy : cli::k_exit_failed,
                           taken.error);
    lock = std::move(taken.lock);
    if (!lock.warning().empty()) fmt::print(stderr, "wakesweep run: warning: {}\n", lock.warning());
    try {
        const std::optional<std::string> other = io::other_study_in(dir.string(), s.resolved_yaml);
        if (other && !args.force) return fmt::format("{} {}", cli::k_exit_bad_input, *other);
        fs::create_directories(dir / "cases");
        if (other || !fs::exists(dir / "study.resolved.yaml"))
            io::write_file_atomically((dir / "study.resolved.yaml").string(), s.resolved_yaml);
    } catch (const std::exception& e) {
        return fmt::format("{} {}: {}", cli::k_exit_failed, dir.string(), e.what());
    }
    return {};
}

// Case files of this study written by another build of wakesweep (attribute wakesweep_build),
// which a resume runs again unless --accept-version: counted and said once.
class OtherBuilds {
  public:
    void note(const std::string& build) {
        const std::lock_guard<std::mutex> lock(m_mutex);
        const std::string name = build.empty() ? "a wakesweep without build attribute" : build;
        if (m_builds.empty()) {
            fmt::print(stderr,
                       "wakesweep run: case files written by {} (this is {}): running them "
                       "again (--accept-version keeps them)\n",
                       name, io::build_id());
            std::fflush(stderr);
        }
        ++m_builds[name];
    }
    void report() const {
        const std::lock_guard<std::mutex> lock(m_mutex);
        if (m_builds.empty()) return;
        std::size_t total = 0;
        std::string list;
        for (const auto& [name, n] : m_builds) {
            total += n;
            list += fmt::format("{}{}: {}", list.empty() ? "" : ", ", name, n);
        }
        fmt::print("wakesweep run: {} case file{} of another build ran again ({})\n", total,
                   total == 1 ? "" : "s", list);
    }

  private:
    mutable std::mutex m_mutex;
    std::map<std::string, std::size_t> m_builds;
};

// Everything a run needs once the study is read and DIR is prepared.
struct RunContext {
    const RunArgs& args;
    const io::Study& study;
    study::Shard shard;
    study::MpiFarm* farm = nullptr;
    bool root = true;
    bool distributed = false;
    int jobs = 1;
    fs::path dir;
    study::StudyRunOptions options;
    OtherBuilds other_builds;
};

// How a run looks up and runs the cases of `list` (index = position in the list) in
// DIR/cases: trusted stored files are kept (unless written by another build, or corrupt under
// --verify), the others run and are stored.
// restarts (optional): per case of `list`, the id of the case whose final state it continues
// ("" = none; a continuation step of a bifurcation study).
study::CaseStore case_store(RunContext& ctx, const std::vector<io::StudyCase>& list,
                            const std::vector<std::string>* restarts = nullptr) {
    const auto case_path = [&ctx, &list](std::size_t i) {
        return (ctx.dir / "cases" / (list[i].id + ".h5")).string();
    };
    study::CaseStore store;
    store.stored = [&ctx, &list, case_path](std::size_t i) -> std::optional<study::CaseResult> {
        std::optional<study::CaseResult> row = io::read_study_case(case_path(i), i, list[i].id);
        if (row && !ctx.args.accept_version) {
            // Written by another build: its numerics may differ, so run it again.
            const std::string built = io::stored_build_id(case_path(i));
            if (built != io::build_id()) {
                ctx.other_builds.note(built);
                return std::nullopt;
            }
        }
        if (row && ctx.args.verify && !ctx.args.force) {
            // --verify: every dataset read back (checksums); a corrupt file runs again
            const std::string error = io::hdf5::read_everything(case_path(i));
            if (!error.empty()) {
                fmt::print(stderr, "wakesweep run: --verify: case {} runs again: {}\n", list[i].id,
                           error);
                return std::nullopt;
            }
        }
        return row;
    };
    store.run = [&ctx, &list, case_path, restarts](std::size_t i, int kernel_threads,
                                                   const std::atomic<bool>& stop) {
        model::CaseSpec spec = list[i].spec;
        if (spec.solver.threads == 0) spec.solver.threads = kernel_threads;
        const io::StudyCaseLabel label{ctx.study.name, list[i].index, list[i].id};
        const std::string from = restarts != nullptr ? (*restarts)[i] : std::string();
        if (from.empty())
            return io::run_study_case(spec, case_path(i), label, &stop, !ctx.args.no_fsync,
                                      !ctx.args.force);
        // A continuation step: the final state of case `from`, with this case's parameters.
        study::CaseResult refused;
        refused.index = list[i].index;
        try {
            const io::RestartSource source =
                io::load_restart_source((ctx.dir / "cases" / (from + ".h5")).string());
            if (const std::string why =
                    model::restart_conflict(source.spec, source.checkpoint, spec);
                !why.empty()) {
                refused.message = fmt::format("cannot continue case {}: {}", from, why);
                return refused;
            }
            return io::run_study_case(spec, case_path(i), label, &stop, !ctx.args.no_fsync,
                                      !ctx.args.force, &source.checkpoint, from);
        } catch (const std::exception& e) {
            refused.message = fmt::format("cannot continue case {}: {}", from, e.what());
            return refused;
        }
    };
    return store;
}

study::StudyRunReport run_cases(RunContext& ctx, const std::vector<io::StudyCase>& list,
                                const std::vector<std::string>* restarts = nullptr) {
    std::vector<double> cost;
    cost.reserve(list.size());
    for (const io::StudyCase& c : list) cost.push_back(study::expected_cost(c.spec));
    return study::run_study(cost, case_store(ctx, list, restarts), ctx.options, ctx.farm);
}

// The driver's round runner (study/adaptive_study.hpp): each case becomes an ordinary case of
// the study (io::evaluation_case: its id, the values of `keys`), appended to `evaluations`.
study::RoundRunner round_runner(RunContext& ctx, std::vector<io::StudyCase>& evaluations,
                                const std::vector<std::string>& keys) {
    return
        [&ctx, &evaluations, keys](std::span<const study::AdaptiveCase> cases, std::size_t first) {
            std::vector<io::StudyCase> list;
            std::vector<std::string> values; // of the last key, the one the search varies
            for (const study::AdaptiveCase& c : cases) {
                if (c.restart_from)
                    throw std::runtime_error("a case that continues from another one's checkpoint "
                                             "needs checkpoints in the case files (issue 12)");
                list.push_back(io::evaluation_case(c.spec, first + list.size(), keys));
                values.push_back(fmt::format("{:.4g}", c.spec.flow.u_inf));
            }
            if (ctx.root)
                fmt::print("wakesweep run: flutter round: {} evaluation{} at u_inf = {} m/s\n",
                           list.size(), list.size() == 1 ? "" : "s", fmt::join(values, ", "));
            std::fflush(stdout);
            const study::StudyRunReport report = run_cases(ctx, list);
            evaluations.insert(evaluations.end(), list.begin(), list.end());
            return study::RoundRun{report.rows, report.interrupted, report.failed};
        };
}

// The root's lines about a flutter search's points and totals.
void print_flutter(const RunContext& ctx, const std::vector<study::FlutterBoundary>& boundaries,
                   const std::vector<model::LinearReference>& linear,
                   const study::AdaptiveReport& run) {
    const io::Study& s = ctx.study;
    std::size_t found = 0;
    for (std::size_t p = 0; p < s.cases.size(); ++p) {
        const study::FlutterBoundary& b = boundaries[p];
        found += b.status == study::FlutterStatus::found ? 1 : 0;
        std::string where;
        for (std::size_t k = 0; k < s.swept_keys.size(); ++k)
            where += fmt::format("{}{} = {}", where.empty() ? "" : ", ", s.swept_keys[k],
                                 s.cases[p].swept[k]);
        fmt::print("wakesweep run: point {}{}: {}", p, where.empty() ? "" : " (" + where + ")",
                   to_string(b.status));
        if (std::isfinite(b.speed))
            fmt::print(", {} at {:.4f} +- {:.4f} m/s{} (linear: flutter {:.4f} m/s, "
                       "divergence {:.4f} m/s; ratio {:.4f})",
                       to_string(b.kind), b.speed, b.uncertainty,
                       std::isfinite(b.frequency_hz) && b.frequency_hz > 0.0
                           ? fmt::format(", {:.4f} Hz", b.frequency_hz)
                           : std::string(),
                       linear[p].flutter_speed_pk, linear[p].divergence_speed,
                       study::onset_ratio(b, linear[p]));
        else
            fmt::print(": {}", b.message);
        fmt::print("\n");
    }
    fmt::print("wakesweep run: {} of {} boundary points found with {} evaluations in {} "
               "round{}; index {} (group flutter), {} and {}\n",
               found, s.cases.size(), run.evaluations.size(), run.rounds,
               run.rounds == 1 ? "" : "s", (ctx.dir / "study.h5").string(),
               (ctx.dir / "summary.csv").string(), (ctx.dir / "flutter.csv").string());
    if (run.interrupted)
        fmt::print("wakesweep run: stopped before the search ended; run the same command "
                   "again to resume\n");
    std::fflush(stdout);
}

// The flutter search (study::FlutterStudy on the adaptive-study driver), then the index with
// the boundary. Collective under MPI.
int run_flutter(RunContext& ctx) {
    const io::Study& s = ctx.study;
    std::vector<model::CaseSpec> points;
    for (const io::StudyCase& c : s.cases) points.push_back(c.spec);
    study::FlutterStudy client(std::move(points), *s.flutter);
    std::vector<io::StudyCase> evaluations;
    study::AdaptiveOptions adaptive;
    adaptive.farm = ctx.farm;
    adaptive.max_rounds = client.max_rounds();
    const study::AdaptiveReport run = study::run_adaptive(
        client, round_runner(ctx, evaluations, io::flutter_evaluation_keys(s)), adaptive);
    const std::vector<study::FlutterBoundary> boundaries = client.boundaries();
    if (ctx.root) {
        io::Study index = s;
        index.swept_keys = io::flutter_evaluation_keys(s);
        index.cases = evaluations;
        io::FlutterIndex boundary{&s, boundaries, {}};
        for (const io::StudyCase& point : s.cases)
            boundary.linear.push_back(study::point_linear_reference(point.spec));
        io::write_study_index(ctx.dir.string(), index, run.rows, &boundary);
        print_flutter(ctx, boundaries, boundary.linear, run);
    }
    if (ctx.distributed) ctx.farm->broadcast(std::string());
    if (run.interrupted) return cli::k_exit_interrupted;
    bool point_failed = false;
    for (const study::FlutterBoundary& b : boundaries)
        point_failed = point_failed || b.status == study::FlutterStatus::failed;
    if (run.failed > 0 || point_failed) return cli::k_exit_failed;
    return cli::k_exit_ok;
}

// The round runner of a bifurcation study: each case an ordinary case of the study
// (io::continuation_case: its id includes the case it continues), run from the checkpoint of
// the case it continues; on the root each row gets the cycle measures of its record
// (study::cycle_measures, read back from its file), which the driver hands to every rank.
study::RoundRunner bifurcation_runner(RunContext& ctx, std::vector<io::StudyCase>& evaluations) {
    const std::vector<std::string> keys = io::bifurcation_evaluation_keys(ctx.study);
    return [&ctx, &evaluations, keys](std::span<const study::AdaptiveCase> cases,
                                      std::size_t first) {
        std::vector<io::StudyCase> list;
        std::vector<std::string> restarts;
        for (const study::AdaptiveCase& c : cases) {
            restarts.push_back(c.restart_from ? evaluations[*c.restart_from].id : std::string());
            list.push_back(
                io::continuation_case(c.spec, first + list.size(), keys, restarts.back()));
        }
        if (ctx.root)
            fmt::print("wakesweep run: bifurcation round: {} case{}\n", list.size(),
                       list.size() == 1 ? "" : "s");
        std::fflush(stdout);
        study::StudyRunReport report = run_cases(ctx, list, &restarts);
        evaluations.insert(evaluations.end(), list.begin(), list.end());
        if (ctx.root)
            for (std::size_t i = 0; i < report.rows.size(); ++i) {
                std::optional<study::CaseResult>& row = report.rows[i];
                if (!row || row->status == model::CaseStatus::interrupted) continue;
                study::HistoryRecorder recorder;
                try {
                    io::replay_case_file((ctx.dir / "cases" / (list[i].id + ".h5")).string(),
                                         recorder);
                } catch (const std::exception&) {
                    // no record (a failed case): NaN measures
                }
                row->measures = study::to_values(study::cycle_measures(recorder.histories()));
            }
        return study::RoundRun{report.rows, report.interrupted, report.failed};
    };
}

// The root's lines about a bifurcation map.
void print_bifurcation(const RunContext& ctx, const study::BifurcationStudy& client,
                       const study::AdaptiveReport& run) {
    const auto steps = client.steps();
    const std::vector<std::string> names = client.branch_names();
    for (std::size_t p = 0; p < steps.size(); ++p)
        for (std::size_t b = 0; b < names.size(); ++b) {
            std::string line;
            for (const study::BifurcationStep& st : steps[p][b])
                line += fmt::format(
                    "{}{:.5g}: {}{}", line.empty() ? "" : ", ", st.parameter, to_string(st.status),
                    st.status == study::BifurcationStatus::lco ||
                            st.status == study::BifurcationStatus::aperiodic
                        ? fmt::format(" {:.3g} deg", st.measures.alpha_amplitude_deg)
                        : std::string());
            fmt::print("wakesweep run: point {} {}: {}\n", p, names[b], line);
        }
    fmt::print("wakesweep run: {} cases in {} round{}; index {} (group bifurcation), {} and {}\n",
               run.evaluations.size(), run.rounds, run.rounds == 1 ? "" : "s",
               (ctx.dir / "study.h5").string(), (ctx.dir / "summary.csv").string(),
               (ctx.dir / "bifurcation.csv").string());
    if (run.interrupted)
        fmt::print("wakesweep run: stopped before the map ended; run the same command again to "
                   "resume\n");
    std::fflush(stdout);
}

// The bifurcation continuation (study::BifurcationStudy on the adaptive-study driver), then the
// index with the map. Collective under MPI.
int run_bifurcation(RunContext& ctx) {
    const io::Study& s = ctx.study;
    study::BifurcationStudy client(s.bifurcation_specs, *s.bifurcation);
    std::vector<io::StudyCase> evaluations;
    study::AdaptiveOptions adaptive;
    adaptive.farm = ctx.farm;
    adaptive.max_rounds = client.max_rounds();
    const study::AdaptiveReport run =
        study::run_adaptive(client, bifurcation_runner(ctx, evaluations), adaptive);
    bool index_failed = false;
    if (ctx.root) {
        io::Study index = s;
        index.swept_keys = io::bifurcation_evaluation_keys(s);
        index.cases = evaluations;
        io::BifurcationIndex map{&s, client.branch_names(), client.steps(), &evaluations, {}};
        for (const std::vector<model::CaseSpec>& point : s.bifurcation_specs) {
            map.linear.emplace_back();
            for (const model::CaseSpec& spec : point)
                map.linear.back().push_back(study::point_linear_reference(spec));
        }
        try {
            io::write_study_index(ctx.dir.string(), index, run.rows, nullptr, &map);
        } catch (const std::exception& e) {
            fmt::print(stderr, "wakesweep run: cannot write the index: {}\n", e.what());
            index_failed = true;
        }
        print_bifurcation(ctx, client, run);
    }
    if (ctx.distributed) index_failed = !ctx.farm->broadcast(index_failed ? "1" : "").empty();
    if (run.interrupted) return cli::k_exit_interrupted;
    if (run.failed > 0 || index_failed) return cli::k_exit_failed;
    return cli::k_exit_ok;
}

// The root's lines at the end of an ordinary study.
void print_study(const RunContext& ctx, const study::StudyRunReport& report, double wall,
                 bool index_failed) {
    std::size_t status_count[5] = {0, 0, 0, 0, 0}; // the four statuses and pending
    for (const auto& row : report.rows)
        ++status_count[row ? static_cast<std::size_t>(row->status) : 4];
    const study::StudyProgress& c = report.counts;
    fmt::print("wakesweep run: {} cases in the study: {} completed, {} diverged, {} "
               "failed, {} interrupted, {} pending; this run: {} ran, {} skipped "
               "(already done), {:.2f} s\n",
               ctx.study.cases.size(), status_count[0], status_count[1], status_count[2],
               status_count[3], status_count[4], c.done + c.interrupted, c.skipped, wall);
    if (!index_failed)
        fmt::print("wakesweep run: index {} and {}\n", (ctx.dir / "study.h5").string(),
                   (ctx.dir / "summary.csv").string());
    if (report.interrupted) {
        fmt::print("wakesweep run: stopped with {} case{} of this {} not done; run the "
                   "same command again to resume (an interrupted case continues from "
                   "the checkpoint in its file)\n",
                   report.unfinished, report.unfinished == 1 ? "" : "s",
                   ctx.shard.count > 1 ? "shard" : "study");
    } else if (report.failed > 0) {
        std::size_t unwritten = 0; // no file: any later run runs them again
        for (const auto& row : report.rows)
            if (row && row->status == model::CaseStatus::failed &&
                row->message.starts_with("cannot write the case file"))
                ++unwritten;
        fmt::print("wakesweep run: {} case{} failed (see the message column; "
                   "--retry-failed runs them again){}\n",
                   report.failed, report.failed == 1 ? "" : "s",
                   unwritten == 0 ? std::string()
                                  : fmt::format("; {} could not be written (a full disk?) and "
                                                "run again on any later run",
                                                unwritten));
    }
    std::fflush(stdout);
}

// An ordinary study: every case once (resume, shards), then the index.
int run_plain(RunContext& ctx) {
    const auto t0 = std::chrono::steady_clock::now();
    const study::StudyRunReport report = run_cases(ctx, ctx.study.cases);
    if (ctx.root) ctx.other_builds.report();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bool index_failed = false;
    if (ctx.root) {
        try {
            io::write_study_index(ctx.dir.string(), ctx.study, report.rows);
        } catch (const std::exception& e) {
            // A full disk: the cases are told below all the same; a later run rewrites it.
            fmt::print(stderr, "wakesweep run: cannot write the index: {}\n", e.what());
            index_failed = true;
        }
        print_study(ctx, report, wall, index_failed);
    }
    // Nobody leaves before the index is written: mpirun ends the whole job as soon as one
    // rank exits with a non-zero code (3 after a stop).
    if (ctx.distributed) index_failed = !ctx.farm->broadcast(index_failed ? "1" : "").empty();
    if (report.interrupted) return cli::k_exit_interrupted;
    if (report.failed > 0 || index_failed) return cli::k_exit_failed;
    return cli::k_exit_ok;
}

// The first line of a run (root).
void print_start(const RunContext& ctx) {
    const io::Study& s = ctx.study;
    const int ranks = ctx.distributed ? ctx.farm->size() : 1;
    if (s.bifurcation)
        fmt::print("wakesweep run: bifurcation study {} ({} point{}, {} over {} values, {}) into "
                   "{} with {} rank{} x {} thread{}\n",
                   s.name, s.cases.size(), s.cases.size() == 1 ? "" : "s", s.bifurcation->parameter,
                   s.bifurcation->values.size(), study::to_string(s.bifurcation->direction),
                   ctx.dir.string(), ranks, ctx.distributed ? "s" : "", ctx.jobs,
                   ctx.jobs == 1 ? "" : "s");
    else if (s.flutter)
        fmt::print("wakesweep run: flutter study {} ({} boundary point{}, flow.u_inf in "
                   "[{}, {}] m/s, tolerance {}) into {} with {} rank{} x {} thread{}\n",
                   s.name, s.cases.size(), s.cases.size() == 1 ? "" : "s", s.flutter->speed_min,
                   s.flutter->speed_max, s.flutter->tolerance, ctx.dir.string(), ranks,
                   ctx.distributed ? "s" : "", ctx.jobs, ctx.jobs == 1 ? "" : "s");
    else
        fmt::print("wakesweep run: study {} ({} cases{}) into {} with {} rank{} x {} "
                   "thread{}\n",
                   s.name, s.cases.size(),
                   ctx.shard.count > 1
                       ? fmt::format(", shard {}/{}", ctx.shard.index, ctx.shard.count)
                       : std::string(),
                   ctx.dir.string(), ranks, ctx.distributed ? "s" : "", ctx.jobs,
                   ctx.jobs == 1 ? "" : "s");
    std::fflush(stdout);
}

// The MPI farm when started by an MPI launcher (none otherwise); throws when several ranks
// were launched for a build without MPI.
std::unique_ptr<study::MpiFarm> start_farm() {
    if (!study::mpi_launched()) return nullptr;
    if (study::mpi_compiled()) return std::make_unique<study::MpiFarm>();
    if (study::mpi_launched_size() > 1)
        throw std::runtime_error("started by an MPI launcher with several ranks, but this "
                                 "wakesweep was built without MPI: every rank would run the "
                                 "whole study");
    return nullptr;
}

// Reads the study and the shard (every rank alike); "" or the exit code's message printed.
std::optional<int> load_inputs(const RunArgs& args, bool root, io::Study& s, study::Shard& shard) {
    try {
        io::StudyLoadOptions load;
        load.ignore_limits = args.ignore_limits;
        s = io::load_study(args.input, load);
    } catch (const io::InputError& e) {
        if (root) fmt::print(stderr, "{}\n", e.what());
        return cli::k_exit_bad_input; // every rank reads the same file and fails alike
    }
    try {
        if (!args.shard.empty()) shard = study::parse_shard(args.shard);
    } catch (const std::invalid_argument& e) {
        if (root) fmt::print(stderr, "wakesweep run: --shard: {}\n", e.what());
        return cli::k_exit_bad_input;
    }
    if ((s.flutter || s.bifurcation) && shard.count > 1) {
        if (root)
            fmt::print(stderr,
                       "wakesweep run: --shard: a {} study cannot be sharded (each "
                       "round needs the one before); run it on MPI ranks instead\n",
                       s.flutter ? "flutter" : "bifurcation");
        return cli::k_exit_bad_input;
    }
    return std::nullopt;
}

// The run's thread plan and scheduler options.
void set_options(RunContext& ctx) {
    // Default: the CPUs this process may use (affinity mask, cgroup quota), shared out
    // between the ranks on this node unless a binding already gave each its own.
    const int ranks_here = ctx.farm != nullptr ? std::max(ctx.farm->local_size(), 1) : 1;
    ctx.jobs = ctx.args.jobs > 0 ? ctx.args.jobs : study::default_threads(ranks_here);
    ctx.options.jobs = ctx.jobs;
    ctx.options.policy.force = ctx.args.force;
    ctx.options.policy.retry_failed = ctx.args.retry_failed;
    ctx.options.shard = ctx.shard;
    ctx.options.stop = cli::install_stop_handlers();
    const bool tty = ::isatty(STDERR_FILENO) == 1;
    ctx.options.progress_interval =
        ctx.args.progress_every > 0.0 ? ctx.args.progress_every : (tty ? 0.5 : 5.0);
    if (ctx.root) ctx.options.progress = ProgressPrinter(tty);
}

int run_command(const RunArgs& args) {
    const std::unique_ptr<study::MpiFarm> farm = start_farm();
    const bool root = farm == nullptr || farm->root();
    const bool distributed = farm != nullptr && farm->size() > 1;
    // N copies started by a scheduler that MPI does not connect would each run the whole study
    // into one directory: refuse before anything is written.
    if (const std::string why =
            study::check_task_world(study::scheduler_task_count(), study::scheduler_task_source(),
                                    farm != nullptr ? farm->size() : 1, study::mpi_compiled());
        !why.empty()) {
        fmt::print(stderr, "wakesweep run: error: {}\n", why);
        return cli::k_exit_bad_input;
    }
    try {
        io::Study s;
        study::Shard shard;
        if (const std::optional<int> code = load_inputs(args, root, s, shard)) return *code;
        // The root locks and prepares DIR; the others wait for it (the broadcast is the
        // barrier) and share its lock, held until the root returns.
        io::OutputLock lock;
        std::string setup_error;
        if (root) setup_error = prepare_output(args, s, shard, lock);
        if (distributed) setup_error = farm->broadcast(setup_error);
        if (!setup_error.empty()) {
            const std::size_t space = setup_error.find(' ');
            if (root) fmt::print(stderr, "wakesweep run: {}\n", setup_error.substr(space + 1));
            return std::atoi(setup_error.c_str());
        }
        RunContext ctx{args, s, shard, farm.get(), root, distributed, 1, fs::path(args.output),
                       {},   {}};
        set_options(ctx);
        if (root) print_start(ctx);
        if (s.bifurcation) return run_bifurcation(ctx);
        return s.flutter ? run_flutter(ctx) : run_plain(ctx);
    } catch (const std::exception& e) {
        if (distributed) {
            fmt::print(stderr, "wakesweep run (rank {}): error: {}\n", farm->rank(), e.what());
            std::fflush(stderr);
            farm->abort(cli::k_exit_failed); // the other ranks would wait for this one
        }
        throw;
    }
}

wakesweep::cli::CommandRunner add_run(CLI::App& app) {
    auto args = std::make_shared<RunArgs>();
    CLI::App* sub = app.add_subcommand(
        "run", "Run a study (threads, or MPI ranks under mpirun); re-run to resume");
    sub->add_option("STUDY", args->input, "study file (YAML)")
        ->required()
        ->check(CLI::ExistingFile);
    sub->add_option("-o,--output", args->output, "output directory (not empty)")
        ->required()
        ->check([](const std::string& text) {
            return text.empty() ? std::string("the output directory must not be empty")
                                : std::string();
        });
    sub->add_option(
           "-j,--jobs", args->jobs,
           "threads per process (default: the CPUs this process may use, i.e. its affinity "
           "mask and cgroup quota, shared by the ranks on the node)")
        ->check(CLI::PositiveNumber);
    sub->add_flag("--force", args->force,
                  "run every case again, even those already done (and take over a directory "
                  "holding another study)");
    sub->add_flag("--retry-failed", args->retry_failed, "run the failed cases again");
    sub->add_flag("--accept-version", args->accept_version,
                  "on resume, keep finished case files written by another wakesweep build "
                  "(by default they run again)");
    sub->add_option("--shard", args->shard,
                    "run only slice i of N (1 <= i <= N), e.g. a job array's task");
    sub->add_flag("--no-fsync", args->no_fsync,
                  "do not fsync each case file before its rename (faster on slow disks; a "
                  "power loss may then lose finished cases, a kill never does)");
    sub->add_flag("--verify", args->verify,
                  "read every stored case file in full first (checksums) and run corrupt ones "
                  "again (see `wakesweep verify`)");
    sub->add_flag("--ignore-limits", args->ignore_limits,
                  "run even cases over the study's limits (steps, memory per case, cases)");
    sub->add_option("--progress-every", args->progress_every,
                    "seconds between progress reports (default 0.5 on a terminal, 5 otherwise)");
    return [args]() -> int { return run_command(*args); };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("run", add_run)
