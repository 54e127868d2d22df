#pragma once
// Running many cases on one process: the result of a case, the queue that hands cases out
// (dynamic scheduling: whoever is free takes the next one, the queue being ordered longest
// expected first, so the long cases do not end up last), the split of threads between cases
// and the vortex kernel, and the thread pool. The MPI farm (mpi_farm.hpp) hands out the same
// queue to ranks.
//
// Results never depend on the schedule: a case is a pure function of its CaseSpec, and the
// vortex kernel's reductions have a fixed order for any number of threads, so giving a case
// 1 or 8 kernel threads, or running it on another rank, gives the same bits.

#include "wakesweep/model/observer.hpp"
#include "wakesweep/study/metrics.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wakesweep::study {

// What the study keeps of a case (one row of the index).
struct CaseResult {
    std::size_t index = 0;                                       // case index in the study [-]
    model::CaseStatus status = model::CaseStatus::failed;        // outcome
    std::string message;                                         // why it ended (may be empty)
    double wall_time = std::numeric_limits<double>::quiet_NaN(); // run time of the case [s]
    std::int64_t steps = 0;                                      // time steps taken [-]
    Metrics metrics;                                             // NaN = not known
    // Numbers a study kind's round runner adds to the row for its client (adaptive_study.hpp,
    // e.g. the cycle measures of a bifurcation step); not stored in the case file or index.
    std::vector<double> measures;
};

// completed, diverged and failed are final (a resume does not re-run them; failed ones with
// --retry-failed); interrupted is not.
bool is_final(model::CaseStatus status);
// Parses "completed" | "diverged" | "failed" | "interrupted".
std::optional<model::CaseStatus> parse_status(std::string_view text);

// Runs case `index` with `kernel_threads` OpenMP threads in its vortex kernel, stores it and
// returns its row. `stop` is polled by the simulation (status interrupted when set). An
// exception escaping it is recorded as status failed with the exception's message.
using CaseRunner =
    std::function<CaseResult(std::size_t index, int kernel_threads, const std::atomic<bool>& stop)>;

// Case indices handed out in a fixed order to any number of threads. Thread-safe.
class WorkQueue {
  public:
    explicit WorkQueue(std::vector<std::size_t> order) : m_order(std::move(order)) {}
    // The next case, or nullopt when the queue is empty or closed.
    std::optional<std::size_t> pop();
    // Up to n next cases.
    std::vector<std::size_t> pop(std::size_t n);
    // Hands out nothing more (SIGTERM).
    void close();
    bool closed() const;
    std::size_t remaining() const;
    std::size_t size() const noexcept { return m_order.size(); }

  private:
    mutable std::mutex m_mutex;
    std::vector<std::size_t> m_order;
    std::size_t m_next = 0;
    bool m_closed = false;
};

// Indices of `cases` ordered by decreasing cost[i] (cost indexed by case index); equal costs
// keep increasing index. Deterministic.
std::vector<std::size_t> longest_first(std::span<const std::size_t> cases,
                                       std::span<const double> cost);

// How `jobs` threads of one process are used for `cases` cases over `ranks` processes: as
// many case threads as there are cases per rank (rounded up), at most `jobs`, and the threads
// left over to the kernel of each case: kernel_threads = jobs / pool (>= 1). So a study with
// fewer cases than cores gives the cores to the vortex kernel of each case instead.
struct ThreadPlan {
    int pool = 1;           // cases run at once in this process [-]
    int kernel_threads = 1; // OpenMP threads of each case's vortex kernel [-]
};
ThreadPlan plan_threads(int jobs, std::size_t cases, int ranks = 1);

// What the pool and the farm report while they run.
struct ExecutionHooks {
    std::function<void(std::size_t index)> started;    // a case was handed to a runner
    std::function<void(CaseResult&& result)> finished; // a case ended (any status)
    std::function<void(std::size_t index)> returned;   // handed out, then dropped unstarted (stop)
    std::function<void()> tick;                        // from the driving thread, periodically
    const std::atomic<bool>* stop = nullptr;           // external stop request (SIGINT/SIGTERM)
    double tick_interval = 0.25;                       // [s]
};
// The pool and farm serialise the calls of started, finished and returned (never two at once).

struct ExecutionSummary {
    bool interrupted = false; // a stop was requested or a case came back interrupted
    std::size_t finished = 0; // cases that ended (any status) [-]
};

// Runs the queue on `plan.pool` threads, each case with `plan.kernel_threads`. The calling
// thread drives: it forwards an external stop (queue closed, running cases told to stop) and
// calls tick. Returns when every started case has ended.
ExecutionSummary run_thread_pool(WorkQueue& queue, ThreadPlan plan, const CaseRunner& run,
                                 const ExecutionHooks& hooks);

// Calls run, turning an exception into a failed result for `index`.
CaseResult run_guarded(const CaseRunner& run, std::size_t index, int kernel_threads,
                       const std::atomic<bool>& stop);

} // namespace wakesweep::study
