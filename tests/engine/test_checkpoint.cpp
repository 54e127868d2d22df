// Checkpoint and restart (issue 12, validation item 5): 0 -> T in one go equals 0 -> T/2, then
// a restart from the checkpoint -> T, bit for bit (histories from T/2 on, wake snapshots and the
// final state), through the library, the case file (HDF5) and the CLI; and the restarts that
// are refused. Reference: the uninterrupted run itself; tolerance: none (exact equality).

#include "src/io/history_columns.hpp"
#include "support/cli_runner.hpp"

#include "wakesweep/io/checkpoint_file.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/hdf5.hpp"
#include "wakesweep/io/run_case.hpp"
#include "wakesweep/model/checkpoint.hpp"
#include "wakesweep/model/simulation.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace wakesweep;

namespace {

struct Snapshot {
    double time;
    std::vector<double> x, z, gamma;
};

struct Recorder final : model::Observer {
    std::vector<model::HistorySample> rows;
    std::vector<Snapshot> snapshots;
    void history(const model::HistorySample& s) override { rows.push_back(s); }
    void wake(const model::WakeSnapshot& w) override {
        snapshots.push_back({w.time,
                             {w.x.begin(), w.x.end()},
                             {w.z.begin(), w.z.end()},
                             {w.gamma.begin(), w.gamma.end()}});
    }
};

// Bitwise equality (NaN equals NaN of the same bits).
bool same(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Every column of the case file's table (history_columns.hpp), bit for bit.
bool same(const model::HistorySample& a, const model::HistorySample& b) {
    for (const io::detail::HistoryColumn& column : io::detail::k_history_columns) {
        if (column.integer != nullptr ? a.*(column.integer) != b.*(column.integer)
                                      : !same(a.*(column.real), b.*(column.real)))
            return false;
    }
    return true;
}

bool same(const model::Checkpoint& a, const model::Checkpoint& b) {
    const double x[] = {a.time,
                        a.dt,
                        a.shed_offset,
                        a.Gamma_b0,
                        a.Hx,
                        a.Hz,
                        a.alpha,
                        a.Hx_dot,
                        a.Hz_dot,
                        a.alpha_dot,
                        a.nascent_x,
                        a.nascent_z,
                        a.nascent_gamma,
                        a.Fn,
                        a.Ft,
                        a.M,
                        a.leading_edge_suction};
    const double y[] = {b.time,
                        b.dt,
                        b.shed_offset,
                        b.Gamma_b0,
                        b.Hx,
                        b.Hz,
                        b.alpha,
                        b.Hx_dot,
                        b.Hz_dot,
                        b.alpha_dot,
                        b.nascent_x,
                        b.nascent_z,
                        b.nascent_gamma,
                        b.Fn,
                        b.Ft,
                        b.M,
                        b.leading_edge_suction};
    for (std::size_t i = 0; i < std::size(x); ++i)
        if (!same(x[i], y[i])) return false;
    return a.step == b.step && a.loads_valid == b.loads_valid && same(a.x, b.x) && same(a.z, b.z) &&
           same(a.gamma, b.gamma);
}

// The seed section on springs, free wake, 0.2 s: a short case with every part of the state.
model::CaseSpec aeroelastic_case() {
    model::CaseSpec s;
    s.motion.type = model::MotionType::aeroelastic;
    s.motion.initial.alpha_deg = 2.0;
    s.motion.initial.Hz_dot = 0.1;
    s.section.equilibrium.alpha_deg = 0.0;
    s.section.equilibrium.Hz = 0.0;
    s.solver.dt = 2.0e-3;
    s.solver.t_end = 0.2;
    s.output.wake_every = 7;
    s.output.history_every = 2; // steps 50 and 100 (the T/2 of the tests) store a row
    return s;
}

struct Split {
    Recorder whole, second;
    model::Checkpoint whole_end, half_end, second_end;
};

// 0 -> t_end in one go, and 0 -> t_half then restart -> t_end.
Split split_run(const model::CaseSpec& spec, double t_half) {
    Split r;
    {
        model::Simulation sim(spec);
        const model::CaseOutcome o = sim.run(r.whole);
        REQUIRE(o.status == model::CaseStatus::completed);
        r.whole_end = sim.checkpoint();
    }
    {
        model::CaseSpec half = spec;
        half.solver.t_end = t_half;
        model::Simulation sim(half);
        Recorder first;
        REQUIRE(sim.run(first).status == model::CaseStatus::completed);
        r.half_end = sim.checkpoint();
    }
    REQUIRE(model::restart_conflict(spec, r.half_end, spec).empty());
    model::Simulation sim(spec);
    sim.restart_from(r.half_end);
    const model::CaseOutcome o = sim.run(r.second);
    REQUIRE(o.status == model::CaseStatus::completed);
    REQUIRE(o.steps == r.whole_end.step);
    r.second_end = sim.checkpoint();
    return r;
}

// The second half equals the uninterrupted run's rows and snapshots from t_half on.
void require_identical_second_half(const Split& r) {
    const double t0 = r.half_end.time;
    std::vector<model::HistorySample> tail;
    for (const auto& row : r.whole.rows)
        if (row.time >= t0) tail.push_back(row);
    REQUIRE(!tail.empty());
    REQUIRE(r.second.rows.size() == tail.size());
    for (std::size_t i = 0; i < tail.size(); ++i) {
        INFO("row " << i << " at t = " << tail[i].time);
        REQUIRE(same(r.second.rows[i], tail[i]));
    }
    std::vector<const Snapshot*> snaps;
    for (const auto& s : r.whole.snapshots)
        if (s.time >= t0) snaps.push_back(&s);
    REQUIRE(r.second.snapshots.size() == snaps.size());
    for (std::size_t i = 0; i < snaps.size(); ++i) {
        INFO("snapshot at t = " << snaps[i]->time);
        REQUIRE(same(r.second.snapshots[i].time, snaps[i]->time));
        REQUIRE(same(r.second.snapshots[i].x, snaps[i]->x));
        REQUIRE(same(r.second.snapshots[i].z, snaps[i]->z));
        REQUIRE(same(r.second.snapshots[i].gamma, snaps[i]->gamma));
    }
    REQUIRE(same(r.second_end, r.whole_end));
}

} // namespace

TEST_CASE("checkpoint: 0 to T equals 0 to T/2 and a restart to T, bit for bit",
          "[checkpoint][restart]") {
    model::CaseSpec spec = aeroelastic_case();
    double t_half = 0.1;
    SECTION("aeroelastic, free wake, stage Kutta") {}
    SECTION("aeroelastic, free wake, far wake amalgamating") {
        spec.solver.t_end = 0.4;
        spec.solver.far_wake.distance = 1.0;
        t_half = 0.2;
    }
    SECTION("aeroelastic, the paper's fixed-position shedding, flat wake") {
        spec.solver.shedding = model::SheddingScheme::fixed_position;
        spec.solver.wake = model::WakeModel::flat;
    }
    SECTION("prescribed pitch and plunge, free wake, restart off the output decimation") {
        spec.motion.type = model::MotionType::prescribed;
        spec.motion.pitch = {5.0, 3.0, 10.0};
        spec.motion.plunge = {0.05, 2.0, 0.0};
        t_half = 0.106; // step 53: no history row (every 2nd) nor snapshot (every 7th) there
    }
    SECTION("restart at the first step") {
        t_half = spec.solver.dt;
    }
    const Split r = split_run(spec, t_half);
    if (spec.solver.far_wake.distance > 0.0) {
        // The far wake merged vortices before the checkpoint: a state that is not one vortex
        // per step, which the restart has to carry as it is.
        REQUIRE(r.half_end.x.size() < static_cast<std::size_t>(r.half_end.step));
    }
    require_identical_second_half(r);
}

TEST_CASE("checkpoint: a restart with a new speed continues from the old state",
          "[checkpoint][restart]") {
    // Continuation: the restarted run's first row is the old run's final state (kinematics and
    // circulation, which the state alone fixes), then it runs with the new u_inf, and the total
    // circulation (Kelvin: Gamma_b + sum gamma = Gamma_b0) stays that of the first run.
    model::CaseSpec spec = aeroelastic_case();
    spec.output.history_every = 1;
    spec.output.wake_every = 0;
    spec.solver.t_end = 0.1;
    spec.motion.initial.Gamma_b = 0.3;
    Recorder first;
    model::Simulation a(spec);
    REQUIRE(a.run(first).status == model::CaseStatus::completed);
    const model::Checkpoint c = a.checkpoint();
    model::CaseSpec next = spec;
    next.flow.u_inf = 25.0;
    next.motion.initial = {}; // ignored by a restart
    next.solver.t_end = 0.2;
    REQUIRE(model::restart_conflict(spec, c, next).empty());
    model::Simulation b(next);
    b.restart_from(c);
    Recorder second;
    REQUIRE(b.run(second).status == model::CaseStatus::completed);
    REQUIRE(b.shed_offset() != a.shed_offset()); // tied to u_inf dt: the nascent is recomputed
    const model::HistorySample& end = first.rows.back();
    const model::HistorySample& start = second.rows.front();
    CHECK(same(start.time, end.time));
    CHECK(same(start.Hz, end.Hz));
    CHECK(same(start.alpha, end.alpha));
    CHECK(same(start.alpha_dot, end.alpha_dot));
    const model::Checkpoint e = b.checkpoint();
    CHECK(e.Gamma_b0 == 0.3);
    double wake = 0.0;
    for (double g : second.snapshots.back().gamma) wake += g;
    // Round-off of a sum of ~100 strengths of O(1) m^2/s.
    CHECK(std::abs(second.rows.back().Gamma_b + wake - 0.3) < 1e-10);
}

TEST_CASE("checkpoint: restarts that make the state meaningless are refused, naming the key",
          "[checkpoint][restart]") {
    const model::CaseSpec old = aeroelastic_case();
    model::Simulation sim(old);
    Recorder r;
    REQUIRE(sim.run(r).status == model::CaseStatus::completed);
    const model::Checkpoint c = sim.checkpoint();
    model::CaseSpec next = old;
    next.solver.t_end = 0.4;
    REQUIRE(model::restart_conflict(old, c, next).empty());
    // What may change.
    next.flow.u_inf = 31.0, next.flow.rho = 1.0, next.section.f_alpha_hz = 4.0;
    next.section.nonlinear.alpha.cubic = 5.0, next.section.damping.z = 0.01;
    next.solver.kernel = model::KernelKind::reference, next.output.history_every = 1;
    next.solver.divergence.max_alpha_deg = 30.0;
    REQUIRE(model::restart_conflict(old, c, next).empty());
    std::string key;
    SECTION("chord") {
        next.section.chord = 0.5, key = "section.chord";
    }
    SECTION("motion type") {
        next.motion.type = model::MotionType::prescribed, key = "motion.type";
    }
    SECTION("free degrees") {
        next.motion.free.x = false, key = "motion.free.x";
    }
    SECTION("dt") {
        next.solver.dt = 1e-3, key = "solver.dt";
    }
    SECTION("wake model") {
        next.solver.wake = model::WakeModel::flat, key = "solver.wake";
    }
    SECTION("shedding") {
        next.solver.shedding = model::SheddingScheme::fixed_position, key = "solver.shedding";
    }
    SECTION("vortex core") {
        next.solver.vortex_core = 0.01, key = "solver.vortex_core";
    }
    SECTION("far wake") {
        next.solver.far_wake.distance = 5.0, key = "solver.far_wake.distance";
    }
    SECTION("far wake's vortex budget") {
        next.solver.far_wake.max_vortices = 160, key = "solver.far_wake.max_vortices";
    }
    SECTION("t_end not after") {
        next.solver.t_end = 0.2, key = "solver.t_end";
    }
    const std::string why = model::restart_conflict(old, c, next);
    INFO(why);
    REQUIRE(why.rfind(key, 0) == 0);
}

TEST_CASE("checkpoint: a prescribed motion may not change on restart", "[checkpoint][restart]") {
    model::CaseSpec old;
    old.motion.pitch = {5.0, 2.0, 0.0};
    old.solver.t_end = 0.05;
    old.solver.dt = 5e-3;
    model::Simulation sim(old);
    Recorder r;
    REQUIRE(sim.run(r).status == model::CaseStatus::completed);
    model::CaseSpec next = old;
    next.solver.t_end = 0.1;
    next.flow.u_inf = 10.0;
    REQUIRE(model::restart_conflict(old, sim.checkpoint(), next).empty());
    next.motion.pitch.amplitude_deg = 6.0;
    REQUIRE(model::restart_conflict(old, sim.checkpoint(), next)
                .starts_with("motion.pitch.amplitude_deg"));
}

TEST_CASE("checkpoint: the case file's checkpoint group reads back to the same bits",
          "[checkpoint][restart][hdf5]") {
    const auto dir = test::scratch_dir("engine", "checkpoint_group");
    model::CaseSpec spec = aeroelastic_case();
    spec.solver.far_wake.distance = 1.0;
    const std::string path = (dir / "case.h5").string();
    io::RunCaseOptions opt;
    opt.durable = false;
    REQUIRE(io::run_case_to_file(spec, path, opt).status == model::CaseStatus::completed);
    model::Simulation sim(spec);
    Recorder r;
    REQUIRE(sim.run(r).status == model::CaseStatus::completed);
    REQUIRE(same(io::read_checkpoint(path), sim.checkpoint()));
    REQUIRE(io::hdf5::read_everything(path).empty());
    // A restart through the file continues as the library does.
    const io::RestartSource source = io::load_restart_source(path);
    CHECK(source.status == "completed");
    CHECK(io::to_yaml(source.spec) == io::to_yaml(spec));
    // A diverged case is no state to continue.
    model::CaseSpec diverging = spec;
    diverging.solver.divergence.max_alpha_deg = 0.5;
    const std::string bad = (dir / "diverged.h5").string();
    REQUIRE(io::run_case_to_file(diverging, bad, opt).status == model::CaseStatus::diverged);
    REQUIRE_THROWS_WITH(io::load_restart_source(bad),
                        Catch::Contains("only the state of a completed or interrupted case"));
}

TEST_CASE("checkpoint: a gust case's file replays every history row, gust_velocity included",
          "[checkpoint][hdf5][gust]") {
    // What a study's resume of an interrupted case copies into the new file (replay_case_file):
    // it must give the rows the simulation gave, bit for bit, including the gust's wash.
    const auto dir = test::scratch_dir("engine", "checkpoint_gust_replay");
    model::CaseSpec spec = aeroelastic_case();
    spec.flow.u_inf = 10.0;
    spec.gust.type = model::GustType::one_minus_cosine;
    spec.gust.amplitude = 0.2;
    spec.gust.length = 1.0;
    spec.gust.front = 0.6;
    const std::string path = (dir / "case.h5").string();
    io::RunCaseOptions opt;
    opt.durable = false;
    REQUIRE(io::run_case_to_file(spec, path, opt).status == model::CaseStatus::completed);
    model::Simulation sim(spec);
    Recorder direct;
    REQUIRE(sim.run(direct).status == model::CaseStatus::completed);
    Recorder replayed;
    io::replay_case_file(path, replayed);
    REQUIRE(replayed.rows.size() > 10);
    double largest = 0.0;
    for (const auto& row : replayed.rows) largest = std::max(largest, std::abs(row.gust_velocity));
    CHECK(largest > 0.1); // the gust crossed the plate within the record
    bool all_same = replayed.rows.size() <= direct.rows.size();
    for (std::size_t i = 0; all_same && i < replayed.rows.size(); ++i) {
        const auto it = std::find_if(direct.rows.begin(), direct.rows.end(), [&](const auto& d) {
            return same(d.time, replayed.rows[i].time);
        });
        all_same = it != direct.rows.end() && same(*it, replayed.rows[i]);
    }
    CHECK(all_same);
}

TEST_CASE("checkpoint: wakesweep case --restart equals the run in one go, bit for bit",
          "[checkpoint][restart][cli]") {
    const auto dir = test::scratch_dir("engine", "checkpoint_cli");
    model::CaseSpec spec = aeroelastic_case();
    const auto write = [&](const std::string& name, const model::CaseSpec& s) {
        std::ofstream(dir / name) << io::to_yaml(s);
        return (dir / name).string();
    };
    model::CaseSpec half = spec;
    half.solver.t_end = 0.1;
    const std::string full_yaml = write("full.yaml", spec), half_yaml = write("half.yaml", half);
    const auto out = [&](const char* name) { return (dir / name).string(); };
    REQUIRE(test::run_cli("engine", "case '" + full_yaml + "' -o '" + out("full.h5") + "'").code ==
            0);
    REQUIRE(test::run_cli("engine", "case '" + half_yaml + "' -o '" + out("half.h5") + "'").code ==
            0);
    const test::CliResult cont =
        test::run_cli("engine", "case '" + full_yaml + "' -o '" + out("cont.h5") + "' --restart '" +
                                    out("half.h5") + "'");
    INFO(cont.output);
    REQUIRE(cont.code == 0);

    const io::hdf5::File full = io::hdf5::File::open_read_only(out("full.h5"));
    const io::hdf5::File next = io::hdf5::File::open_read_only(out("cont.h5"));
    const std::vector<double> t = full.open_dataset("time").read<double>();
    std::size_t first = 0;
    while (first < t.size() && t[first] < 0.1 - 1e-12) ++first;
    REQUIRE(first < t.size());
    for (const io::detail::HistoryColumn& column : io::detail::k_history_columns) {
        if (column.real == nullptr || column.gust_only) continue; // no gust in this case
        const char* name = column.name;
        INFO(name);
        const std::vector<double> a = full.open_dataset(name).read<double>();
        const std::vector<double> b = next.open_dataset(name).read<double>();
        REQUIRE(
            same(std::vector<double>(a.begin() + static_cast<std::ptrdiff_t>(first), a.end()), b));
    }
    REQUIRE(same(io::read_checkpoint(out("cont.h5")), io::read_checkpoint(out("full.h5"))));
    CHECK(next.string_attribute("restart.from") == out("half.h5"));
    CHECK(next.double_attribute("restart.time") == io::read_checkpoint(out("half.h5")).time);

    // Refused: another chord, and a t_end that is not after the checkpoint.
    model::CaseSpec other = spec;
    other.section.chord = 0.8;
    const test::CliResult refused =
        test::run_cli("engine", "case '" + write("chord.yaml", other) + "' -o '" + out("x.h5") +
                                    "' --restart '" + out("half.h5") + "'");
    CHECK(refused.code == 2);
    CHECK(refused.output.find("section.chord changes from 1 to 0.8") != std::string::npos);
    const test::CliResult early =
        test::run_cli("engine", "case '" + half_yaml + "' -o '" + out("x.h5") + "' --restart '" +
                                    out("half.h5") + "'");
    CHECK(early.code == 2);
    CHECK(early.output.find("solver.t_end = 0.1 s is not after") != std::string::npos);
    CHECK(!std::filesystem::exists(out("x.h5")));
}
