// `wakesweep plan` and `wakesweep run` end to end, as child processes of the test: outputs
// (study.yaml, cases/<id>.h5, study.h5, summary.csv), exit codes 0/1/2/3, resume (nothing
// re-run, files untouched), --force, untrusted files (corrupt, another case's) re-run, a case
// that cannot be written isolated, a diverging case kept, SIGTERM and SIGKILL of a running
// study followed by a resume (every case exactly once, no corrupt file trusted), and the
// index rebuilt from the case files. Cases are short (20-250 steps) to keep this fast.

#include "support/cli_runner.hpp"
#include "support/csv.hpp"
#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/hdf5.hpp"

#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <chrono>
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
    return test::scratch_dir("study_cli", name);
}

// The paper's section (sigma 0.1, mu 0.05, 12.5/2.5/5 Hz) released at 5 deg. u = 40 m/s is
// beyond its divergence speed (24.8 m/s, docs/model.md) and trips the 8 deg divergence bound.
std::string study_text(double t_end, double dt, const std::string& speeds) {
    std::ostringstream s;
    s << "study: {name: e2e, seed: 1}\n"
         "base:\n"
         "  section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}\n"
         "  flow: {u_inf: 10.0}\n"
         "  motion:\n    type: aeroelastic\n    initial: {alpha_deg: 5.0}\n"
         "  solver:\n    dt: "
      << dt << "\n    t_end: " << t_end
      << "\n    divergence: {max_alpha_deg: 8.0}\n"
         "  output: {wake_every: 0}\n"
         "sweep:\n  grid:\n    flow.u_inf: "
      << speeds << "\n    section.mu: [0.05, 0.1]\n";
    return s.str();
}

fs::path write_study(const fs::path& dir, const std::string& text) {
    const fs::path p = dir / "study.yaml";
    std::ofstream(p) << text;
    return p;
}

using Result = test::CliResult;

Result run_cli(const std::string& arguments) {
    return test::run_cli("study_cli", arguments);
}

using test::column;
using test::read_csv;

std::map<std::string, std::string> statuses(const fs::path& out) {
    const auto csv = read_csv(out / "summary.csv");
    std::map<std::string, std::string> by_id;
    const std::size_t id = column(csv, "id");
    const std::size_t status = column(csv, "status");
    for (std::size_t r = 1; r < csv.size(); ++r) by_id[csv[r][id]] = csv[r][status];
    return by_id;
}

bool final_status(const std::string& s) {
    return s == "completed" || s == "diverged" || s == "failed";
}

} // namespace

TEST_CASE("plan prints the cases and writes nothing, a bad study exits 2", "[cli][study]") {
    const fs::path dir = scratch("plan");
    const fs::path study = write_study(dir, study_text(0.05, 5e-3, "[5.0, 10.0, 40.0]"));
    const Result plan = run_cli("plan '" + study.string() + "'");
    CHECK(plan.code == 0);
    CHECK(plan.output.find("6 cases") != std::string::npos);
    CHECK(plan.output.find("grid flow.u_inf: 3 values") != std::string::npos);
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);

    std::ofstream(dir / "bad.yaml") << "base: {}\nsweep:\n  grid: {flow.u_inf: [5.0, -1.0]}\n";
    const Result bad_plan = run_cli("plan '" + (dir / "bad.yaml").string() + "'");
    CHECK(bad_plan.code == 2);
    CHECK(bad_plan.output.find("bad.yaml:3:28: error: flow.u_inf must be >= 0") !=
          std::string::npos);
    const Result bad_run =
        run_cli("run '" + (dir / "bad.yaml").string() + "' -o '" + (dir / "out").string() + "'");
    CHECK(bad_run.code == 2);
    CHECK_FALSE(fs::exists(dir / "out")); // validated before anything is written
}

