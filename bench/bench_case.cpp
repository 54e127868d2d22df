// Benchmarks of the model around the vortex sums:
//   time_step/<kind>/3000/<threads>   one Runge-Kutta step (four wake evaluations: both Cauchy
//                                     sums, velocities, load coefficients and loads) of a wake
//                                     of 3000 vortices (a wavy sheet ending in a rolled-up
//                                     starting vortex) behind a pitching plate
//   long_case/<kind>/3000/<threads>   a whole case: harmonic pitch, dt = 1e-3, 3000 steps (3000
//                                     vortices at the end), histories to an in-memory observer;
//                                     counter step_seconds_at_3000 = the median wall time of the
//                                     last 100 steps
//   wake_eval/<kind>/<N>/<threads>    one wake evaluation of that wake with N vortices
//   long_record/<T>s/far_wake_<D>/1   an aeroelastic record of T = 3, 10, 20 s at dt = 2 ms
//                                     near flutter, full wake (D = 0) or far wake at D = 5 or
//                                     10 chords
//                                     (default solver.far_wake.skip; _skip0: neighbours only);
//                                     far_wake_3_budget160: distance 3, max_vortices 160
// kind = direct, fmm (fmm_tolerance 1e-10) or auto. Counters from the best iteration;
// step_cpu_seconds is the largest CPU time of the team's threads (see bench_vortex_sums.cpp),
// case_cpu_seconds the process CPU time of the case (all threads).
#include "wakesweep/model/aerodynamics.hpp"
#include "wakesweep/model/simulation.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <string>
#include <vector>

using namespace wakesweep::model;

