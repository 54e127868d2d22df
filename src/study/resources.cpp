#include "wakesweep/study/resources.hpp"

#include <fmt/core.h>

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

namespace wakesweep::study {

namespace {

std::optional<std::string> read_first_line(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) return std::nullopt;
    return line;
}

std::optional<int> quota_cpus(double quota, double period) {
    if (!(quota > 0.0) || !(period > 0.0)) return std::nullopt;
    return std::max(1, static_cast<int>(std::ceil(quota / period - 1e-9)));
}

// cgroup v2 cpu.max at `dir`: "max 100000" or "<quota> <period>".
std::optional<int> v2_limit(const std::string& dir) {
    const auto line = read_first_line(dir + "/cpu.max");
    if (!line) return std::nullopt;
    std::istringstream in(*line);
    std::string quota;
    double period = 0.0;
    if (!(in >> quota >> period) || quota == "max") return std::nullopt;
    return quota_cpus(std::strtod(quota.c_str(), nullptr), period);
}

// cgroup v1 cpu.cfs_quota_us / cpu.cfs_period_us at `dir` (quota -1 = unlimited).
std::optional<int> v1_limit(const std::string& dir) {
    const auto quota = read_first_line(dir + "/cpu.cfs_quota_us");
    const auto period = read_first_line(dir + "/cpu.cfs_period_us");
    if (!quota || !period) return std::nullopt;
    return quota_cpus(std::strtod(quota->c_str(), nullptr), std::strtod(period->c_str(), nullptr));
}

std::optional<int> smaller(std::optional<int> a, std::optional<int> b) {
    if (!a) return b;
    if (!b) return a;
    return std::min(*a, *b);
}

} // namespace

std::optional<int> cgroup_cpu_limit(const std::string& cgroup_root,
                                    const std::string& proc_self_cgroup) {
    // The process's cgroups: "0::/user.slice/..." (v2) or "4:cpu,cpuacct:/slurm/..." (v1).
    std::string v2_path, v1_path;
    if (std::ifstream in(proc_self_cgroup); in) {
        std::string line;
        while (std::getline(in, line)) {
            const auto first = line.find(':');
            const auto second = first == std::string::npos ? first : line.find(':', first + 1);
            if (second == std::string::npos) continue;
            const std::string controllers = line.substr(first + 1, second - first - 1);
            const std::string path = line.substr(second + 1);
            if (controllers.empty()) v2_path = path;
            std::stringstream list(controllers);
            for (std::string c; std::getline(list, c, ',');)
                if (c == "cpu") v1_path = path;
        }
    }
    // A quota anywhere from the process's cgroup up to the root limits it: take the smallest.
    std::optional<int> limit;
    const auto walk = [&](const std::string& base, std::string path, auto reader) {
        while (true) {
            limit = smaller(limit, reader(base + (path == "/" ? "" : path)));
            if (path.empty() || path == "/") break;
            const auto slash = path.find_last_of('/');
            path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
        }
    };
    walk(cgroup_root, v2_path.empty() ? "/" : v2_path, v2_limit);
    walk(cgroup_root + "/cpu", v1_path.empty() ? "/" : v1_path, v1_limit);
    walk(cgroup_root + "/cpu,cpuacct", v1_path.empty() ? "/" : v1_path, v1_limit);
    return limit;
}

int affinity_cpus() noexcept {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (::sched_getaffinity(0, sizeof set, &set) == 0) {
        const int n = CPU_COUNT(&set);
        if (n > 0) return n;
    }
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int default_threads(int ranks_on_node) {
    const int ranks = std::max(ranks_on_node, 1);
    const int mask = affinity_cpus();
    const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
    const bool narrowed = online > 0 && mask < online;
    // A mask narrowed for this process is its own; a whole-node mask is shared by the ranks.
    int threads = narrowed ? mask : mask / ranks;
    if (const auto quota = cgroup_cpu_limit()) threads = std::min(threads, *quota / ranks);
    return std::max(1, threads);
}

namespace {
// A launcher's own world size first (under `mpirun` inside a Slurm job the ranks inherit the
// step of mpirun's daemons, one task per node, which says nothing about the world), then
// Slurm's step size (srun without --mpi=... sets only that).
constexpr const char* k_task_variables[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE",
                                            "MPI_LOCALNRANKS", "SLURM_STEP_NUM_TASKS"};

std::pair<int, std::string> task_count() {
    for (const char* name : k_task_variables)
        if (const char* v = std::getenv(name); v != nullptr && *v != '\0') {
            const long n = std::strtol(v, nullptr, 10);
            if (n > 0) return {static_cast<int>(n), fmt::format("{}={}", name, v)};
        }
    return {0, {}};
}
} // namespace

int scheduler_task_count() noexcept {
    try {
        return task_count().first;
    } catch (...) {
        return 0;
    }
}

std::string scheduler_task_source() {
    return task_count().second;
}

std::string check_task_world(int tasks, const std::string& source, int world_size, bool mpi_built) {
    if (tasks <= 1 || world_size > 1) return {};
    if (!mpi_built)
        return fmt::format(
            "the environment says this is one of {} tasks ({}), but this wakesweep was built "
            "without MPI: each task would run the whole study into the same directory. Build "
            "with MPI (libopenmpi-dev), or start one task (srun -n 1, or run it in the batch "
            "script itself), or split the study with --shard i/N",
            tasks, source);
    return fmt::format(
        "the environment says this is one of {} tasks ({}), but MPI sees a world of 1: the "
        "tasks are not connected and each would run the whole study into the same directory. "
        "Start them through MPI (srun --mpi=pmix, or the site's PMI; mpirun -np {}), or start "
        "one task, or split the study with --shard i/N",
        tasks, source, tasks);
}

} // namespace wakesweep::study
