// SIGTERM mid-case, then resume (issue 12, validation item 5): a `wakesweep run` child stopped
// by SIGTERM while its case runs writes the case file with status interrupted and its
// checkpoint, exits 3, and the next `wakesweep run` on the directory continues the case from
// the checkpoint, not from t = 0; the final file equals the uninterrupted run's, every dataset
// and the checkpoint bit for bit. Reference: the uninterrupted run; tolerance: none.

#include "src/io/history_columns.hpp"
#include "support/cli_runner.hpp"

#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/checkpoint_file.hpp"
#include "wakesweep/io/hdf5.hpp"

#include <catch2/catch.hpp>

#include <signal.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace wakesweep;
using test::find_case;
using test::same_bits;

namespace {

// One case of the seed section at 20 m/s with a free wake, 2000 steps: long enough that a
// signal sent once its file shows progress lands mid-case. Every step's wake is stored, so the
// .part grows (a chunk of vortices flushed) from the first ~200 steps on; the far wake merges
// vortices, so the checkpoint carries an amalgamated wake.
constexpr const char* k_study =
    "study: {name: sigterm_resume, seed: 1}\n"
    "base:\n"
    "  section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0,\n"
    "            equilibrium: {alpha_deg: 0.0}}\n"
    "  flow: {u_inf: 20.0}\n"
    "  motion: {type: aeroelastic, initial: {alpha_deg: 2.0}}\n"
    "  solver: {dt: 2.0e-3, t_end: 4.0, wake: free, far_wake: {distance: 8.0}}\n"
    "  output: {history_every: 1, wake_every: 1}\n"
    "sweep:\n"
    "  list:\n"
    "    - {flow.u_inf: 20.0}\n";

// Every dataset (and the checkpoint's attributes) of `a` equals that of `b`, bit for bit.
void require_same_datasets(const fs::path& a, const fs::path& b) {
    const io::hdf5::File fa = io::hdf5::File::open_read_only(a.string());
    const io::hdf5::File fb = io::hdf5::File::open_read_only(b.string());
    std::vector<std::string> reals = {"wake/time",       "wake/x",       "wake/z",
                                      "wake/gamma",      "checkpoint/x", "checkpoint/z",
                                      "checkpoint/gamma"};
    std::vector<std::string> integers = {"wake/count"};
    for (const io::detail::HistoryColumn& column : io::detail::k_history_columns) {
        if (column.gust_only) continue; // no gust in this study
        (column.real != nullptr ? reals : integers).push_back(column.name);
    }
    for (const std::string& name : reals) {
        INFO(name);
        REQUIRE(
            same_bits(fa.open_dataset(name).read<double>(), fb.open_dataset(name).read<double>()));
    }
    for (const std::string& name : integers) {
        INFO(name);
        REQUIRE(same_bits(fa.open_dataset(name).read<std::int64_t>(),
                          fb.open_dataset(name).read<std::int64_t>()));
    }
    const io::hdf5::Group ca = fa.open_group("checkpoint"), cb = fb.open_group("checkpoint");
    REQUIRE(ca.attribute_names() == cb.attribute_names());
    for (const std::string& name : ca.attribute_names()) {
        INFO("checkpoint@" << name);
        const double x = ca.double_attribute(name), y = cb.double_attribute(name);
        REQUIRE(std::memcmp(&x, &y, sizeof x) == 0);
    }
    for (const char* name : {"status", "message", "config"})
        CHECK(fa.string_attribute(name) == fb.string_attribute(name));
    CHECK(fa.int64_attribute("steps") == fb.int64_attribute("steps"));
}

} // namespace

TEST_CASE("SIGTERM mid-case: the checkpoint is written and the next run continues the case "
          "to the uninterrupted run's file, bit for bit",
          "[checkpoint][restart][signal][cli]") {
    const fs::path dir = test::scratch_dir("engine", "sigterm_resume");
    const fs::path study = dir / "study.yaml";
    std::ofstream(study) << k_study;

    // The uninterrupted run.
    const fs::path ref = dir / "ref";
    const test::CliResult whole =
        test::run_cli("engine", "run '" + study.string() + "' -o '" + ref.string() + "' -j 1");
    INFO(whole.output);
    REQUIRE(whole.code == 0);
    const fs::path ref_file = find_case(ref, ".h5");
    REQUIRE(!ref_file.empty());
    const std::int64_t total_steps = io::read_checkpoint(ref_file.string()).step;

    // Stopped once its .part has grown past its skeleton (a chunk of the wake written), so the
    // signal lands inside the case whatever the machine's speed.
    const fs::path out = dir / "out";
    const pid_t pid = test::spawn_cli({"run", study.string(), "-o", out.string(), "-j", "1"},
                                      dir / "interrupted.log");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    std::uintmax_t skeleton = 0;
    bool progressed = false;
    while (!progressed && std::chrono::steady_clock::now() < deadline) {
        const fs::path part = find_case(out, ".h5.part");
        std::error_code ec;
        const std::uintmax_t size = part.empty() ? 0 : fs::file_size(part, ec);
        if (!ec && size > 0) {
            if (skeleton == 0) skeleton = size;
            progressed = size > skeleton;
        }
        if (!find_case(out, ".h5").empty()) break; // finished already: fails below
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, SIGTERM);
    const int code = test::wait_exit(pid);
    const std::string log = test::read_text(dir / "interrupted.log");
    INFO(log);
    REQUIRE(progressed);
    REQUIRE(code == 3);
    CHECK(log.find("continues from the checkpoint") != std::string::npos);
    const fs::path file = find_case(out, ".h5");
    REQUIRE(!file.empty());
    CHECK(find_case(out, ".h5.part").empty()); // renamed, never left half-written
    const io::CaseFileInfo info = io::read_case_info(file.string());
    REQUIRE(info.status == "interrupted");
    const std::int64_t stopped_at = io::read_checkpoint(file.string()).step;
    INFO("stopped at step " << stopped_at << " of " << total_steps);
    REQUIRE(stopped_at > 0);
    REQUIRE(stopped_at < total_steps);
    REQUIRE(io::hdf5::read_everything(file.string()).empty());

    // The resume continues it: this run computes only the steps after the checkpoint.
    const test::CliResult resumed =
        test::run_cli("engine", "run '" + study.string() + "' -o '" + out.string() + "' -j 1");
    INFO(resumed.output);
    REQUIRE(resumed.code == 0);
    CHECK(resumed.output.find("1 ran, 0 skipped") != std::string::npos);
    const io::CaseFileInfo done = io::read_case_info(file.string());
    REQUIRE(done.status == "completed");
    CHECK(done.numbers.at("resume.step") == static_cast<double>(stopped_at));
    require_same_datasets(file, ref_file);
    const test::CliResult verify = test::run_cli("engine", "verify '" + out.string() + "'");
    INFO(verify.output);
    CHECK(verify.code == 0);
}
