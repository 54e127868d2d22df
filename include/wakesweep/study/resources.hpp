#pragma once
// What this process may use and how it was started: the CPUs it may run on (the default of
// `-j`), and the number of tasks a batch scheduler launched, to catch N copies of a study that
// MPI does not connect (each would run the whole study into the same directory).

#include <optional>
#include <string>

namespace wakesweep::study {

// CPUs of a cgroup quota: ceil(quota / period) of cgroup v2 `cpu.max` ("200000 100000";
// "max ..." = no limit) or cgroup v1 `cpu.cfs_quota_us` / `cpu.cfs_period_us` (-1 = no limit),
// looked up under `cgroup_root` (normally /sys/fs/cgroup, with the process's own cgroup path
// from /proc/self/cgroup). nullopt when there is no quota.
std::optional<int> cgroup_cpu_limit(const std::string& cgroup_root = "/sys/fs/cgroup",
                                    const std::string& proc_self_cgroup = "/proc/self/cgroup");

// CPUs in this process's affinity mask (sched_getaffinity; taskset, srun/mpirun binding).
int affinity_cpus() noexcept;

// Threads for a process that shares its node with `ranks_on_node` MPI ranks: the affinity mask
// when it was narrowed for this process (a binding gives each rank its own cores), else the
// node's CPUs shared out between the ranks; never more than the cgroup quota's share; >= 1.
int default_threads(int ranks_on_node);

// The tasks a launcher or scheduler started alongside this process, from the environment: the
// world size announced by Open MPI, PMI or Hydra launchers, else Slurm's SLURM_STEP_NUM_TASKS
// (set by srun; the batch script itself is one task). 0 when nothing says.
int scheduler_task_count() noexcept;
// Which variable said so, e.g. "SLURM_STEP_NUM_TASKS=4" (empty when none).
std::string scheduler_task_source();

// The refusal of `wakesweep run` when the scheduler started `tasks` > 1 copies but MPI sees a
// world of `world_size` = 1 (or MPI is not built): empty when the start is consistent.
std::string check_task_world(int tasks, const std::string& source, int world_size, bool mpi_built);

} // namespace wakesweep::study
