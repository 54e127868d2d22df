// Issue 15: nothing lost under concurrency, full disks and absurd inputs. `wakesweep run`,
// `plan`, `case` and `verify` as child processes: the output directory's lock (a second run
// exits 4 at once), write errors (a file-size limit with SIGXFSZ ignored gives EFBIG on any
// file system; a small tmpfs gives ENOSPC where the test may mount one) failing the case with
// one line naming file and errno, exit 1, no crash, no .part left, and a resume equal to a
// clean run; inputs never overwritten; located input errors; resource limits before anything
// runs; Fletcher-32 checksums and `verify`; UTF-8 attributes.

#include "support/cli_runner.hpp"
#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/hdf5.hpp"
#include "wakesweep/io/output_dir.hpp"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace wakesweep;
using test::case_files;

namespace {

fs::path scratch(const std::string& name) {
    return test::scratch_dir("robustness", name);
}

using Result = test::CliResult; // code 128 + the signal when one killed it

// `wakesweep ARGS` in `cwd`, stdout and stderr captured; file_limit > 0 sets RLIMIT_FSIZE
// (bytes) with SIGXFSZ ignored, so a write past it fails with EFBIG.
Result run(const std::vector<std::string>& arguments, const fs::path& cwd = {},
           long file_limit = 0) {
    return test::run_cli_process("robustness", arguments, {cwd, file_limit});
}

// Short cases of the paper's section (20 steps); `extra` is appended to the sweep's grid.
std::string study_text(const std::string& speeds, double t_end = 0.1) {
    std::ostringstream s;
    s << "study: {name: robust}\n"
         "base:\n"
         "  section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}\n"
         "  flow: {u_inf: 10.0}\n"
         "  motion: {type: aeroelastic, initial: {alpha_deg: 5.0}}\n"
         "  solver: {dt: 5.0e-3, t_end: "
      << t_end
      << "}\n"
         "sweep:\n  grid:\n    flow.u_inf: "
      << speeds << "\n";
    return s.str();
}

fs::path write(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// Every file below `dir` whose name ends in .part (none may be left behind).
std::vector<std::string> parts(const fs::path& dir) {
    std::vector<std::string> out;
    if (!fs::exists(dir)) return out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().string().ends_with(".part")) out.push_back(e.path().string());
    return out;
}

// The datasets of a case file that hold results, by name (what must not depend on how a
// study got to its end).
std::map<std::string, std::vector<double>> case_data(const fs::path& file) {
    const io::hdf5::File f = io::hdf5::File::open_read_only(file.string());
    std::map<std::string, std::vector<double>> data;
    for (const char* name : {"time", "Hx", "Hz", "alpha", "Gamma_b", "Fn", "Ft", "M", "lift"})
        data[name] = f.open_dataset(name).read<double>();
    const io::hdf5::Group wake = f.open_group("wake");
    for (const char* name : {"x", "z", "gamma", "time"})
        data[std::string("wake/") + name] = wake.open_dataset(name).read<double>();
    return data;
}

// Cases of two study directories equal: same files, same data, same status.
void require_same_cases(const fs::path& a, const fs::path& b) {
    REQUIRE(case_files(a) == case_files(b));
    for (const std::string& name : case_files(a)) {
        INFO(name);
        CHECK(case_data(a / "cases" / name) == case_data(b / "cases" / name));
        CHECK(io::read_case_info((a / "cases" / name).string()).status ==
              io::read_case_info((b / "cases" / name).string()).status);
    }
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

} // namespace

// --- 1. the output directory's lock -------------------------------------------------------

TEST_CASE("a run on a directory locked by another run exits 4 at once and writes nothing",
          "[robustness][lock]") {
    const fs::path dir = scratch("lock");
    const fs::path study = write(dir / "s.yaml", study_text("[5.0, 6.0]"));
    const fs::path out = dir / "out";
    fs::create_directories(out);
    // Another run: this process holds the lock file exclusively.
    const int fd = ::open((out / ".wakesweep.lock").c_str(), O_RDWR | O_CREAT, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
    const auto t0 = std::chrono::steady_clock::now();
    const Result busy = run({"run", study.string(), "-o", out.string(), "-j", "1"});
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(busy.output);
    CHECK(busy.code == 4);
    CHECK(contains(busy.output, "is in use by another `wakesweep run`"));
    CHECK(seconds < 5.0);
    CHECK_FALSE(fs::exists(out / "cases"));
    CHECK_FALSE(fs::exists(out / "study.resolved.yaml"));
    // A shard takes it shared: refused beside an unsharded run too.
    CHECK(run({"run", study.string(), "-o", out.string(), "--shard", "1/2"}).code == 4);
    ::flock(fd, LOCK_UN);
    // Held shared (as by a running shard): another shard runs, an unsharded run does not.
    REQUIRE(::flock(fd, LOCK_SH | LOCK_NB) == 0);
    const Result beside = run({"run", study.string(), "-o", out.string(), "-j", "1"});
    CHECK(beside.code == 4);
    CHECK(contains(beside.output, "is in use by `wakesweep run --shard` runs"));
    const Result shard = run({"run", study.string(), "-o", out.string(), "--shard", "2/2"});
    INFO(shard.output);
    CHECK(shard.code == 0);
    ::close(fd);
    const Result free = run({"run", study.string(), "-o", out.string(), "-j", "1"});
    INFO(free.output);
    CHECK(free.code == 0);
    CHECK(case_files(out).size() == 2);
}

TEST_CASE("two runs started at once on one directory: one runs, the other exits 4",
          "[robustness][lock]") {
    const fs::path dir = scratch("race");
    const fs::path study = write(dir / "s.yaml", study_text("{linspace: [1.0, 30.0, 12]}",
                                                            0.1)); // the study, smaller
    const fs::path out = dir / "out";
    for (int attempt = 0; attempt < 3; ++attempt) {
        fs::remove_all(out);
        Result a, b;
        std::thread first([&] { a = run({"run", study.string(), "-o", out.string(), "-j", "1"}); });
        std::thread second([&] {
            b = run({"run", study.string(), "-o", out.string(), "-j", "1"});
        });
        first.join();
        second.join();
        INFO(a.output << "\n----\n" << b.output);
        CHECK(((a.code == 0 && b.code == 4) || (a.code == 4 && b.code == 0) ||
               (a.code == 0 && b.code == 0))); // both 0: the second started after the first
        REQUIRE(case_files(out).size() == 12);
        for (const std::string& name : case_files(out)) {
            const io::CaseFileInfo info = io::read_case_info((out / "cases" / name).string());
            CHECK(info.ok);
            CHECK(info.status == "completed");
            CHECK(io::hdf5::read_everything((out / "cases" / name).string()).empty());
        }
    }
}

// --- 2. write errors ------------------------------------------------------------------------

TEST_CASE("a file-size limit (EFBIG) fails the cases it hits: exit 1, one-line message, no "
          "crash, no .part, the resume equals a clean run",
          "[robustness][disk]") {
    const fs::path dir = scratch("efbig");
    // Cases of 20 and of 200 steps: the short ones fit under the limit, the long ones not.
    const std::string text = "study: {name: robust}\n"
                             "base:\n"
                             "  section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, "
                             "f_alpha_hz: 5.0}\n"
                             "  motion: {type: aeroelastic, initial: {alpha_deg: 5.0}}\n"
                             "  solver: {dt: 5.0e-3}\n"
                             "sweep:\n  grid:\n    solver.t_end: [0.1, 1.0]\n"
                             "    flow.u_inf: [5.0, 6.0]\n";
    const fs::path study = write(dir / "s.yaml", text);
    const fs::path clean = dir / "clean";
    REQUIRE(run({"run", study.string(), "-o", clean.string(), "-j", "1"}).code == 0);
    std::uintmax_t small = 0, large = 0;
    for (const std::string& name : case_files(clean)) {
        const auto size = fs::file_size(clean / "cases" / name);
        small = small == 0 ? size : std::min(small, size);
        large = std::max(large, size);
    }
    const std::uintmax_t index = fs::file_size(clean / "study.h5");
    REQUIRE(large > small + 8192);
    const long limit = static_cast<long>(std::max(small, index) + 4096);
    REQUIRE(static_cast<std::uintmax_t>(limit) < large);

    const fs::path out = dir / "out";
    const Result full = run({"run", study.string(), "-o", out.string(), "-j", "2"}, {}, limit);
    INFO(full.output);
    CHECK(full.code == 1);
    CHECK(contains(full.output, "2 could not be written (a full disk?)"));
    CHECK(parts(out).empty());
    CHECK(case_files(out).size() == 2); // the short cases
    const std::string csv = test::read_text(out / "summary.csv");
    CHECK(contains(csv, "cannot write the case file: cannot write "));
    CHECK(contains(csv, "File too large (errno 27, EFBIG)"));
    CHECK(contains(csv, ".h5.part'"));
    // the stored message is one line: every row of the table is one line
    std::size_t lines = 0;
    for (const char c : csv) lines += c == '\n' ? 1 : 0;
    CHECK(lines == 5);

    // Space again: a plain resume runs the failed cases (they left no file).
    const Result resume = run({"run", study.string(), "-o", out.string(), "-j", "2"});
    INFO(resume.output);
    CHECK(resume.code == 0);
    CHECK(contains(resume.output, "2 ran, 2 skipped"));
    require_same_cases(out, clean);
    CHECK(test::read_text(out / "summary.csv").size() > 0);
}

TEST_CASE("`wakesweep case` on a full file system exits 1 with one line, no crash, no .part",
          "[robustness][disk]") {
    const fs::path dir = scratch("case_efbig");
    const fs::path input = write(dir / "c.yaml", "section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, "
                                                 "f_z_hz: 2.5, f_alpha_hz: 5.0}\n"
                                                 "motion: {type: aeroelastic, initial: "
                                                 "{alpha_deg: 5.0}}\nsolver: {dt: 5.0e-3, t_end: "
                                                 "1.0}\n");
    const Result r = run({"case", input.string(), "-o", (dir / "c.h5").string()}, {}, 30000);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(contains(r.output, "(errno 27, EFBIG)"));
    CHECK_FALSE(fs::exists(dir / "c.h5"));
    CHECK(parts(dir).empty());
}

TEST_CASE("on a file system already full a long case fails before it runs, not at its first "
          "chunk",
          "[robustness][disk]") {
    const fs::path dir = scratch("full_at_start");
    // 4000 free-wake steps: about two minutes of simulation before the first history chunk
    // (4096 rows) would be written; the skeleton written at creation fails at once instead.
    const fs::path input = write(dir / "c.yaml", "section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, "
                                                 "f_z_hz: 2.5, f_alpha_hz: 5.0}\n"
                                                 "motion: {type: aeroelastic, initial: "
                                                 "{alpha_deg: 1.0}}\nsolver: {dt: 5.0e-3, t_end: "
                                                 "20.0}\n");
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = run({"case", input.string(), "-o", (dir / "c.h5").string()}, {}, 1000);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK(contains(r.output, "(errno 27, EFBIG)"));
    CHECK(seconds < 10.0);
    CHECK(parts(dir).empty());
}

TEST_CASE("a full tmpfs (ENOSPC): cases fail with the errno, the resume after space is freed "
          "equals a clean run",
          "[robustness][disk][tmpfs]") {
    const fs::path dir = scratch("tmpfs");
    const fs::path mnt = dir / "mnt";
    fs::create_directories(mnt);
    if (::geteuid() != 0 || ::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=256k") != 0) {
        WARN("cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN): ENOSPC variant skipped; "
             "the EFBIG test covers the same path");
        return;
    }
    struct Unmount {
        fs::path at;
        ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
    } unmount{mnt};
    const fs::path study =
        write(dir / "s.yaml", study_text("[5.0, 6.0, 7.0, 8.0, 9.0, 10.0]", 1.0));
    const fs::path clean = dir / "clean";
    REQUIRE(run({"run", study.string(), "-o", clean.string(), "-j", "1"}).code == 0);
    const fs::path out = mnt / "out";
    const Result full = run({"run", study.string(), "-o", out.string(), "-j", "1"});
    INFO(full.output);
    CHECK(full.code == 1);
    CHECK(contains(full.output + test::read_text(out / "summary.csv"), "(errno 28, ENOSPC)"));
    CHECK(parts(out).empty());
    REQUIRE(::mount("tmpfs", mnt.c_str(), "tmpfs", MS_REMOUNT, "size=16m") == 0);
    const Result resume = run({"run", study.string(), "-o", out.string(), "-j", "1"});
    INFO(resume.output);
    CHECK(resume.code == 0);
    require_same_cases(out, clean);
}

// --- 3. inputs never overwritten --------------------------------------------------------------

TEST_CASE("the input study is never overwritten, -o \"\" and another study's directory are "
          "refused",
          "[robustness][inputs]") {
    const fs::path dir = scratch("inputs");
    const std::string text = "# my comments\n" + study_text("[5.0, 6.0]");
    const fs::path study = write(dir / "study.yaml", text);
    const Result here = run({"run", "study.yaml", "-o", ".", "-j", "1"}, dir);
    INFO(here.output);
    CHECK(here.code == 0);
    CHECK(test::read_text(study) == text); // comments kept: nothing wrote over it
    CHECK(fs::exists(dir / "study.resolved.yaml"));
    CHECK(run({"run", "study.yaml", "-o", ".", "-j", "1"}, dir).code == 0); // resume

    const Result not_dir = run({"run", study.string(), "-o", study.string()});
    CHECK(not_dir.code == 1);
    CHECK(contains(not_dir.output, "(errno 20, ENOTDIR)"));
    CHECK(test::read_text(study) == text);

    const Result empty = run({"run", study.string(), "-o", ""});
    CHECK(empty.code == 2);
    CHECK(contains(empty.output, "must not be empty"));

    const fs::path other = write(dir / "other.yaml", study_text("[7.0, 8.0]"));
    const std::string resolved = test::read_text(dir / "study.resolved.yaml");
    const Result refused = run({"run", other.string(), "-o", dir.string(), "-j", "1"});
    INFO(refused.output);
    CHECK(refused.code == 2);
    CHECK(contains(refused.output, "holds another study"));
    CHECK(test::read_text(dir / "study.resolved.yaml") == resolved);
    const Result forced = run({"run", other.string(), "-o", dir.string(), "-j", "1", "--force"});
    CHECK(forced.code == 0);
    CHECK(test::read_text(dir / "study.resolved.yaml") != resolved);
}

TEST_CASE("another study is told from the same study written by another path or version",
          "[robustness][inputs]") {
    const fs::path dir = scratch("identity");
    const auto resolved = [](const char* version, const char* file, const char* dt,
                             const char* speeds) {
        return std::string("# Resolved study, written by wakesweep ") + version + " from " + file +
               ": 2 cases.\nstudy:\n  name: s\n  seed: 0\nbase:\n  solver:\n    dt: " + dt +
               "\nsweep:\n  grid:\n    flow.u_inf: " + speeds + "\n";
    };
    CHECK_FALSE(io::other_study_in(dir.string(), resolved("1.0", "a.yaml", "0.01", "[1, 2]")));
    write(dir / "study.resolved.yaml", resolved("1.0", "a.yaml", "0.01", "[1, 2]"));
    CHECK_FALSE(io::other_study_in(dir.string(), resolved("1.0", "../x/a.yaml", "0.01", "[1, 2]")));
    CHECK(io::other_study_in(dir.string(), resolved("1.0", "a.yaml", "0.02", "[1, 2]")));
    CHECK(io::other_study_in(dir.string(), resolved("1.0", "a.yaml", "0.01", "[1, 3]")));
    // another version: its base may list other keys; the sweep still decides
    CHECK_FALSE(io::other_study_in(dir.string(), resolved("1.1", "a.yaml", "0.02", "[1, 2]")));
    CHECK(io::other_study_in(dir.string(), resolved("1.1", "a.yaml", "0.01", "[1, 3]")));
}

// --- 4. located input errors ------------------------------------------------------------------

TEST_CASE("a study without base runs on the defaults, null sweep elements are located",
          "[robustness][inputs]") {
    const fs::path dir = scratch("located");
    const fs::path no_base =
        write(dir / "nobase.yaml", "sweep:\n  grid:\n    flow.u_inf: [5.0, 6.0]\n"
                                   "    solver.t_end: [0.02]\n");
    const Result plan = run({"plan", no_base.string()});
    INFO(plan.output);
    CHECK(plan.code == 0);
    CHECK(contains(plan.output, "2 cases"));
    CHECK(run({"run", no_base.string(), "-o", (dir / "out").string(), "-j", "1"}).code == 0);

    for (const char* element : {"null", "~", ""}) {
        const fs::path bad =
            write(dir / "null.yaml", std::string("base: {solver: {dt: 1.0e-3}}\n"
                                                 "sweep:\n  grid:\n    solver.dt:\n"
                                                 "      - 1.0e-2\n      - ") +
                                         element + "\n");
        const Result r = run({"plan", bad.string()});
        INFO(element << ": " << r.output);
        CHECK(r.code == 2);
        // yaml-cpp places an empty element at the next token (here 7:1, the end of the file)
        CHECK(contains(r.output, *element == '\0' ? "null.yaml:7:1:" : "null.yaml:6:9:"));
        CHECK(contains(r.output, "value 1 of 'solver.dt' is empty"));
    }
    const fs::path flow =
        write(dir / "flow.yaml", "sweep:\n  grid:\n    solver.dt: [null, 1.0e-2]\n");
    const Result r = run({"plan", flow.string()});
    CHECK(r.code == 2);
    CHECK(contains(r.output, "flow.yaml:3:17: error: value 0 of 'solver.dt' is empty"));
}

// --- 5. resource limits ------------------------------------------------------------------------

TEST_CASE("absurd step counts, memory and case counts are refused before anything runs",
          "[robustness][limits]") {
    const fs::path dir = scratch("limits");
    const fs::path tiny_dt =
        write(dir / "tiny.yaml", "base:\n  solver: {dt: 1.0e-12, t_end: 1.0e9}\n"
                                 "sweep:\n  grid: {flow.u_inf: [5.0]}\n");
    const Result a = run({"plan", tiny_dt.string()});
    INFO(a.output);
    CHECK(a.code == 2);
    CHECK(contains(a.output, "tiny.yaml:2:"));
    CHECK(contains(a.output, "over limits.max_steps"));
    CHECK_FALSE(contains(a.output, "-9223372036854775808"));
    const Result b = run({"run", tiny_dt.string(), "-o", (dir / "out").string()});
    CHECK(b.code == 2);
    CHECK_FALSE(fs::exists(dir / "out"));

    // 5e8 steps swept in: located at the swept value.
    const fs::path long_end =
        write(dir / "long.yaml", "base:\n  solver: {dt: 2.0e-3}\n"
                                 "sweep:\n  grid: {solver.t_end: [1.0, 1.0e6]}\n");
    const Result c = run({"plan", long_end.string()});
    INFO(c.output);
    CHECK(c.code == 2);
    CHECK(contains(c.output, "long.yaml:4:30: error: solver.t_end / solver.dt"));
    // The memory bound alone, and the override.
    const fs::path memory =
        write(dir / "memory.yaml", "limits: {max_case_memory_mb: 20}\n"
                                   "base:\n  solver: {dt: 1.0e-3, t_end: 20.0}\n"
                                   "sweep:\n  grid: {flow.u_inf: [5.0]}\n");
    const Result d = run({"plan", memory.string()});
    INFO(d.output);
    CHECK(d.code == 2);
    CHECK(contains(d.output, "over limits.max_case_memory_mb = 20"));
    CHECK(run({"plan", memory.string(), "--ignore-limits", "-q"}).code == 0);

    // 10^7 cases: refused at once by the case limit (the product, before any expansion).
    const fs::path huge =
        write(dir / "huge.yaml", "sweep:\n  grid:\n"
                                 "    flow.u_inf: {linspace: [1.0, 30.0, 1000]}\n"
                                 "    section.mu: {linspace: [0.01, 0.1, 1000]}\n"
                                 "    section.sigma: {linspace: [0.0, 0.2, 10]}\n");
    const auto t0 = std::chrono::steady_clock::now();
    const Result e = run({"plan", huge.string()});
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(e.output);
    CHECK(e.code == 2);
    CHECK(contains(e.output, "huge.yaml:1:1: error: the sweep makes 10000000 cases"));
    // Not a speed test: expanding the 10^7 cases took about 15 min before the product check.
    CHECK(seconds < 60.0);
    const fs::path few =
        write(dir / "few.yaml", "limits: {max_cases: 3}\n"
                                "sweep:\n  grid: {flow.u_inf: [1.0, 2.0, 3.0, 4.0]}\n");
    CHECK(run({"plan", few.string()}).code == 2);

    // `wakesweep case` applies the default limits too, located at the case file's t_end.
    const fs::path one = write(dir / "one.yaml", "flow: {u_inf: 10.0}\n"
                                                 "solver: {dt: 2.0e-3, t_end: 1.0e6}\n");
    const Result f = run({"case", one.string(), "-o", (dir / "one.h5").string()});
    INFO(f.output);
    CHECK(f.code == 2);
    CHECK(contains(f.output, "one.yaml:2:29: error: solver.t_end / solver.dt"));
    CHECK_FALSE(fs::exists(dir / "one.h5"));
}

// --- 6. checksums and verify ---------------------------------------------------------------------

namespace {

// File offset of the first chunk of dataset `name` (H5Dget_chunk_info, HDF5 >= 1.10.5).
haddr_t first_chunk_offset(const fs::path& file, const char* name, hsize_t& size) {
    const io::hdf5::File f = io::hdf5::File::open_read_only(file.string());
    const io::hdf5::DataSet d = f.open_dataset(name);
    hsize_t offset[1] = {0};
    unsigned mask = 0;
    haddr_t address = HADDR_UNDEF;
    const hid_t space = H5Dget_space(d.id());
    const herr_t found = H5Dget_chunk_info(d.id(), space, 0, offset, &mask, &address, &size);
    H5Sclose(space);
    REQUIRE(found >= 0);
    return address;
}

bool has_fletcher32(const io::hdf5::DataSet& d) {
    const hid_t dcpl = H5Dget_create_plist(d.id());
    unsigned flags = 0;
    size_t n = 0;
    char name[64];
    const bool found = H5Pget_filter_by_id2(dcpl, H5Z_FILTER_FLETCHER32, &flags, &n, nullptr,
                                            sizeof name, name, nullptr) >= 0;
    H5Pclose(dcpl);
    return found;
}

} // namespace

TEST_CASE("every chunked dataset carries Fletcher-32, verify finds a flipped byte, run --verify "
          "runs that case again",
          "[robustness][checksum]") {
    io::hdf5::silence_errors();
    const fs::path dir = scratch("checksum");
    const fs::path study = write(dir / "s.yaml", study_text("[5.0, 6.0]"));
    const fs::path out = dir / "out";
    REQUIRE(run({"run", study.string(), "-o", out.string(), "-j", "1"}).code == 0);
    const std::string name = *case_files(out).begin();
    const fs::path file = out / "cases" / name;
    {
        const io::hdf5::File f = io::hdf5::File::open_read_only(file.string());
        for (const char* d : {"time", "Hz", "alpha", "n_vortices"})
            CHECK(has_fletcher32(f.open_dataset(d)));
        const io::hdf5::Group wake = f.open_group("wake");
        for (const char* d : {"x", "z", "gamma", "time", "count"})
            CHECK(has_fletcher32(wake.open_dataset(d)));
        const io::hdf5::File index = io::hdf5::File::open_read_only((out / "study.h5").string());
        for (const char* d : {"index", "flow.u_inf", "wall_time", "steps", "Hz_steady"})
            CHECK(has_fletcher32(index.open_dataset(d)));
        // variable-length strings take no filter in HDF5 1.10 (documented)
        CHECK_FALSE(has_fletcher32(index.open_dataset("status")));
    }
    const Result good = run({"verify", out.string()});
    INFO(good.output);
    CHECK(good.code == 0);
    const auto before = case_data(file);

    hsize_t size = 0;
    const haddr_t at = first_chunk_offset(file, "Hz", size);
    REQUIRE(size > 16);
    {
        std::fstream bytes(file, std::ios::in | std::ios::out | std::ios::binary);
        bytes.seekg(static_cast<std::streamoff>(at + 8));
        const char c = static_cast<char>(bytes.get());
        bytes.seekp(static_cast<std::streamoff>(at + 8));
        bytes.put(static_cast<char>(c ^ 0x10));
    }
    CHECK_FALSE(io::hdf5::read_everything(file.string()).empty());
    const Result bad = run({"verify", out.string()});
    INFO(bad.output);
    CHECK(bad.code == 1);
    CHECK(contains(bad.output, "CORRUPT  " + file.string()));
    CHECK(contains(bad.output, "Fletcher32"));
    CHECK(contains(bad.output, "1 corrupt"));

    // A plain resume trusts the attributes; --verify reads the data and runs the case again.
    CHECK(contains(run({"run", study.string(), "-o", out.string()}).output, "0 ran, 2 skipped"));
    const Result again = run({"run", study.string(), "-o", out.string(), "--verify"});
    INFO(again.output);
    CHECK(again.code == 0);
    CHECK(contains(again.output, "1 ran, 1 skipped"));
    CHECK(run({"verify", out.string()}).code == 0);
    CHECK(case_data(file) == before);
    CHECK(run({"verify", (dir / "nowhere").string()}).code == 2);
}

// --- 7. UTF-8
// -------------------------------------------------------------------------------------

TEST_CASE("attributes are UTF-8: a Latin-1 study file and a NUL in a name are refused with "
          "their position",
          "[robustness][utf8]") {
    const fs::path dir = scratch("utf8");
    const fs::path latin1 = write(dir / "latin1.yaml", "study: {name: caf\xe9}\n"
                                                       "sweep:\n  grid: {flow.u_inf: [5.0]}\n");
    const Result a = run({"plan", latin1.string()});
    INFO(a.output);
    CHECK(a.code == 2);
    CHECK(contains(a.output, "latin1.yaml:1:18: error: a non-UTF-8 byte 0xE9"));
    const fs::path nul = write(dir / "nul.yaml", "study: {name: \"a\\0b\"}\n"
                                                 "sweep:\n  grid: {flow.u_inf: [5.0]}\n");
    const Result b = run({"plan", nul.string()});
    INFO(b.output);
    CHECK(b.code == 2);
    CHECK(contains(b.output, "nul.yaml:1:15: error: study.name holds a NUL character"));
    const fs::path utf8 = write(dir / "utf8.yaml", "study: {name: \"caf\xc3\xa9\", description: "
                                                   "\"\xce\xb1 sweep\"}\n"
                                                   "base: {solver: {t_end: 0.02}}\n"
                                                   "sweep:\n  grid: {flow.u_inf: [5.0]}\n");
    CHECK(run({"run", utf8.string(), "-o", (dir / "out").string()}).code == 0);

    // The writer's own guard (hdf5::check_text), whatever the caller.
    const fs::path h5 = dir / "t.h5";
    io::hdf5::File f = io::hdf5::File::create(h5.string());
    CHECK_THROWS_WITH(f.set_attribute("x", std::string("caf\xe9")),
                      Catch::Contains("is not valid UTF-8 at byte 4 (0xE9)"));
    CHECK_THROWS_WITH(f.set_attribute(std::string("a\0b", 3), "v"),
                      Catch::Contains("holds a NUL character at byte 2"));
    CHECK_NOTHROW(f.set_attribute("y", std::string("caf\xc3\xa9")));
    f.close();
}
