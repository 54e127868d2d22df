#pragma once
// The engine tests' way of running the `wakesweep` command: a scratch directory per test under
// the build tree, the command run through /bin/sh with its output captured, or as a child
// process (fork + exec) that a test can signal, and the case files of an output directory.

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hdf5.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace wakesweep::test {

// BUILD/test-output/SUITE/NAME, emptied.
inline std::filesystem::path scratch_dir(const std::string& suite, const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::path(WAKESWEEP_BINARY_DIR) / "test-output" / suite / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// The whole content of a file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

struct CliResult {
    int code = -1; // exit code; when killed by a signal -1 (run_cli), 128 + it (run_cli_process)
    std::string output; // stdout and stderr
};

// `env_prefix wakesweep arguments` (e.g. env_prefix "SLURM_STEP_NUM_TASKS=4 "), the log kept
// in BUILD/test-output/SUITE/log-PID.txt.
inline CliResult run_cli(const std::string& suite, const std::string& arguments,
                         const std::string& env_prefix = "") {
    const std::filesystem::path log = std::filesystem::path(WAKESWEEP_BINARY_DIR) / "test-output" /
                                      suite / ("log-" + std::to_string(::getpid()) + ".txt");
    std::filesystem::create_directories(log.parent_path());
    const std::string command =
        env_prefix + "'" + WAKESWEEP_CLI + "' " + arguments + " > '" + log.string() + "' 2>&1";
    const int status = std::system(command.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.output = read_text(log);
    return r;
}

struct SpawnOptions {
    std::filesystem::path cwd; // the child's working directory (empty: the test's)
    // > 0: RLIMIT_FSIZE in bytes with SIGXFSZ ignored, so a write past it fails with EFBIG.
    long file_limit = 0;
};

// `wakesweep arguments` as a child process (fork + exec, no shell), stdout and stderr to `log`;
// its pid, for wait_exit (and kill).
inline pid_t spawn_cli(const std::vector<std::string>& arguments, const std::filesystem::path& log,
                       const SpawnOptions& options = {}) {
    std::string program = WAKESWEEP_CLI;
    std::vector<std::string> copy = arguments;
    std::vector<char*> argv{program.data()};
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        if (!options.cwd.empty() && ::chdir(options.cwd.c_str()) != 0) ::_exit(126);
        if (options.file_limit > 0) {
            ::signal(SIGXFSZ, SIG_IGN);
            const rlimit limit{static_cast<rlim_t>(options.file_limit),
                               static_cast<rlim_t>(options.file_limit)};
            ::setrlimit(RLIMIT_FSIZE, &limit);
        }
        ::execv(program.c_str(), argv.data());
        ::_exit(127);
    }
    return pid;
}

// The child's exit code, 128 + the signal when one killed it.
inline int wait_exit(pid_t pid) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return -1;
}

// spawn_cli and wait_exit, the output read back (log in BUILD/test-output/SUITE/log-PID.txt);
// code is 128 + the signal when one killed it.
inline CliResult run_cli_process(const std::string& suite,
                                 const std::vector<std::string>& arguments,
                                 const SpawnOptions& options = {}) {
    const std::filesystem::path log = std::filesystem::path(WAKESWEEP_BINARY_DIR) / "test-output" /
                                      suite / ("log-" + std::to_string(::getpid()) + ".txt");
    std::filesystem::create_directories(log.parent_path());
    CliResult r;
    r.code = wait_exit(spawn_cli(arguments, log, options));
    r.output = read_text(log);
    return r;
}

// The names of the final case files (no .part) in OUT/cases.
inline std::set<std::string> case_files(const std::filesystem::path& out) {
    std::set<std::string> names;
    std::error_code ec;
    if (!std::filesystem::exists(out / "cases", ec)) return names;
    for (const auto& e : std::filesystem::directory_iterator(out / "cases"))
        if (e.path().extension() == ".h5") names.insert(e.path().filename().string());
    return names;
}

// The inode of each final case file of OUT/cases: a rewrite (.part renamed over it) changes it.
inline std::map<std::string, ino_t> case_inodes(const std::filesystem::path& out) {
    std::map<std::string, ino_t> m;
    for (const std::string& name : case_files(out)) {
        struct stat st {};
        if (::stat((out / "cases" / name).c_str(), &st) == 0) m[name] = st.st_ino;
    }
    return m;
}

// The one file of OUT/cases whose name ends in `suffix` (".h5", ".h5.part"), or "".
inline std::filesystem::path find_case(const std::filesystem::path& out,
                                       const std::string& suffix) {
    std::error_code ec;
    if (!std::filesystem::exists(out / "cases", ec)) return {};
    for (const auto& e : std::filesystem::directory_iterator(out / "cases", ec)) {
        const std::string name = e.path().filename().string();
        if (name.size() > suffix.size() && name.ends_with(suffix)) return e.path();
    }
    return {};
}

// Rewrites (or, with an empty text, deletes) a root string attribute of an HDF5 file in place,
// e.g. a case file's status; throws std::runtime_error when it cannot.
inline void set_root_attribute(const std::string& path, const char* name, const std::string& text) {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0) throw std::runtime_error("cannot open " + path + " to write");
    bool ok = H5Aexists(file, name) <= 0 || H5Adelete(file, name) >= 0;
    if (ok && !text.empty()) {
        const hid_t type = H5Tcopy(H5T_C_S1);
        H5Tset_size(type, text.size());
        const hid_t space = H5Screate(H5S_SCALAR);
        const hid_t attr = H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
        ok = attr >= 0 && H5Awrite(attr, type, text.data()) >= 0;
        if (attr >= 0) H5Aclose(attr);
        H5Sclose(space);
        H5Tclose(type);
    }
    ok = H5Fclose(file) >= 0 && ok;
    if (!ok) throw std::runtime_error(std::string("cannot set attribute ") + name + " of " + path);
}

// Equal bit for bit (a NaN equals a NaN of the same bits), e.g. two datasets read back.
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

} // namespace wakesweep::test
