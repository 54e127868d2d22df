// The cost model of `wakesweep plan` and of the longest-first schedule (study/cost.hpp): it
// follows what a case runs, the far wake's bounded vortex count and the FMM's O(N) step, and
// `plan` estimates bifurcation maps by their branches. References: the far wake's count is
// checked against the program itself (a real run's n_vortices history); the growth laws are
// the model's own (direct O(N^2) per step, FMM O(N), docs/performance.md); the constants are
// fitted to timed runs (cost.cpp), which are not repeated here (no timed tests).

#include "support/cli_runner.hpp"

#include "wakesweep/model/observer.hpp"
#include "wakesweep/model/simulation.hpp"
#include "wakesweep/model/wake_sums.hpp"
#include "wakesweep/study/cost.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <string>

using namespace wakesweep;

namespace {

// The seed section on springs at 23 m/s (just below flutter), dt = 2 ms (docs/performance.md's
// long records).
model::CaseSpec record(double t_end, double far_wake, model::KernelKind kernel) {
    model::CaseSpec s;
    s.motion.type = model::MotionType::aeroelastic;
    s.motion.initial.alpha_deg = 1.0;
    s.section.equilibrium.alpha_deg = 0.0;
    s.flow.u_inf = 23.0;
    s.solver.dt = 2.0e-3;
    s.solver.t_end = t_end;
    s.solver.kernel = kernel;
    s.solver.far_wake.distance = far_wake;
    s.output.wake_every = 0;
    return s;
}

struct LastCount final : model::Observer {
    std::int64_t n_vortices = 0;
    void history(const model::HistorySample& s) override { n_vortices = s.n_vortices; }
    void wake(const model::WakeSnapshot&) override {}
};

// The cost of the step after `k` steps [s].
double step_cost(const model::CaseSpec& s, double k) {
    return study::expected_cost_between(s, k, k + 1.0);
}

} // namespace

TEST_CASE("plan cost: the far wake's vortex count follows the program's", "[study][cost]") {
    // A 3-s record with the far wake beyond 5 chords: 1500 steps, ~0.3 s of CPU. The model's
    // count (n_D = 5 l / (U dt) = 109 shed within 5 chords, plus the amalgamated far wake) must
    // be within 25 % of the program's n_vortices; without the far wake it is every step's vortex.
    const model::CaseSpec spec = record(3.0, 5.0, model::KernelKind::automatic);
    LastCount last;
    model::Simulation sim(spec);
    REQUIRE(sim.run(last).status == model::CaseStatus::completed);
    const double expected = study::expected_vortices(spec, 1500.0);
    INFO("program " << last.n_vortices << ", model " << expected);
    CHECK(expected == Approx(static_cast<double>(last.n_vortices)).epsilon(0.1));
    // The default far wake (skip 2) keeps a bounded count (145 / 152 / 154 vortices at 3 / 10 /
    // 20 s, docs/numerics.md); merging neighbours only (skip 0) grows by a vortex per sign change.
    CHECK(study::expected_vortices(spec, 10000.0) == study::expected_vortices(spec, 5000.0));
    model::CaseSpec neighbours = spec;
    neighbours.solver.far_wake.skip = 0;
    CHECK(study::expected_vortices(neighbours, 10000.0) >
          study::expected_vortices(neighbours, 5000.0) + 30.0);
    CHECK(study::expected_vortices(record(3.0, 0.0, model::KernelKind::automatic), 1500.0) ==
          1501.0);
    // A vortex budget (max_vortices): the vortices within D plus M (the program's count at 3 s:
    // 65 + 160 + 1 for D = 3, M = 160), the same at 10 and 20 s.
    model::CaseSpec budget = record(3.0, 3.0, model::KernelKind::automatic);
    budget.solver.far_wake.max_vortices = 160;
    LastCount last_b;
    REQUIRE(model::Simulation(budget).run(last_b).status == model::CaseStatus::completed);
    const double expected_b = study::expected_vortices(budget, 1500.0);
    INFO("budget: program " << last_b.n_vortices << ", model " << expected_b);
    CHECK(expected_b == Approx(static_cast<double>(last_b.n_vortices)).epsilon(0.02));
    CHECK(study::expected_vortices(budget, 10000.0) == expected_b);
}

TEST_CASE("plan cost: a far-wake case costs far less than the full wake and grows about "
          "linearly with t_end",
          "[study][cost]") {
    for (const model::KernelKind kernel :
         {model::KernelKind::direct, model::KernelKind::automatic}) {
        INFO("kernel " << static_cast<int>(kernel));
        const double far10 = study::expected_cost(record(10.0, 5.0, kernel));
        const double far20 = study::expected_cost(record(20.0, 5.0, kernel));
        const double full10 = study::expected_cost(record(10.0, 0.0, kernel));
        const double full20 = study::expected_cost(record(20.0, 0.0, kernel));
        CHECK(far10 < full10 / 5.0);
        CHECK(far20 < full20 / 10.0);
        // Linear (a bounded count: the program's 20-s record took 1.9x its 10-s one,
        // docs/performance.md); the full wake grows like t_end^2 (FMM) to t_end^3 (direct).
        CHECK(far20 / far10 > 1.9);
        CHECK(far20 / far10 < 3.0);
        CHECK(full20 / full10 > 3.5);
    }
}

