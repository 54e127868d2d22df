// Benchmarks of what a study adds to every case besides the simulation (goals: each well
// under the 0.1 s a short case takes, so a study of thousands stays dominated by the physics):
//   linear_results              linear theory of one case (p method roots at u, flutter,
//                               divergence): written into every aeroelastic case file
//   flutter_pk                  p-k flutter of one section: the flutter index, per point
//   fit_damped_modes/<samples>  matrix-pencil fit of a two-mode damped signal with noise
//   compute_metrics/<samples>   every per-case metric of an aeroelastic record (steady values,
//                               modes of each DOF, the least-damped response of the flutter
//                               search)
#include "wakesweep/model/flutter.hpp"
#include "wakesweep/study/metrics.hpp"
#include "wakesweep/study/signal_analysis.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

using namespace wakesweep;

namespace {

model::CaseSpec paper_section(double u) {
    model::CaseSpec c;
    c.flow.u_inf = u;
    c.motion.type = model::MotionType::aeroelastic;
    c.section.equilibrium.alpha_deg = 0.0;
    return c;
}

// Two damped modes (plunge-like 2.4 Hz decaying fast, pitch-like 3.6 Hz slowly), an offset and
// deterministic noise at 1e-4 of the amplitude.
std::vector<double> signal(std::size_t n, double dt) {
    std::vector<double> y(n);
    std::uint64_t state = 12345;
    for (std::size_t i = 0; i < n; ++i) {
        const double t = dt * static_cast<double>(i);
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        const double noise = static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5;
        y[i] = 0.01 + std::exp(-8.0 * t) * std::cos(2 * M_PI * 2.4 * t) +
               0.5 * std::exp(-0.28 * t) * std::cos(2 * M_PI * 3.6 * t + 0.3) + 1e-4 * noise;
    }
    return y;
}

void bench_linear_results(benchmark::State& state) {
    const model::CaseSpec c = paper_section(20.0);
    for (auto _ : state) benchmark::DoNotOptimize(model::linear_results(c));
}

void bench_flutter_pk(benchmark::State& state) {
    const model::TypicalSection s = model::typical_section(paper_section(20.0));
    for (auto _ : state) benchmark::DoNotOptimize(model::flutter_pk(s));
}

void bench_fit(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const double dt = 3.0 / static_cast<double>(n);
    const std::vector<double> y = signal(n, dt);
    for (auto _ : state)
        benchmark::DoNotOptimize(study::fit_damped_modes(study::UniformSignal{0.0, dt, y}));
    state.counters["samples"] = static_cast<double>(n);
}

void bench_metrics(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const double dt = 3.0 / static_cast<double>(n);
    study::Histories h;
    h.alpha = signal(n, dt);
    for (std::size_t i = 0; i < n; ++i) {
        h.time.push_back(dt * static_cast<double>(i));
        h.Hz.push_back(0.3 * h.alpha[i]);
        h.Hx.push_back(1e-6 * std::cos(2 * M_PI * 12.5 * h.time.back()));
    }
    const model::CaseSpec c = paper_section(22.9);
    const model::LinearReference linear = *model::linear_reference(c);
    for (auto _ : state) benchmark::DoNotOptimize(study::compute_metrics(c, h, linear));
}

const int k_registered = [] {
    benchmark::RegisterBenchmark("linear_results", bench_linear_results)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("flutter_pk", bench_flutter_pk)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("fit_damped_modes", bench_fit)
        ->Arg(1500)
        ->Arg(20000)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("compute_metrics", bench_metrics)
        ->Arg(1500)
        ->Arg(4000)
        ->Unit(benchmark::kMillisecond);
    return 0;
}();

} // namespace
