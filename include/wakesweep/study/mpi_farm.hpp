#pragma once
// The MPI master-worker farm: cases handed out one at a time to ranks that ask for work, the
// same queue order (longest expected first) as the thread pool. Every rank, the root
// included, runs cases on its own threads; only each rank's main thread calls MPI
// (MPI_THREAD_FUNNELED), and <mpi.h> is seen only by src/study/mpi_farm.cpp. Cases run
// in-process (no fork, no system()); each rank stores its cases itself (shared file system),
// the root receives each case's row.
//
// Protocol (tags): a worker sends REQUEST {free slots, finished rows}; the root answers every
// REQUEST with ASSIGN {case indices (at most the free slots), exhausted flag}. On a stop
// (SIGINT/SIGTERM on any rank, or a case that came back interrupted) the root stops handing
// out and sends INTERRUPT to the workers, whose running cases then stop (status interrupted)
// and whose unstarted cases are handed back. A worker leaves with BYE {rows, handed-back
// indices} once it has nothing left.

#include "wakesweep/study/scheduler.hpp"

#include <string>
#include <vector>

namespace wakesweep::study {

// Whether this build has MPI (src/study/mpi_farm.cpp compiled).
bool mpi_compiled() noexcept;
// Whether an MPI launcher started this process (mpirun/mpiexec/srun environment variables of
// Open MPI, MPICH/Hydra, PMI or PMIx), and the world size it announces (0: unknown).
bool mpi_launched() noexcept;
int mpi_launched_size() noexcept;

class MpiFarm {
  public:
    // Initialises MPI. Throws std::runtime_error in a build without MPI.
    MpiFarm();
    // Finalises MPI.
    ~MpiFarm();
    MpiFarm(const MpiFarm&) = delete;
    MpiFarm& operator=(const MpiFarm&) = delete;

    int rank() const noexcept { return m_rank; }
    int size() const noexcept { return m_size; }
    bool root() const noexcept { return m_rank == 0; }
    // Ranks on this node (MPI_COMM_TYPE_SHARED), to split the node's cores between them.
    int local_size() const noexcept { return m_local_size; }

    // Collective. The root hands out `order` (ignored on other ranks); every rank runs cases
    // on plan_threads(jobs, order size, size()) threads. Hooks are called on the root only,
    // except `stop`, each rank's own stop flag.
    ExecutionSummary run(const std::vector<std::size_t>& order, int jobs, const CaseRunner& run,
                         const ExecutionHooks& hooks);
    // Collective: the root's text on every rank.
    std::string broadcast(const std::string& text_on_root) const;
    // Ends every rank (MPI_Abort), e.g. after an error on one rank that the others wait on.
    [[noreturn]] void abort(int code) const;

  private:
    int m_rank = 0;
    int m_size = 1;
    int m_local_size = 1;
};

} // namespace wakesweep::study