namespace {

const char* kind_name(KernelKind k) {
    switch (k) {
    case KernelKind::direct:
        return "direct";
    case KernelKind::reference:
        return "reference";
    case KernelKind::fmm:
        return "fmm";
    case KernelKind::automatic:
        return "auto";
    }
    return "?";
}

double clock_seconds(clockid_t id) {
    timespec t{};
    clock_gettime(id, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::vector<double> team_cpu_seconds(int threads) {
    std::vector<double> t(static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel num_threads(threads)
    t[static_cast<std::size_t>(omp_get_thread_num())] = clock_seconds(CLOCK_THREAD_CPUTIME_ID);
    return t;
}

// The wake of the time_step bench: a wavy sheet of n_wake vortices ending in a rolled-up
// starting vortex, plus the nascent vortex held at its circle point.
struct BenchWake {
    FlowParams flow;
    PlateKinematics kin;
    std::vector<double> x, z, g;
    cplx zeta_star;
    WakeEvaluator::Input in{};
};

void make_wake(BenchWake& w, std::size_t n_wake, KernelKind kind, int threads) {
    FlowParams& flow = w.flow;
    flow.chord = 1.0, flow.R = 0.25, flow.u_inf = 20.0;
    PlateKinematics& kin = w.kin;
    kin.alpha = 0.05, kin.alpha_dot = 0.8, kin.alpha_ddot = -3.0;
    const double step = flow.u_inf * 1e-3; // travel per step
    auto &x = w.x, &z = w.z, &g = w.g;
    const std::size_t n_spiral = n_wake / 10;
    for (std::size_t j = 0; j < n_wake; ++j) {
        if (j < n_wake - n_spiral) { // newest first: the sheet next to the trailing edge
            const double s = 0.52 + step * static_cast<double>(j);
            x.push_back(s), z.push_back(0.02 * std::sin(0.4 * s));
            g.push_back(2e-3 * std::cos(0.4 * s));
        } else { // the starting vortex, rolled up at the far end
            const double u =
                static_cast<double>(j - (n_wake - n_spiral)) / static_cast<double>(n_spiral);
            const double th = 25.0 * std::sqrt(u), r = 0.6 * (1.0 - u) + 0.01;
            x.push_back(0.52 + step * static_cast<double>(n_wake - n_spiral) + r * std::cos(th));
            z.push_back(r * std::sin(th));
            g.push_back(-0.01);
        }
    }
    w.zeta_star = cplx(flow.R * 1.05, 0.0);
    const cplx xs = kin.map(flow).to_physical(w.zeta_star);
    x.push_back(xs.real()), z.push_back(xs.imag()), g.push_back(5e-3); // the nascent vortex
    WakeEvaluator::Input& in = w.in;
    in.x = x.data(), in.z = z.data(), in.gamma = g.data();
    in.n = n_wake + 1, in.n_moving = n_wake, in.fixed_zeta = &w.zeta_star;
    in.kernel.kind = kind;
    in.kernel.threads = threads;
    in.kernel.fmm_tolerance = 1e-10;
}

// One wake evaluation (both Cauchy sums, velocities, load coefficients) of n_wake vortices.
void bench_wake_eval(benchmark::State& state, KernelKind kind, std::size_t n_wake, int threads) {
    BenchWake w;
    make_wake(w, n_wake, kind, threads);
    WakeEvaluator ev(n_wake + 1);
    double best = 1e300, best_cpu = 1e300, sink = 0;
    for (auto _ : state) {
        const std::vector<double> c0 = team_cpu_seconds(threads);
        const auto t0 = std::chrono::steady_clock::now();
        ev.evaluate(w.flow, w.kin, w.in);
        const double dt =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::vector<double> c1 = team_cpu_seconds(threads);
        double cpu = 0;
        for (std::size_t k = 0; k < c0.size(); ++k) cpu = std::max(cpu, c1[k] - c0[k]);
        sink += ev.coefficients().c_plus.real();
        state.SetIterationTime(dt);
        best = std::min(best, dt);
        best_cpu = std::min(best_cpu, cpu);
    }
    benchmark::DoNotOptimize(sink);
    state.counters["eval_seconds"] = best;
    state.counters["eval_cpu_seconds"] = best_cpu;
    state.counters["vortices"] = static_cast<double>(n_wake);
}

void bench_time_step(benchmark::State& state, KernelKind kind, int threads) {
    constexpr std::size_t n_wake = 3000;
    BenchWake w;
    make_wake(w, n_wake, kind, threads);
    const FlowParams& flow = w.flow;
    const PlateKinematics& kin = w.kin;
    const WakeEvaluator::Input& in = w.in;
    WakeEvaluator ev(n_wake + 1);
    double best = 1e300, best_cpu = 1e300, sink = 0;
    for (auto _ : state) {
        const std::vector<double> c0 = team_cpu_seconds(threads);
        const auto t0 = std::chrono::steady_clock::now();
        for (int stage = 0; stage < 4; ++stage) {
            ev.evaluate(flow, kin, in);
            sink += closed_form_loads(flow, kin, ev.coefficients()).Fn;
        }
        const double dt =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::vector<double> c1 = team_cpu_seconds(threads);
        double cpu = 0;
        for (std::size_t k = 0; k < c0.size(); ++k) cpu = std::max(cpu, c1[k] - c0[k]);
        state.SetIterationTime(dt);
        best = std::min(best, dt);
        best_cpu = std::min(best_cpu, cpu);
    }
    benchmark::DoNotOptimize(sink);
    state.counters["step_seconds"] = best;
    state.counters["step_cpu_seconds"] = best_cpu;
    state.counters["vortices"] = static_cast<double>(n_wake);
}

struct Timing final : Observer {
    std::vector<double> wall; // at each history sample
    std::size_t n = 0;
    void history(const HistorySample& s) override {
        wall.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
                .count());
        n = static_cast<std::size_t>(s.n_vortices);
    }
    void wake(const WakeSnapshot&) override {}
};

// Runs `spec` once per benchmark iteration: counters case_seconds and case_cpu_seconds (best
// wall and CPU time of a whole run), vortices (at the end) and, with `step_counter`, the best
// median wall time of the last 100 steps under that name.
void time_runs(benchmark::State& state, const CaseSpec& spec, const char* step_counter = nullptr) {
    double best = 1e300, best_step = 1e300, best_cpu = 1e300;
    std::size_t vortices = 0;
    for (auto _ : state) {
        Timing obs;
        const double c0 = clock_seconds(CLOCK_PROCESS_CPUTIME_ID);
        const auto t0 = std::chrono::steady_clock::now();
        Simulation sim(spec);
        sim.run(obs);
        const double dt =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        state.SetIterationTime(dt);
        best = std::min(best, dt);
        best_cpu = std::min(best_cpu, clock_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
        std::vector<double> last;
        for (std::size_t k = std::max<std::size_t>(obs.wall.size(), 101) - 100; k < obs.wall.size();
             ++k)
            last.push_back(obs.wall[k] - obs.wall[k - 1]);
        std::sort(last.begin(), last.end());
        const double median = last.empty() ? 0.0 : last[last.size() / 2];
        if (median < best_step) best_step = median;
        vortices = obs.n;
    }
    state.counters["case_seconds"] = best;
    state.counters["case_cpu_seconds"] = best_cpu;
    if (step_counter != nullptr) state.counters[step_counter] = best_step;
    state.counters["vortices"] = static_cast<double>(vortices);
}

void bench_long_case(benchmark::State& state, KernelKind kind, int threads) {
    CaseSpec spec;
    spec.flow.u_inf = 20.0;
    spec.motion.initial.alpha_deg = 2.0;
    spec.motion.pitch = {2.0, 3.0, 0.0};
    spec.solver.dt = 1e-3;
    spec.solver.t_end = 3.0;
    spec.solver.kernel = kind;
    spec.solver.fmm_tolerance = 1e-10;
    spec.solver.threads = threads;
    spec.output.wake_every = 0;
    time_runs(state, spec, "step_seconds_at_3000");
}

// A long aeroelastic record: the paper's section (sigma 0.1, mu 0.05, f_z 2.5 Hz, f_alpha
// 5 Hz) about alpha_e = 0 at 23 m/s (just below its flutter speed), 0.5 deg pitch
// perturbation, dt = 2 ms, kernel auto, far wake at `distance` chords (0 = full wake).
void bench_long_record(benchmark::State& state, double t_end, double distance,
                       int skip = FarWakeSpec{}.skip, int max_vortices = 0) {
    CaseSpec spec;
    spec.section.sigma = 0.1, spec.section.mu = 0.05;
    spec.section.f_x_hz = 12.5, spec.section.f_z_hz = 2.5, spec.section.f_alpha_hz = 5.0;
    spec.section.equilibrium.alpha_deg = 0.0;
    spec.flow.u_inf = 23.0;
    spec.motion.type = MotionType::aeroelastic;
    spec.motion.free = {true, true, true};
    spec.motion.initial.alpha_deg = 0.5;
    spec.solver.dt = 2e-3;
    spec.solver.t_end = t_end;
    spec.solver.kernel = KernelKind::automatic;
    spec.solver.threads = 1;
    spec.solver.far_wake.distance = distance;
    spec.solver.far_wake.skip = skip;
    spec.solver.far_wake.max_vortices = max_vortices;
    spec.output.wake_every = 0;
    time_runs(state, spec);
}

const int k_registered = [] {
    for (const double distance : {0.0, 5.0, 10.0})
        for (const double t_end : {3.0, 10.0, 20.0}) {
            const std::string name = "long_record/" + std::to_string(static_cast<int>(t_end)) +
                                     "s/far_wake_" + std::to_string(static_cast<int>(distance)) +
                                     "/1";
            benchmark::RegisterBenchmark(
                name.c_str(), [=](benchmark::State& s) { bench_long_record(s, t_end, distance); })
                ->UseManualTime()
                ->Unit(benchmark::kSecond)
                ->Iterations(1);
        }
    for (const double t_end : {3.0, 10.0, 20.0}) {
        const std::string name =
            "long_record/" + std::to_string(static_cast<int>(t_end)) + "s/far_wake_5_skip0/1";
        benchmark::RegisterBenchmark(
            name.c_str(), [=](benchmark::State& s) { bench_long_record(s, t_end, 5.0, 0); })
            ->UseManualTime()
            ->Unit(benchmark::kSecond)
            ->Iterations(1);
        const std::string budget =
            "long_record/" + std::to_string(static_cast<int>(t_end)) + "s/far_wake_3_budget160/1";
        benchmark::RegisterBenchmark(
            budget.c_str(),
            [=](benchmark::State& s) { bench_long_record(s, t_end, 3.0, FarWakeSpec{}.skip, 160); })
            ->UseManualTime()
            ->Unit(benchmark::kSecond)
            ->Iterations(1);
    }
    for (const KernelKind kind : {KernelKind::direct, KernelKind::fmm})
        for (const std::size_t n : {1000, 1500, 2000, 3000, 5000, 10000})
            for (const int threads : {1, 2}) {
                const std::string name = std::string("wake_eval/") + kind_name(kind) + "/" +
                                         std::to_string(n) + "/" + std::to_string(threads);
                benchmark::RegisterBenchmark(
                    name.c_str(),
                    [=](benchmark::State& s) { bench_wake_eval(s, kind, n, threads); })
                    ->UseManualTime()
                    ->Unit(benchmark::kMillisecond)
                    ->Iterations(n > 3000 ? 10 : 40);
            }
    for (const KernelKind kind : {KernelKind::direct, KernelKind::fmm, KernelKind::automatic})
        for (const int threads : {1, 2}) {
            const std::string tail =
                std::string(kind_name(kind)) + "/3000/" + std::to_string(threads);
            benchmark::RegisterBenchmark(
                ("time_step/" + tail).c_str(),
                [=](benchmark::State& s) { bench_time_step(s, kind, threads); })
                ->UseManualTime()
                ->Unit(benchmark::kMillisecond)
                ->Iterations(20);
            benchmark::RegisterBenchmark(
                ("long_case/" + tail).c_str(),
                [=](benchmark::State& s) { bench_long_case(s, kind, threads); })
                ->UseManualTime()
                ->Unit(benchmark::kSecond)
                ->Iterations(1);
        }
    return 0;
}();

} // namespace
