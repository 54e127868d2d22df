// MPI launcher detection and the farm's stand-ins in a build without MPI (no <mpi.h> here).
#include "wakesweep/study/mpi_farm.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace wakesweep::study {

namespace {
// World-size variables of Open MPI, MPICH/Hydra and Intel MPI (PMI), in that order.
constexpr const char* k_size_variables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"};
// Variables that only say "started by a launcher" (PMIx: srun --mpi=pmix, prterun).
constexpr const char* k_rank_variables[] = {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"};
} // namespace

int mpi_launched_size() noexcept {
    for (const char* name : k_size_variables)
        if (const char* v = std::getenv(name); v != nullptr && *v != '\0') {
            const long n = std::strtol(v, nullptr, 10);
            if (n > 0) return static_cast<int>(n);
        }
    return 0;
}

bool mpi_launched() noexcept {
    if (mpi_launched_size() > 0) return true;
    for (const char* name : k_rank_variables)
        if (const char* v = std::getenv(name); v != nullptr && *v != '\0') return true;
    return false;
}

#ifndef WAKESWEEP_HAVE_MPI
bool mpi_compiled() noexcept {
    return false;
}

MpiFarm::MpiFarm() {
    throw std::runtime_error("this wakesweep was built without MPI");
}

MpiFarm::~MpiFarm() = default;

ExecutionSummary MpiFarm::run(const std::vector<std::size_t>&, int, const CaseRunner&,
                              const ExecutionHooks&) {
    throw std::runtime_error("this wakesweep was built without MPI");
}

std::string MpiFarm::broadcast(const std::string& text) const {
    return text;
}

void MpiFarm::abort(int code) const {
    std::_Exit(code);
}
#endif

} // namespace wakesweep::study
