// Provenance and start-up checks of `wakesweep run`: --version and the attributes of every file
// (CF Conventions/history, version, git commit, build), a resume that re-runs case files of
// another build unless --accept-version, the refusal of N scheduler tasks that MPI does not
// connect, the CPU count behind the default -j (affinity mask, cgroup v1/v2 quotas), and the
// calibration of `plan` (a timed probe, or the finished cases of a directory; flutter studies
// by their evaluations).

#include "support/cli_runner.hpp"
#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/hdf5.hpp"
#include "wakesweep/io/provenance.hpp"
#include "wakesweep/study/calibration.hpp"
#include "wakesweep/study/resources.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <sched.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace wakesweep;
using test::set_root_attribute;

namespace {

fs::path scratch(const std::string& name) {
    return test::scratch_dir("provenance", name);
}

using Result = test::CliResult;

// `env_prefix` e.g. "SLURM_STEP_NUM_TASKS=4 " (run through /bin/sh).
Result run_cli(const std::string& arguments, const std::string& env_prefix = "") {
    return test::run_cli("provenance", arguments, env_prefix);
}

// Six 30-step cases of the paper's section.
fs::path write_study(const fs::path& dir) {
    const fs::path p = dir / "study.yaml";
    std::ofstream(p) << "study: {name: provenance, seed: 1}\n"
                        "base:\n"
                        "  section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, "
                        "f_alpha_hz: 5.0}\n"
                        "  motion: {type: aeroelastic, initial: {alpha_deg: 5.0}}\n"
                        "  solver: {dt: 4.0e-3, t_end: 0.12}\n"
                        "  output: {wake_every: 10}\n"
                        "sweep:\n  grid:\n    flow.u_inf: [8.0, 10.0, 12.0]\n"
                        "    section.mu: [0.05, 0.1]\n";
    return p;
}

std::map<std::string, std::string> string_attributes(const fs::path& file) {
    const io::hdf5::File f = io::hdf5::File::open_read_only(file.string());
    std::map<std::string, std::string> out;
    for (const std::string& name : f.attribute_names())
        if (f.attribute_class(name) == io::hdf5::AttributeClass::string)
            out[name] = f.string_attribute(name);
    return out;
}

std::set<std::string> case_files(const fs::path& out) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(out / "cases"))
        if (e.path().extension() == ".h5") names.insert(e.path().string());
    return names;
}

ino_t inode(const std::string& path) {
    struct stat st {};
    ::stat(path.c_str(), &st);
    return st.st_ino;
}

// The commit the CLI names in `--version` (the CLI may be built at another commit than this
// test when only one target was rebuilt, so the files are compared with the CLI's own).
std::string cli_commit() {
    const std::string out = run_cli("--version").output;
    const auto at = out.find("(git ");
    const auto end = out.find(')', at);
    REQUIRE(at != std::string::npos);
    REQUIRE(end != std::string::npos);
    return out.substr(at + 5, end - at - 5);
}

void write_text(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
}

} // namespace

TEST_CASE("wakesweep --version names the program version and the git commit", "[cli][provenance]") {
    const Result r = run_cli("--version");
    REQUIRE(r.code == 0);
    CHECK(r.output.find("wakesweep " + io::program_version() + " (git ") != std::string::npos);
    const std::string commit = cli_commit();
    CHECK_FALSE(commit.empty());
    // 12 hex digits (and -dirty), or "unknown" outside a git checkout
    CHECK((commit == "unknown" || commit.find_first_not_of("0123456789abcdef") >= 12));
    CHECK(io::version_text() ==
          "wakesweep " + io::program_version() + " (git " + io::git_commit() + ")");
    CHECK(io::build_id().rfind(io::program_version(), 0) == 0);
}

TEST_CASE("every case file and the study index carry CF Conventions, history and the build",
          "[cli][provenance]") {
    const fs::path dir = scratch("attributes");
    const fs::path out = dir / "out";
    const Result r = run_cli("run '" + write_study(dir).string() + "' -o '" + out.string() +
                             "' -j 2 --progress-every 100");
    REQUIRE(r.code == 0);
    std::set<std::string> files = case_files(out);
    REQUIRE(files.size() == 6);
    files.insert((out / "study.h5").string());
    const std::string commit = cli_commit();
    const std::string build =
        commit == "unknown" ? io::program_version() : io::program_version() + "+" + commit;
    for (const std::string& f : files) {
        INFO(f);
        const auto a = string_attributes(f);
        CHECK(a.at("Conventions") == "CF-1.8");
        CHECK(a.at("wakesweep_version") == io::program_version());
        CHECK(a.at("wakesweep_git_commit") == commit);
        CHECK(a.at("wakesweep_build") == build);
        // CF history: a UTC time stamp, the program and the command line that wrote the file.
        const std::string& h = a.at("history");
        CHECK(h.size() > 21);
        CHECK(h[10] == 'T');
        CHECK(h[19] == 'Z');
        CHECK(h.find("wakesweep " + io::program_version() + " (git " + commit + ")") !=
              std::string::npos);
        CHECK(h.find("wakesweep run ") != std::string::npos);
        CHECK(h.find(" -j 2") != std::string::npos);
    }
}