// Issue 10: a NaN in the base for a key that the sweep overrides was read by no case, so the
// study planned and ran with exit 0. Now it stops at the NaN (file:line:col) before any case runs.
TEST_CASE("a NaN in the base that the sweep overrides stops plan and run at the NaN",
          "[cli][study]") {
    const fs::path dir = scratch("base_nan");
    const fs::path study = dir / "nan.yaml";
    std::ofstream(study) << "base:\n"
                            "  flow: {u_inf: .nan}\n"
                            "  solver: {dt: 5.0e-3, t_end: 0.02}\n"
                            "sweep:\n"
                            "  grid: {flow.u_inf: [6.0, 8.0]}\n";
    const std::string located = "nan.yaml:2:17: error: flow.u_inf must be finite, got '.nan'";
    const Result plan = run_cli("plan '" + study.string() + "'");
    INFO(plan.output);
    CHECK(plan.code == 2);
    CHECK(plan.output.find(located) != std::string::npos);
    const Result run = run_cli("run '" + study.string() + "' -o '" + (dir / "out").string() + "'");
    INFO(run.output);
    CHECK(run.code == 2);
    CHECK(run.output.find(located) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out")); // no case ran, nothing was written
}

TEST_CASE("run writes the outputs, a second run resumes without re-running anything",
          "[cli][study]") {
    const fs::path dir = scratch("resume");
    const fs::path study = write_study(dir, study_text(0.1, 5e-3, "[5.0, 10.0, 40.0]"));
    const fs::path out = dir / "out";
    const std::string args = "run '" + study.string() + "' -o '" + out.string() + "' -j 2";
    const Result first = run_cli(args);
    INFO(first.output);
    REQUIRE(first.code == 0);
    CHECK(fs::exists(out / "study.resolved.yaml"));
    CHECK(fs::exists(out / "study.h5"));
    CHECK(case_files(out).size() == 6);
    const auto s = statuses(out);
    REQUIRE(s.size() == 6);
    std::size_t diverged = 0;
    for (const auto& [id, status] : s) {
        CHECK(case_files(out).count(id + ".h5") == 1);
        CHECK((status == "completed" || status == "diverged"));
        diverged += status == "diverged" ? 1 : 0;
    }
    CHECK(diverged == 2); // u = 40 m/s, both mass ratios: a physical outcome, exit code 0

    // The case file carries the study attributes, metrics included.
    const std::string first_file = *case_files(out).begin();
    const io::CaseFileInfo info = io::read_case_info((out / "cases" / first_file).string());
    REQUIRE(info.ok);
    CHECK(info.strings.at("case_id") + ".h5" == first_file);
    CHECK(info.strings.at("study") == "e2e");
    CHECK(info.numbers.count("metrics.Hz_steady") == 1);
    CHECK(info.numbers.count("wall_time") == 1);

    const auto before = test::case_inodes(out);
    const std::string csv_before = test::read_text(out / "summary.csv");
    const Result second = run_cli(args);
    INFO(second.output);
    CHECK(second.code == 0);
    CHECK(second.output.find("0 ran, 6 skipped") != std::string::npos);
    CHECK(test::case_inodes(out) == before);                   // no file rewritten
    CHECK(test::read_text(out / "summary.csv") == csv_before); // same index

    // The index is rebuilt from the case files when missing.
    fs::remove(out / "study.h5");
    fs::remove(out / "summary.csv");
    CHECK(run_cli(args).code == 0);
    CHECK(test::read_text(out / "summary.csv") == csv_before);
    {
        const io::hdf5::File index = io::hdf5::File::open_read_only((out / "study.h5").string());
        const std::vector<double> u = index.open_dataset("flow.u_inf").read<double>();
        CHECK(u == std::vector<double>{5.0, 5.0, 10.0, 10.0, 40.0, 40.0});
        CHECK(index.open_dataset("index").read<std::int64_t>() ==
              std::vector<std::int64_t>{0, 1, 2, 3, 4, 5});
        CHECK(index.open_dataset("Hz_steady").size() == 6);
        CHECK(index.int64_attribute("cases") == 6);
    }

    // --force runs every case again.
    CHECK(run_cli(args + " --force").code == 0);
    for (const auto& [name, inode] : test::case_inodes(out)) CHECK(before.at(name) != inode);
}

TEST_CASE("a corrupt or foreign case file is not trusted and its case runs again", "[cli][study]") {
    const fs::path dir = scratch("untrusted");
    const fs::path study = write_study(dir, study_text(0.05, 5e-3, "[5.0, 10.0]"));
    const fs::path out = dir / "out";
    const std::string args = "run '" + study.string() + "' -o '" + out.string() + "' -j 2";
    REQUIRE(run_cli(args).code == 0);
    const std::set<std::string> files = case_files(out);
    const std::vector<std::string> names(files.begin(), files.end());
    REQUIRE(names.size() == 4);
    // names[0]: truncated garbage; names[1]: a copy of another case's (valid) file.
    std::ofstream(out / "cases" / names[0], std::ios::trunc) << "not an HDF5 file";
    fs::copy_file(out / "cases" / names[2], out / "cases" / names[1],
                  fs::copy_options::overwrite_existing);
    const auto before = test::case_inodes(out);
    const Result again = run_cli(args);
    INFO(again.output);
    CHECK(again.code == 0);
    CHECK(again.output.find("2 ran, 2 skipped") != std::string::npos);
    const auto after = test::case_inodes(out);
    CHECK(after.at(names[0]) != before.at(names[0]));
    CHECK(after.at(names[1]) != before.at(names[1]));
    CHECK(after.at(names[2]) == before.at(names[2]));
    CHECK(after.at(names[3]) == before.at(names[3]));
    CHECK(io::read_case_info((out / "cases" / names[1]).string()).strings.at("case_hash") + ".h5" ==
          names[1]);
}

TEST_CASE("a case whose file cannot be written fails alone, exit 1, then 0 once fixed",
          "[cli][study]") {
    const fs::path dir = scratch("isolated");
    const fs::path study = write_study(dir, study_text(0.05, 5e-3, "[5.0, 10.0]"));
    const fs::path out = dir / "out";
    const std::string args = "run '" + study.string() + "' -o '" + out.string() + "' -j 2";
    // Learn the ids, then block one case's .part path with a directory.
    REQUIRE(run_cli(args).code == 0);
    const std::set<std::string> files = case_files(out);
    const std::vector<std::string> names(files.begin(), files.end());
    const std::string victim = names[1].substr(0, names[1].size() - 3);
    fs::remove_all(out);
    fs::create_directories(out / "cases" / (victim + ".h5.part") / "blocker");
    const Result blocked = run_cli(args);
    INFO(blocked.output);
    CHECK(blocked.code == 1);
    const auto s = statuses(out);
    CHECK(s.at(victim) == "failed");
    for (const auto& [id, status] : s)
        if (id != victim) CHECK(status == "completed");
    const auto csv = read_csv(out / "summary.csv");
    bool message_found = false;
    for (std::size_t r = 1; r < csv.size(); ++r)
        if (csv[r][column(csv, "id")] == victim)
            message_found = csv[r][column(csv, "message")].find("cannot write the case file") !=
                            std::string::npos;
    CHECK(message_found);
    CHECK(case_files(out).size() == 3);
    fs::remove_all(out / "cases" / (victim + ".h5.part"));
    const Result fixed = run_cli(args);
    CHECK(fixed.code == 0);
    CHECK(fixed.output.find("1 ran, 3 skipped") != std::string::npos);
}

namespace {

// Starts a study of 12 cases of 250 steps on 2 threads, waits until `wanted` cases are
// final, sends `signal`, and returns the exit code. Case files present then are recorded.
int interrupt_study(const fs::path& dir, int signal, std::size_t wanted,
                    std::map<std::string, ino_t>& final_at_signal) {
    const fs::path study =
        write_study(dir, study_text(1.0, 4e-3, "[6.0, 8.0, 10.0, 12.0, 14.0, 16.0]"));
    const fs::path out = dir / "out";
    const pid_t pid = test::spawn_cli({"run", study.string(), "-o", out.string(), "-j", "2"},
                                      dir / ("run-" + std::to_string(signal) + ".log"));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (case_files(out).size() < wanted && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ::kill(pid, signal);
    const int code = test::wait_exit(pid);
    final_at_signal = test::case_inodes(out);
    return code;
}

} // namespace

TEST_CASE("SIGTERM stops a running study resumably (exit 3), the resume runs the rest once",
          "[cli][study][signal]") {
    const fs::path dir = scratch("sigterm");
    const fs::path out = dir / "out";
    std::map<std::string, ino_t> at_signal;
    const int code = interrupt_study(dir, SIGTERM, 3, at_signal);
    INFO(test::read_text(dir / "run-15.log"));
    REQUIRE(code == 3);
    REQUIRE(fs::exists(out / "summary.csv")); // the index is written on the way out
    const auto s = statuses(out);
    REQUIRE(s.size() == 12);
    std::set<std::string> done_first;
    std::size_t not_final = 0;
    for (const auto& [id, status] : s) {
        if (final_status(status)) {
            done_first.insert(id + ".h5");
            CHECK(at_signal.count(id + ".h5") == 1);
        } else {
            CHECK((status == "interrupted" || status == "pending"));
            ++not_final;
        }
    }
    CHECK(done_first.size() >= 3);
    CHECK(not_final >= 1);
    // Interrupted cases left a file with status interrupted (not final: they run again).
    for (const auto& [id, status] : s)
        if (status == "interrupted") {
            const io::CaseFileInfo info =
                io::read_case_info((out / "cases" / (id + ".h5")).string());
            CHECK(info.ok);
            CHECK(info.status == "interrupted");
        }

    const std::string args =
        "run '" + (dir / "study.yaml").string() + "' -o '" + out.string() + "' -j 2";
    const Result resume = run_cli(args);
    INFO(resume.output);
    CHECK(resume.code == 0);
    CHECK(resume.output.find(std::to_string(not_final) + " ran, " +
                             std::to_string(done_first.size()) + " skipped") != std::string::npos);
    const auto after = test::case_inodes(out);
    CHECK(after.size() == 12);
    for (const std::string& name : done_first) CHECK(after.at(name) == at_signal.at(name));
    for (const auto& [id, status] : statuses(out)) CHECK(final_status(status));
}

TEST_CASE("after SIGKILL no case file is trusted wrongly, the resume completes the study once",
          "[cli][study][signal]") {
    const fs::path dir = scratch("sigkill");
    const fs::path out = dir / "out";
    std::map<std::string, ino_t> at_signal;
    const int code = interrupt_study(dir, SIGKILL, 4, at_signal);
    CHECK(code == 128 + SIGKILL);
    // Every final file a resume could trust is complete (the rename happens after the close).
    std::set<std::string> trusted;
    for (const auto& [name, inode] : at_signal) {
        const io::CaseFileInfo info = io::read_case_info((out / "cases" / name).string());
        CHECK(info.ok);
        if (info.ok && final_status(info.status)) trusted.insert(name);
    }
    CHECK(trusted.size() >= 4);
    const std::string args =
        "run '" + (dir / "study.yaml").string() + "' -o '" + out.string() + "' -j 2";
    const Result resume = run_cli(args);
    INFO(resume.output);
    CHECK(resume.code == 0);
    CHECK(resume.output.find(std::to_string(12 - trusted.size()) + " ran, " +
                             std::to_string(trusted.size()) + " skipped") != std::string::npos);
    const auto after = test::case_inodes(out);
    CHECK(after.size() == 12);
    for (const std::string& name : trusted) CHECK(after.at(name) == at_signal.at(name));
    const auto s = statuses(out);
    CHECK(s.size() == 12);
    for (const auto& [id, status] : s) CHECK(final_status(status));
}

TEST_CASE("the study index opens as netCDF-4 in xarray (netCDF4 and h5netcdf engines)",
          "[cli][study][python]") {
    if (std::system("/usr/bin/python3 -c 'import xarray, netCDF4' > /dev/null 2>&1") != 0) {
        WARN("/usr/bin/python3 with xarray and netCDF4 not available: index check skipped");
        return;
    }
    const fs::path dir = scratch("xarray");
    const fs::path study = write_study(dir, study_text(0.05, 5e-3, "[5.0, 10.0, 40.0]"));
    const fs::path out = dir / "out";
    REQUIRE(run_cli("run '" + study.string() + "' -o '" + out.string() + "' -j 2").code == 0);
    const fs::path script = dir / "check.py";
    std::ofstream(script) << R"(import sys, importlib.util
import numpy as np, pandas as pd, xarray as xr
d = sys.argv[1]
engines = ["netcdf4"] + (["h5netcdf"] if importlib.util.find_spec("h5netcdf") else [])
csv = pd.read_csv(d + "/summary.csv", float_precision="round_trip")
for engine in engines:
    ds = xr.open_dataset(d + "/study.h5", engine=engine)
    assert ds.sizes["case"] == 6, ds.sizes
    assert list(ds["status"].values) == list(csv["status"]), (ds["status"].values, csv["status"])
    assert list(ds["id"].values) == list(csv["id"])
    assert np.array_equal(ds["flow.u_inf"].values, csv["flow.u_inf"].values)
    assert ds["wall_time"].attrs["units"] == "s"
    assert ds.attrs["study"] == "e2e"
    df = ds.to_dataframe()
    assert len(df) == 6 and "Hz_steady" in df.columns
    assert np.allclose(df["Hz_steady"].values, csv["Hz_steady"].values, rtol=0, atol=0, equal_nan=True)
print("ok")
)";
    const std::string command = "/usr/bin/python3 '" + script.string() + "' '" + out.string() +
                                "' > '" + (dir / "py.log").string() + "' 2>&1";
    const int status = std::system(command.c_str());
    INFO(test::read_text(dir / "py.log"));
    CHECK(status == 0);
}

TEST_CASE("a flutter study searches each point with ordinary cases and resumes without re-running",
          "[cli][study][flutter]") {
    // tests/engine/data/flutter_flat.yaml: flat wake and a coarse step keep the search to
    // about a second. Its physics is validated in tests/validation/test_flutter_boundary.cpp;
    // here the plumbing: rounds, files, index, resume, refusals.
    const fs::path dir = scratch("flutter");
    const fs::path study =
        fs::path(WAKESWEEP_SOURCE_DIR) / "tests" / "engine" / "data" / "flutter_flat.yaml";
    const fs::path out = dir / "out";
    const std::string args = "run '" + study.string() + "' -o '" + out.string() + "' -j 2";
    const Result first = run_cli(args);
    INFO(first.output);
    REQUIRE(first.code == 0);
    const auto flutter = read_csv(out / "flutter.csv");
    REQUIRE(flutter.size() == 3); // header + 2 points
    const std::size_t evaluations = case_files(out).size();
    CHECK(evaluations >= 8); // the scan of 3 speeds per point, then at least one round
    std::size_t counted = 0;
    for (std::size_t p = 1; p < flutter.size(); ++p) {
        CHECK(flutter[p][column(flutter, "status")] == "found");
        CHECK(flutter[p][column(flutter, "kind")] == "flutter");
        const double u = std::stod(flutter[p][column(flutter, "flutter_speed")]);
        const double lo = std::stod(flutter[p][column(flutter, "flutter_speed_low")]);
        const double hi = std::stod(flutter[p][column(flutter, "flutter_speed_high")]);
        const double ratio = std::stod(flutter[p][column(flutter, "ratio")]);
        CHECK(lo <= u);
        CHECK(u <= hi);
        CHECK(hi - lo <= 0.03 * u);
        CHECK(std::abs(ratio - 1.0) < 0.05); // coarse: the physics test is elsewhere
        counted += std::stoul(flutter[p][column(flutter, "n_evaluations")]);
    }
    CHECK(counted == evaluations); // every evaluation is a case file of its own
    {
        const io::hdf5::File index = io::hdf5::File::open_read_only((out / "study.h5").string());
        CHECK(index.open_dataset("flow.u_inf").size() == evaluations); // one row per evaluation
        CHECK(index.open_dataset("response_decay_rate").size() == evaluations);
        const io::hdf5::Group group = index.open_group("flutter");
        CHECK(group.open_dataset("point").read<std::int64_t>() == std::vector<std::int64_t>{0, 1});
        CHECK(group.open_dataset("point").is_scale());
        CHECK(group.open_dataset("section.mu").read<double>() == std::vector<double>{0.05, 0.04});
        const std::vector<double> linear =
            group.open_dataset("linear_flutter_speed_pk").read<double>();
        CHECK(linear[0] == Approx(23.6385).epsilon(1e-5));
    }
    // Resume: the same rounds find every evaluation done.
    const auto before = test::case_inodes(out);
    const std::string csv_before = test::read_text(out / "flutter.csv");
    const Result second = run_cli(args);
    INFO(second.output);
    CHECK(second.code == 0);
    for (const auto& [name, inode] : test::case_inodes(out)) CHECK(before.at(name) == inode);
    CHECK(test::read_text(out / "flutter.csv") == csv_before);
    // A flutter study is not sharded (each round needs the one before).
    CHECK(run_cli(args + " --shard 1/2").code == 2);
    // plan says what the cases are.
    const Result plan = run_cli("plan '" + study.string() + "'");
    CHECK(plan.code == 0);
    CHECK(plan.output.find("flutter search: the cases below are boundary points") !=
          std::string::npos);
}