TEST_CASE("plan cost: a step costs O(N) with the FMM and O(N^2) with the direct sums",
          "[study][cost]") {
    const model::CaseSpec fmm = record(40.0, 0.0, model::KernelKind::fmm);
    const model::CaseSpec direct = record(40.0, 0.0, model::KernelKind::direct);
    // Full wake: N = k + 1 after k steps. Doubling N doubles an FMM step
    // and about quadruples a direct one (at N = 32000, where the pairs outweigh the per-vortex
    // work).
    const double fmm_ratio = step_cost(fmm, 16000.0) / step_cost(fmm, 8000.0);
    const double direct_ratio = step_cost(direct, 64000.0) / step_cost(direct, 32000.0);
    CHECK(fmm_ratio > 1.8);
    CHECK(fmm_ratio < 2.05);
    CHECK(direct_ratio > 3.5);
    CHECK(direct_ratio < 4.05);
    // So over a whole case (sum of N over the steps) t_end^2 against t_end^3.
    const double fmm_case = study::expected_cost(record(40.0, 0.0, model::KernelKind::fmm)) /
                            study::expected_cost(record(20.0, 0.0, model::KernelKind::fmm));
    CHECK(fmm_case == Approx(4.0).epsilon(0.1));
    // (direct: the pairs' t_end^3 part, 2/3 of a 40-s record, and the per-vortex t_end^2)
    CHECK(study::expected_cost(direct) /
              study::expected_cost(record(20.0, 0.0, model::KernelKind::direct)) >
          6.0);
    // `auto` is the direct sum below model::wake_fmm_preferred's crossover and the FMM above.
    const model::CaseSpec automatic = record(40.0, 0.0, model::KernelKind::automatic);
    REQUIRE(!model::wake_fmm_preferred(500));
    REQUIRE(model::wake_fmm_preferred(20000));
    CHECK(step_cost(automatic, 499.0) == step_cost(direct, 499.0));
    CHECK(step_cost(automatic, 19999.0) == step_cost(fmm, 19999.0));
    CHECK(study::expected_cost(automatic) < study::expected_cost(direct) / 2.0);
}

TEST_CASE("plan cost: a resumed case costs the steps after its checkpoint", "[study][cost]") {
    const model::CaseSpec s = record(10.0, 5.0, model::KernelKind::automatic);
    const double whole = study::expected_cost_between(s, 0.0, 5000.0);
    const double first = study::expected_cost_between(s, 0.0, 2000.0);
    const double rest = study::expected_cost_between(s, 2000.0, 5000.0);
    CHECK(first + rest == Approx(whole).epsilon(1e-12));
    CHECK(rest > 1.4 * first); // the later steps have the longer wake
}

TEST_CASE("plan estimates a bifurcation map by its branches", "[study][cost][cli]") {
    const std::string study =
        std::string(WAKESWEEP_SOURCE_DIR) + "/tests/engine/data/bifurcation_flat.yaml";
    const test::CliResult plan = test::run_cli("plan_cost", "plan -q --no-probe '" + study + "'");
    INFO(plan.output);
    REQUIRE(plan.code == 0);
    CHECK(plan.output.find("bifurcation map: 2 branches of 2 values; expected cost") !=
          std::string::npos);
    CHECK(plan.output.find("to settle.max_time = 12 s per value") != std::string::npos);
}

TEST_CASE("plan -o DIR estimates an interrupted case from its checkpoint on",
          "[study][cost][cli]") {
    const auto dir = test::scratch_dir("plan_cost", "interrupted");
    const auto study = dir / "study.yaml";
    std::ofstream(study) << "study: {name: interrupted_plan}\n"
                            "base:\n"
                            "  motion: {type: aeroelastic, initial: {alpha_deg: 1.0}}\n"
                            "  section: {equilibrium: {alpha_deg: 0.0}}\n"
                            "  solver: {dt: 5.0e-3, t_end: 0.5}\n"
                            "  output: {wake_every: 0}\n"
                            "sweep:\n  list:\n    - {flow.u_inf: 10.0}\n    - {flow.u_inf: 12.0}\n";
    const auto out = dir / "out";
    const test::CliResult run =
        test::run_cli("plan_cost", "run '" + study.string() + "' -o '" + out.string() + "' -j 1");
    INFO(run.output);
    REQUIRE(run.code == 0);
    const std::set<std::string> files = test::case_files(out);
    REQUIRE(files.size() == 2);
    // As if stopped at its checkpoint (a completed case's is its last step): `run` would
    // continue it from there, so only a case's start-up is left of it.
    test::set_root_attribute((out / "cases" / *files.begin()).string(), "status", "interrupted");
    const test::CliResult plan = test::run_cli("plan_cost", "plan '" + study.string() + "' -o '" +
                                                                out.string() + "' --no-probe");
    INFO(plan.output);
    REQUIRE(plan.code == 0);
    CHECK(plan.output.find("2 cases (1 finished, 1 to run, 1 of them continuing from their "
                           "checkpoint)") != std::string::npos);
    CHECK(plan.output.find("calibrated on the 1 finished cases") != std::string::npos);
}
