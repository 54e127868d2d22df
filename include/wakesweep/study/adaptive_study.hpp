#pragma once
// The driver of adaptive studies: rounds of ordinary cases whose next round depends on the
// results of the earlier ones. The flutter search (FlutterStudy, flutter_search.hpp) is one
// client; a bifurcation continuation (branches of cases run in order, each starting from the
// checkpoint of the case before) is another. docs/architecture.md, "A study kind".
//
// Roles:
//   AdaptiveClient  the study kind: which cases the next round runs, given every result so
//                   far (no files, no threads, no MPI);
//   RoundRunner     the layer above (io + cli: case files, resume, threads and ranks through
//                   run_study): runs one round's cases and hands back their rows;
//   run_adaptive    the loop between them, and the broadcast that keeps the ranks in step.
//
// Evaluation index: every case the driver runs gets the next index, in round order and within
// a round in the client's order (0, 1, 2, ...); a case's `restart_from` names an earlier one.
//
// Replay on resume: a client's next round must be a function of the results it was given
// alone (no clocks, no randomness without a fixed seed, no thread or rank count). A resumed
// study then asks for the same cases in the same order; the runner finds those already done
// among its stored files (their ids are the hashes of their parameters) instead of running
// them, and the rounds go on from where they stopped. The same holds for any number of
// threads or ranks, since only the results decide.
//
// MPI: run_adaptive is collective. The runner runs every round on all ranks (run_study);
// the root's rows are then broadcast byte for byte (encode_rows), so every rank's client sees
// the same results and asks for the same next round.

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/study/mpi_farm.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wakesweep::study {

// One case a client asks for: an ordinary case (its id is the hash of `spec`'s parameters).
struct AdaptiveCase {
    model::CaseSpec spec;  // the resolved case
    std::size_t group = 0; // the client's unit it belongs to: a flutter point, a branch [-]
    // The evaluation whose final state (checkpoint) this case starts from, with `spec`'s
    // parameters (a continuation step); none: from spec.motion.initial at t = 0.
    std::optional<std::size_t> restart_from;
};

// An adaptive study kind.
class AdaptiveClient {
  public:
    virtual ~AdaptiveClient() = default;
    // The cases of the next round; empty once the study has ended.
    virtual std::vector<AdaptiveCase> next_round() = 0;
    // The rows of the round just run, one per case of next_round() in its order (a case the
    // runner could not run has status interrupted only when the round was interrupted, and
    // then add_results is not called).
    virtual void add_results(std::span<const CaseResult> rows) = 0;
};

// What a runner gives back for one round.
struct RoundRun {
    std::vector<std::optional<CaseResult>> rows; // one per case (root; nullopt = not run)
    bool interrupted = false;                    // stopped (SIGINT/SIGTERM): on every rank
    std::size_t failed = 0;                      // cases whose status is failed [-]
};
// Runs (or finds stored) the cases of a round; `first` is the evaluation index of cases[0].
// Collective under MPI, like run_study.
using RoundRunner = std::function<RoundRun(std::span<const AdaptiveCase> cases, std::size_t first)>;

struct AdaptiveReport {
    std::vector<AdaptiveCase> evaluations;       // every case run, by evaluation index
    std::vector<std::optional<CaseResult>> rows; // one per evaluation (the same on every rank)
    std::size_t rounds = 0;                      // rounds run [-]
    std::size_t failed = 0;                      // failed cases over all rounds [-]
    bool interrupted = false;                    // a round was stopped: the study did not end
};

struct AdaptiveOptions {
    MpiFarm* farm = nullptr; // collective over its ranks when set (and more than one)
    // Rounds at most (a guard against a client that never ends) [-]
    std::size_t max_rounds = std::numeric_limits<std::size_t>::max();
};

// Runs rounds until the client asks for none, a round is interrupted, or max_rounds.
AdaptiveReport run_adaptive(AdaptiveClient& client, const RoundRunner& run_round,
                            const AdaptiveOptions& options = {});

// The rows of a round as bytes and back, exactly (every double's bits, the message): what
// run_adaptive broadcasts. A row not run (nullopt) comes back as nullopt. decode_rows throws
// std::runtime_error on bytes that encode_rows did not write.
std::string encode_rows(std::span<const std::optional<CaseResult>> rows);
std::vector<std::optional<CaseResult>> decode_rows(const std::string& bytes);

} // namespace wakesweep::study
