// The bifurcation block of a study end to end through the command line (docs/study-file.md,
// "Bifurcation maps"): branches of continuation steps on the adaptive-study driver, the
// statuses, group `bifurcation` of study.h5, bifurcation.csv, resume and thread invariance.
// The physics of the limit cycles is validated elsewhere (tests/validation/test_limit_cycles.cpp
// and test_hysteresis.cpp against the independent oracle tests/support/lco_oracle.hpp); the
// amplitude bounds here are loose plumbing checks.
#include "support/cli_runner.hpp"
#include "support/csv.hpp"

#include "wakesweep/io/hdf5.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace wakesweep;

namespace {

fs::path scratch(const std::string& name) {
    return test::scratch_dir("bifurcation", name);
}

test::CliResult run_cli(const std::string& arguments) {
    return test::run_cli("bifurcation", arguments);
}

const fs::path k_study =
    fs::path(WAKESWEEP_SOURCE_DIR) / "tests" / "engine" / "data" / "bifurcation_flat.yaml";

using test::column;
using test::read_csv;

} // namespace

TEST_CASE("a bifurcation study continues its branches case by case, writes group bifurcation and "
          "resumes without re-running",
          "[cli][study][bifurcation]") {
    const fs::path dir = scratch("map");
    const fs::path out = dir / "out";
    const std::string args = "run '" + k_study.string() + "' -o '" + out.string() + "' -j 2";
    const test::CliResult first = run_cli(args);
    INFO(first.output);
    REQUIRE(first.code == 0);

    // One point, branches up and down, two steps each: [20, 28] m/s = 0.85 and 1.18 U_F.
    const auto map = read_csv(out / "bifurcation.csv");
    REQUIRE(map.size() == 5);
    const auto at = [&](std::size_t row, const std::string& name) {
        return map[row][column(map, name)];
    };
    CHECK(at(1, "branch") == "up");
    CHECK(at(3, "branch") == "down");
    CHECK(at(1, "parameter") == "20.0");
    CHECK(at(2, "parameter") == "28.0");
    CHECK(at(3, "parameter") == "28.0");
    CHECK(at(4, "parameter") == "20.0");
    // Up from the perturbation at 0.85 U_F: it decays; continued to 1.18 U_F, past the static
    // divergence speed (1.05 U_F), the state at rest runs away to a static equilibrium of the
    // hardening spring (+-sqrt(((U/U_D)^2 - 1)/40) = 4.3 deg), not to the limit cycle.
    CHECK(at(1, "status") == "decayed");
    CHECK(at(2, "status") == "decayed");
    CHECK(std::abs(std::stod(at(2, "alpha_mean_deg"))) > 3.5);
    // Down from the perturbation at 1.18 U_F: the limit cycle (describing function 6.1 deg,
    // oracle 6.4 deg); continued down to 0.85 U_F it decays (a supercritical spring: no cycle
    // below U_F).
    CHECK(at(3, "status") == "lco");
    const double amplitude = std::stod(at(3, "alpha_amplitude_deg"));
    CHECK(amplitude > 5.5);
    CHECK(amplitude < 7.5);
    CHECK(std::stod(at(3, "linear_lco_amplitude_deg")) == Approx(amplitude).epsilon(0.1));
    CHECK(std::stod(at(3, "frequency_hz")) ==
          Approx(std::stod(at(3, "linear_lco_frequency_hz"))).epsilon(0.05));
    CHECK(at(4, "status") == "decayed");
    CHECK(std::abs(std::stod(at(4, "alpha_mean_deg"))) < 0.1);
    CHECK(std::stod(at(1, "linear_flutter_speed_p")) == Approx(23.6385).epsilon(1e-5));

    // Every step but a branch's first continues a case of the study: its file says which.
    std::size_t continued = 0;
    for (std::size_t row = 1; row < map.size(); ++row) {
        const io::hdf5::File f =
            io::hdf5::File::open_read_only((out / "cases" / (at(row, "case_id") + ".h5")).string());
        const bool restarted = f.has_attribute("restart.from");
        CHECK(restarted == (std::stoi(at(row, "segments")) > 1 || at(row, "step") != "0"));
        if (restarted)
            CHECK(fs::exists(out / "cases" / (f.string_attribute("restart.from") + ".h5")));
        continued += restarted ? 1 : 0;
    }
    CHECK(continued >= 2);

    // Group bifurcation: dimensions point, branch, step as dimension scales.
    {
        const io::hdf5::File index = io::hdf5::File::open_read_only((out / "study.h5").string());
        const io::hdf5::Group g = index.open_group("bifurcation");
        CHECK(g.string_attribute("parameter") == "flow.u_inf");
        const io::hdf5::DataSet point = g.open_dataset("point");
        const io::hdf5::DataSet branch = g.open_dataset("branch");
        const io::hdf5::DataSet step = g.open_dataset("step");
        CHECK(point.is_scale());
        CHECK(branch.is_scale());
        CHECK(step.is_scale());
        CHECK(g.open_dataset("branch_direction").is_attached(branch, 0));
        for (const char* name :
             {"parameter", "status", "case_id", "alpha_amplitude_deg", "alpha_mean_deg",
              "Hz_amplitude", "Hz_mean", "frequency_hz", "segments", "linear_lco_amplitude_deg"}) {
            INFO(name);
            const io::hdf5::DataSet d = g.open_dataset(name);
            CHECK(d.size() == 4);
            CHECK(d.is_attached(point, 0));
            CHECK(d.is_attached(branch, 1));
            CHECK(d.is_attached(step, 2));
        }
        // The index's rows are the segments, with the parameter and solver.t_end as columns.
        CHECK(index.open_dataset("flow.u_inf").size() == test::case_inodes(out).size());
        CHECK(index.open_dataset("solver.t_end").size() == test::case_inodes(out).size());
    }

    // Resume: nothing runs again, the same map.
    const auto before = test::case_inodes(out);
    const std::string map_before = test::read_text(out / "bifurcation.csv");
    const test::CliResult second = run_cli(args);
    INFO(second.output);
    REQUIRE(second.code == 0);
    CHECK(test::case_inodes(out) == before);
    CHECK(test::read_text(out / "bifurcation.csv") == map_before);

    // The last case of the down branch lost: a resume runs it again and keeps the others.
    const std::string lost = at(4, "case_id") + ".h5";
    fs::remove(out / "cases" / lost);
    const test::CliResult third = run_cli(args);
    INFO(third.output);
    REQUIRE(third.code == 0);
    CHECK(test::read_text(out / "bifurcation.csv") == map_before);
    CHECK(fs::exists(out / "cases" / lost));
    auto kept = test::case_inodes(out), kept_before = before;
    kept.erase(lost), kept_before.erase(lost);
    CHECK(kept == kept_before);

    // One thread gives the same map (only the results decide the next cases).
    const fs::path single = dir / "single";
    const test::CliResult serial =
        run_cli("run '" + k_study.string() + "' -o '" + single.string() + "' -j 1");
    REQUIRE(serial.code == 0);
    CHECK(test::read_text(single / "bifurcation.csv") == map_before);
}

TEST_CASE("a bifurcation study cannot be sharded", "[cli][study][bifurcation]") {
    const fs::path dir = scratch("shard");
    const test::CliResult r =
        run_cli("run '" + k_study.string() + "' -o '" + (dir / "out").string() + "' --shard 1/2");
    INFO(r.output);
    CHECK(r.code == 2);
    CHECK(r.output.find("a bifurcation study cannot be sharded") != std::string::npos);
}
