#pragma once
// Runs a study: chooses what to run (resume, --force, --retry-failed, --shard), schedules it
// longest expected first on a thread pool or an MPI farm, and returns one row per case. It is
// handed the functions that look up and run one case (CaseStore); it never sees files.
//
// Resume: a case whose stored result exists (its final file opens, carries a status and the
// same hash: the store's business) is skipped when its status is completed or diverged, and
// when it failed unless retry_failed; interrupted cases and cases without a stored result run.
// force runs every case of the shard. A shard i/N (1 <= i <= N) takes a deterministic slice:
// the cases are dealt, longest expected first, each to the shard with the least expected
// cost so far (ties to the lowest shard: so equal costs go round robin), which every job of a
// job array computes alike from the study alone.

#include "wakesweep/study/mpi_farm.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace wakesweep::study {

struct Shard {
    std::size_t index = 1; // i of i/N, 1-based [-]
    std::size_t count = 1; // N [-]
};
// Parses "i/N"; throws std::invalid_argument unless 1 <= i <= N.
Shard parse_shard(std::string_view text);
// Cases of `shard` (increasing index) for the given expected costs (one per case).
std::vector<std::size_t> shard_cases(std::span<const double> cost, Shard shard);

struct RunPolicy {
    bool force = false;        // run every case of the shard again
    bool retry_failed = false; // run failed cases again
};
// Whether a case with this stored result runs (see above).
bool needs_run(const std::optional<CaseResult>& stored, RunPolicy policy);

struct CaseStore {
    // The trusted stored result of case i (any status), or nullopt. Called on the root only.
    std::function<std::optional<CaseResult>(std::size_t index)> stored;
    // Runs and stores case i (see CaseRunner). Called on any rank, from worker threads.
    CaseRunner run;
};

struct StudyProgress {
    std::size_t cases = 0;       // cases of the study [-]
    std::size_t in_shard = 0;    // cases of this shard [-]
    std::size_t skipped = 0;     // already done (resume) [-]
    std::size_t to_run = 0;      // chosen to run now [-]
    std::size_t done = 0;        // of to_run, ended with a final status [-]
    std::size_t running = 0;     // handed out, not ended [-]
    std::size_t completed = 0;   // of to_run [-]
    std::size_t diverged = 0;    // of to_run [-]
    std::size_t failed = 0;      // of to_run [-]
    std::size_t interrupted = 0; // of to_run [-]
    double elapsed = 0.0;        // since the first case was handed out [s]
    double eta = 0.0;            // expected time left; NaN when unknown [s]
    bool final = false;          // the last report of the run
};

struct StudyRunOptions {
    int jobs = 1;                                       // threads per process [-]
    RunPolicy policy;                                   // force / retry_failed
    Shard shard;                                        // the slice to run
    const std::atomic<bool>* stop = nullptr;            // SIGINT/SIGTERM flag of this process
    std::function<void(const StudyProgress&)> progress; // on the root, from the driving thread
    double progress_interval = 0.5;                     // between progress calls [s]
};

struct StudyRunReport {
    bool root = true; // false on MPI worker ranks, which have no rows
    // One row per case of the study, the latest known: this run's result, or the stored one
    // (re-read at the end for cases outside the shard); nullopt = never run (pending).
    std::vector<std::optional<CaseResult>> rows;
    StudyProgress counts;       // over the shard, as in the last progress report
    std::size_t failed = 0;     // cases of the shard whose latest status is failed [-]
    std::size_t unfinished = 0; // cases of the shard without a final status [-]
    bool interrupted = false;   // stopped early: some case of the shard is not final
};

// Runs the study whose cases have the expected costs `cost` (one per case, index order).
// With a farm, collective over its ranks (each rank passes the same costs and a store that
// runs the same cases); rows and counts are on the root, `failed` and `interrupted` on all.
StudyRunReport run_study(std::span<const double> cost, const CaseStore& store,
                         const StudyRunOptions& options, MpiFarm* farm = nullptr);

} // namespace wakesweep::study