TEST_CASE("a resume re-runs case files of another build and says so, unless --accept-version",
          "[cli][provenance]") {
    const fs::path dir = scratch("resume");
    const fs::path out = dir / "out";
    const std::string args =
        "run '" + write_study(dir).string() + "' -o '" + out.string() + "' -j 2";
    REQUIRE(run_cli(args).code == 0);
    const std::set<std::string> files = case_files(out);
    REQUIRE(files.size() == 6);
    auto it = files.begin();
    const std::string older = *it++;   // a build before the attribute existed
    const std::string another = *it++; // another commit
    set_root_attribute(older, "wakesweep_build", "");
    set_root_attribute(another, "wakesweep_build", "0.0.9+0123456789ab");
    std::map<std::string, ino_t> before;
    for (const std::string& f : files) before[f] = inode(f);
    const std::string before_build = string_attributes(*std::next(files.begin(), 2))
                                         .at("wakesweep_build"); // a file the CLI wrote

    SECTION("by default they run again, the others are kept") {
        const Result r = run_cli(args);
        REQUIRE(r.code == 0);
        CHECK(r.output.find("running them again (--accept-version keeps them)") !=
              std::string::npos);
        CHECK(r.output.find("2 case files of another build ran again") != std::string::npos);
        CHECK(r.output.find("0.0.9+0123456789ab: 1") != std::string::npos);
        CHECK(r.output.find("4 skipped") != std::string::npos);
        for (const std::string& f : files) {
            INFO(f);
            CHECK((inode(f) != before[f]) == (f == older || f == another));
            CHECK(string_attributes(f).at("wakesweep_build") == before_build);
        }
        const Result again = run_cli(args);
        CHECK(again.output.find("another build") == std::string::npos);
        CHECK(again.output.find("6 skipped") != std::string::npos);
    }
    SECTION("--accept-version keeps them") {
        const Result r = run_cli(args + " --accept-version");
        REQUIRE(r.code == 0);
        CHECK(r.output.find("another build") == std::string::npos);
        CHECK(r.output.find("6 skipped") != std::string::npos);
        for (const std::string& f : files) CHECK(inode(f) == before[f]);
    }
}

TEST_CASE("run refuses N scheduler tasks that MPI does not connect, before writing anything",
          "[cli][provenance][scheduler]") {
    const fs::path dir = scratch("tasks");
    const fs::path out = dir / "out";
    const std::string args =
        "run '" + write_study(dir).string() + "' -o '" + out.string() + "' -j 1";
    // srun without --mpi: every task sees SLURM_STEP_NUM_TASKS but no PMI, so a world of 1.
    const Result r = run_cli(args, "SLURM_STEP_NUM_TASKS=4 ");
    CHECK(r.code == 2);
    CHECK(r.output.find("one of 4 tasks (SLURM_STEP_NUM_TASKS=4)") != std::string::npos);
    CHECK(r.output.find("--shard") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    // One task (a job array's srun -n 1, or the batch script itself) runs.
    CHECK(run_cli(args, "SLURM_STEP_NUM_TASKS=1 SLURM_NTASKS=8 ").code == 0);

    // A launcher's own world size wins over Slurm's step (mpirun -np 1 inside a 2-node job:
    // the rank inherits the step of mpirun's daemons, one per node).
    ::setenv("SLURM_STEP_NUM_TASKS", "2", 1);
    CHECK(study::scheduler_task_count() == 2);
    CHECK(study::scheduler_task_source() == "SLURM_STEP_NUM_TASKS=2");
    ::setenv("OMPI_COMM_WORLD_SIZE", "1", 1);
    CHECK(study::scheduler_task_count() == 1);
    ::unsetenv("OMPI_COMM_WORLD_SIZE");
    ::unsetenv("SLURM_STEP_NUM_TASKS");
    CHECK(study::check_task_world(0, "", 1, true).empty());
    CHECK(study::check_task_world(1, "x", 1, false).empty());
    CHECK(study::check_task_world(4, "x", 4, true).empty());
    CHECK(study::check_task_world(4, "x", 1, true).find("MPI sees a world of 1") !=
          std::string::npos);
    CHECK(study::check_task_world(4, "x", 1, false).find("built without MPI") != std::string::npos);
}

TEST_CASE("the CPU count obeys the affinity mask and the cgroup v1 and v2 quotas",
          "[provenance][resources]") {
    const fs::path root = scratch("cgroup");
    SECTION("cgroup v2: the smallest quota on the path from the process's cgroup up") {
        write_text(root / "proc_self_cgroup", "0::/slurm/job_7/step_0\n");
        write_text(root / "sys/cpu.max", "max 100000\n");
        write_text(root / "sys/slurm/cpu.max", "800000 100000\n");
        write_text(root / "sys/slurm/job_7/cpu.max", "250000 100000\n"); // 2.5 CPUs -> 3
        write_text(root / "sys/slurm/job_7/step_0/cpu.max", "max 100000\n");
        const auto limit =
            study::cgroup_cpu_limit((root / "sys").string(), (root / "proc_self_cgroup").string());
        REQUIRE(limit.has_value());
        CHECK(*limit == 3);
    }
    SECTION("cgroup v2 without a quota") {
        write_text(root / "proc_self_cgroup", "0::/user.slice\n");
        write_text(root / "sys/cpu.max", "max 100000\n");
        write_text(root / "sys/user.slice/cpu.max", "max 100000\n");
        CHECK_FALSE(
            study::cgroup_cpu_limit((root / "sys").string(), (root / "proc_self_cgroup").string()));
    }
    SECTION("cgroup v1: cfs quota and period of the cpu controller (-1 = none)") {
        write_text(root / "proc_self_cgroup", "5:memory:/job\n4:cpu,cpuacct:/job\n");
        write_text(root / "sys/cpu/cpu.cfs_quota_us", "-1\n");
        write_text(root / "sys/cpu/cpu.cfs_period_us", "100000\n");
        write_text(root / "sys/cpu/job/cpu.cfs_quota_us", "200000\n");
        write_text(root / "sys/cpu/job/cpu.cfs_period_us", "100000\n");
        const auto limit =
            study::cgroup_cpu_limit((root / "sys").string(), (root / "proc_self_cgroup").string());
        REQUIRE(limit.has_value());
        CHECK(*limit == 2);
    }
    SECTION("this process: within the affinity mask, at least one") {
        cpu_set_t set;
        CPU_ZERO(&set);
        REQUIRE(::sched_getaffinity(0, sizeof set, &set) == 0);
        CHECK(study::affinity_cpus() == CPU_COUNT(&set));
        CHECK(study::default_threads(1) >= 1);
        CHECK(study::default_threads(1) <= study::affinity_cpus());
        CHECK(study::default_threads(1000) == 1);
    }
}

TEST_CASE("the default -j of run follows the affinity mask (taskset)", "[cli][resources]") {
    if (std::system("command -v taskset > /dev/null 2>&1") != 0) {
        WARN("taskset not installed: skipped");
        return;
    }
    const fs::path dir = scratch("taskset");
    const Result r =
        run_cli("run '" + write_study(dir).string() + "' -o '" + (dir / "out").string() + "'",
                "taskset -c 0 ");
    REQUIRE(r.code == 0);
    CHECK(r.output.find("with 1 rank x 1 thread") != std::string::npos);
}

TEST_CASE("plan calibrates its estimate by a probe or by the finished cases",
          "[cli][plan][calibration]") {
    const fs::path dir = scratch("plan");
    const fs::path study = write_study(dir);
    const Result probe = run_cli("plan -q '" + study.string() + "' -j 2");
    REQUIRE(probe.code == 0);
    CHECK(probe.output.find("calibrated by a ") != std::string::npos);
    CHECK(probe.output.find("x the reference model's time") != std::string::npos);
    const Result plain = run_cli("plan -q '" + study.string() + "' -j 2 --no-probe");
    CHECK(plain.output.find("not calibrated (--no-probe)") != std::string::npos);
    CHECK(plain.output.find("6 cases, 180 time steps") != std::string::npos);

    const fs::path out = dir / "out";
    REQUIRE(run_cli("run '" + study.string() + "' -o '" + out.string() + "' -j 2").code == 0);
    const Result done = run_cli("plan -q '" + study.string() + "' -o '" + out.string() + "'");
    REQUIRE(done.code == 0);
    CHECK(done.output.find("6 cases (6 finished, 0 to run)") != std::string::npos);
    CHECK(done.output.find("calibrated on the 6 finished cases") != std::string::npos);
    CHECK(done.output.find("expected cost 0.0 s on one core") != std::string::npos);

    // the probe's arithmetic: a factor from the measured time of the shortened case
    model::CaseSpec spec;
    spec.solver.dt = 4e-3;
    spec.solver.t_end = 4.0; // 1000 steps: longer than the probe's budget
    const study::ProbeResult r = study::probe_speed(spec, 1, 1, 0.05);
    CHECK(r.steps >= 50);
    CHECK(r.steps < 1000);
    CHECK(r.factor > 0.0);
    CHECK(r.seconds > 0.0);
}

TEST_CASE("plan estimates a flutter study by its expected evaluations", "[cli][plan][flutter]") {
    const Result r = run_cli("plan -q '" + std::string(WAKESWEEP_SOURCE_DIR) +
                             "/tests/engine/data/flutter_flat.yaml' -j 2 --no-probe");
    REQUIRE(r.code == 0);
    // scan 3, then two rounds of two: 7 evaluations of each of the two points, in 3 rounds
    CHECK(r.output.find("2 boundary points x about 7 evaluations (3 rounds; at most 12)") !=
          std::string::npos);
    study::FlutterSettings f;
    f.scan = 3;
    f.max_evaluations = 12;
    CHECK(study::expected_flutter_evaluations(f) == 7);
    CHECK(study::expected_flutter_rounds(f) == 3);
    f.max_evaluations = 4;
    CHECK(study::expected_flutter_evaluations(f) == 4);
    CHECK(study::expected_flutter_rounds(f) == 2);
}
