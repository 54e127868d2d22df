// Benchmarks of the Cauchy sum out(t_i) = sum_j gamma_j / (t_i - s_j) (vortex_sums.hpp):
//   vortex_sum/<kind>/<N>/<threads>        N sources uniform in a square, targets = sources
//   vortex_sum_wake/<kind>/<N>/<threads>   N sources on a rolled-up spiral and a wavy sheet
//   vortex_sum_plain/<N>/1                 the plain omp-simd loop of the same ISA (baseline)
//   vortex_sum_tol/<set>/<e>/1             FMM at N = 1e5, tolerance 10^-e (e = 4 ... 14), set =
//                                          uniform, wake or clustered (nested Gaussian clusters)
//   wake_sums/<N>/1                        wake_sums (wake_sums.hpp: both sums of a wake
//                                          evaluation) in the circle plane, N = 64 ... 1000 (the
//                                          counts of far-wake cases), the wake of wake_eval
//                                          (bench_case.cpp) mapped to the circle plane
// Every row runs the build of kernel_isa(): WAKESWEEP_ISA=default|x86-64-v3|x86-64-v4 forces
// one (vortex_sums.hpp), and the context line vortex_sum_isa names it.
// kind = direct or fmm (tolerance 1e-10), N = 1e3 ... 1e6, threads = 1, 2.
// The direct sum at N > 3e4 is timed on an evenly strided subset of 1e9 / N targets (all N
// sources; 0.16 s per call, so that the best of ten or more calls finds a quiet moment on the
// shared cores); the pairs counted are those computed.
//
// Counters (from the best of the iterations: the cores are shared with other work, so the
// best time is the one least disturbed; the time column is the mean):
//   pairs_per_second   n_targets * n_sources / time (for the FMM: the direct sum it replaces)
//   cpu_pairs_per_second  the same over the largest CPU time of the team's threads (busy or
//                      spinning): the wall time the call would take if its threads never
//                      waited for a core, which on a loaded machine the wall time also counts
//   us_per_point       time / n_targets [us]
//   max_rel_error      max over 256 sampled targets of |out - reference| / sum_j |terms_j|
//                      (the measure of fmm_tolerance and of the 1e-12 kernel test)
//   max_pointwise_error  max over the sample of |out - reference| / |reference|
//   rel_l2_error       ||out - reference||_2 / ||reference||_2 over the sample
//   terms, m2l_per_target, near_pairs_per_target   (FMM only)
//   sources_per_near_call  mean source count of the direct-kernel calls of the near field
//   build_fraction     time of the two tree builds (of the last call) / best time
#include "wakesweep/model/fmm.hpp"
#include "wakesweep/model/vortex_sums.hpp"
#include "wakesweep/model/wake_sums.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <ctime>
#include <map>
#include <random>
#include <string>
#include <vector>

using namespace wakesweep::model;

namespace {

struct Cloud {
    std::vector<double> re, im, g;
    PointsView view() const { return {re.data(), im.data(), re.size()}; }
};

Cloud uniform_cloud(std::size_t n) {
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Cloud c;
    for (std::size_t i = 0; i < n; ++i) {
        c.re.push_back(u(rng));
        c.im.push_back(u(rng));
        c.g.push_back(u(rng));
    }
    return c;
}

// A third of the points on the starting-vortex spiral, the rest on a wavy sheet of ten
// chords (circle-plane like; strengths of a shed sheet, with noise).
Cloud wake_cloud(std::size_t n) {
    std::mt19937_64 rng(54321);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Cloud c;
    const std::size_t ns = n / 3;
    for (std::size_t i = 0; i < n; ++i) {
        double x, y, g;
        if (i < ns) {
            const double s = static_cast<double>(i) / static_cast<double>(ns);
            const double th = 30.0 * std::sqrt(s), r = 0.01 + 0.4 * s;
            x = 8.0 + r * std::cos(th), y = 0.3 + r * std::sin(th), g = -0.02;
        } else {
            const double s = static_cast<double>(i - ns) / static_cast<double>(n - ns);
            x = 0.3 + 7.5 * s, y = 0.2 * std::sin(3.0 * x) * s, g = 0.01 * std::cos(3.0 * x);
        }
        c.re.push_back(x), c.im.push_back(y), c.g.push_back(g * (1.0 + 0.1 * u(rng)));
    }
    return c;
}

// Nested Gaussian clusters of widths 1 ... 1e-6 at different centres (as in test_fmm.cpp).
Cloud clustered_cloud(std::size_t n) {
    std::mt19937_64 rng(777);
    std::normal_distribution<double> nd(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Cloud c;
    for (std::size_t i = 0; i < n; ++i) {
        const int k = static_cast<int>(i % 7);
        const double w = std::pow(10.0, -static_cast<double>(k));
        const double cx = (k % 2 == 0 ? 1.0 : -1.0) * 0.3 * k, cy = 0.1 * k;
        c.re.push_back(cx + w * nd(rng)), c.im.push_back(cy + w * nd(rng)), c.g.push_back(u(rng));
    }
    return c;
}

// set: 0 uniform, 1 wake-like, 2 clustered
const Cloud& cloud(int set, std::size_t n) {
    static std::map<std::pair<int, std::size_t>, Cloud> cache;
    auto it = cache.find({set, n});
    if (it == cache.end())
        it = cache
                 .emplace(std::pair{set, n}, set == 2   ? clustered_cloud(n)
                                             : set == 1 ? wake_cloud(n)
                                                        : uniform_cloud(n))
                 .first;
    return it->second;
}

// Reference sums at 256 of the timed targets (timed target k is cloud point k * stride).
struct Reference {
    std::vector<std::size_t> pos; // into the timed targets
    std::vector<double> re, im, terms;
};

const Reference& reference(int wake, std::size_t n, std::size_t stride, std::size_t n_targets) {
    static std::map<std::tuple<int, std::size_t, std::size_t>, Reference> cache;
    auto it = cache.find({wake, n, stride});
    if (it != cache.end()) return it->second;
    const Cloud& c = cloud(wake, n);
    Reference r;
    const std::size_t step = std::max<std::size_t>(1, n_targets / 256);
    for (std::size_t k = 0; k < n_targets; k += step) {
        const std::size_t i = k * stride;
        double sr = 0, si = 0, t = 0;
        cauchy_sum_reference({c.re.data() + i, c.im.data() + i, 1}, c.view(), c.g.data(), &sr, &si);
        for (std::size_t j = 0; j < n; ++j) {
            const double dx = c.re[i] - c.re[j], dy = c.im[i] - c.im[j], r2 = dx * dx + dy * dy;
            if (r2 > 0) t += std::abs(c.g[j]) / std::sqrt(r2);
        }
        r.pos.push_back(k), r.re.push_back(sr), r.im.push_back(si), r.terms.push_back(t);
    }
    return cache.emplace(std::tuple{wake, n, stride}, std::move(r)).first->second;
}

void errors(benchmark::State& state, const Reference& ref, const std::vector<double>& out_re,
            const std::vector<double>& out_im) {
    double worst = 0, pointwise = 0, e2 = 0, r2 = 0;
    for (std::size_t k = 0; k < ref.pos.size(); ++k) {
        const std::size_t i = ref.pos[k];
        const double e = std::hypot(out_re[i] - ref.re[k], out_im[i] - ref.im[k]);
        const double m = std::hypot(ref.re[k], ref.im[k]);
        worst = std::max(worst, e / ref.terms[k]);
        if (m > 0) pointwise = std::max(pointwise, e / m);
        e2 += e * e, r2 += m * m;
    }
    state.counters["max_rel_error"] = worst;
    state.counters["max_pointwise_error"] = pointwise;
    state.counters["rel_l2_error"] = std::sqrt(e2 / r2);
}

double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU clocks of the threads of an OpenMP team of the given size (the pool's threads persist
// from region to region, so the kernel's team is this team).
std::vector<double> team_cpu_seconds(int threads) {
    std::vector<double> t(static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel num_threads(threads)
    t[static_cast<std::size_t>(omp_get_thread_num())] = thread_cpu_seconds();
    return t;
}

double largest_delta(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, b[k] - a[k]);
    return m;
}

void bench_sum(benchmark::State& state, int wake, bool fmm, std::size_t n, int threads,
               double tolerance = 1e-10) {
    const Cloud& c = cloud(wake, n);
    // The direct sum at large N: 1e9 pairs per call on a strided subset of targets.
    const std::size_t nt = fmm ? n : std::min<std::size_t>(n, 1'000'000'000ull / n);
    const std::size_t stride = n / nt;
    std::vector<double> tr(nt), ti(nt), out_re(nt), out_im(nt);
    for (std::size_t k = 0; k < nt; ++k) tr[k] = c.re[k * stride], ti[k] = c.im[k * stride];
    const Reference& ref = reference(wake, n, stride, nt);
    FmmWorkspace ws;
    FmmStats stats;
    FmmOptions fo;
    fo.tolerance = tolerance;
    fo.threads = threads;
    KernelOptions ko;
    ko.threads = threads;
    const PointsView targets{tr.data(), ti.data(), nt};
    double best = 1e300, best_cpu = 1e300;
    for (auto _ : state) {
        const std::vector<double> c0 = team_cpu_seconds(threads);
        const auto t0 = std::chrono::steady_clock::now();
        if (fmm) {
            fmm_cauchy_sum(targets, c.view(), c.g.data(), out_re.data(), out_im.data(), fo, &ws,
                           &stats);
        } else {
            cauchy_sum(targets, c.view(), c.g.data(), out_re.data(), out_im.data(), ko);
        }
        const double dt =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best_cpu = std::min(best_cpu, largest_delta(c0, team_cpu_seconds(threads)));
        state.SetIterationTime(dt);
        best = std::min(best, dt);
        benchmark::DoNotOptimize(out_re.data());
    }
    const double pairs = static_cast<double>(nt) * static_cast<double>(n);
    state.counters["pairs_per_second"] = pairs / best;
    state.counters["cpu_pairs_per_second"] = pairs / best_cpu;
    state.counters["cpu_us_per_point"] = best_cpu / static_cast<double>(nt) * 1e6;
    state.counters["us_per_point"] = best / static_cast<double>(nt) * 1e6;
    state.counters["best_seconds"] = best;
    errors(state, ref, out_re, out_im);
    if (fmm) {
        state.counters["terms"] = stats.order;
        state.counters["m2l_per_target"] =
            static_cast<double>(stats.m2l) / static_cast<double>(stats.target_nodes);
        state.counters["near_pairs_per_target"] =
            static_cast<double>(stats.near_pairs) / static_cast<double>(nt);
        state.counters["sources_per_near_call"] =
            static_cast<double>(stats.near_sources) /
            static_cast<double>(std::max<std::size_t>(stats.near_ranges, 1));
        state.counters["build_fraction"] = stats.build_time / best;
    }
}

// The baseline of the kernel rows (issue 11): the plain one-division-per-pair loop
//   out_i = sum_j g_j conj(d) / (|d|^2 + 1e-300)
// with `omp simd`, compiled for the same instruction set as the kernel in use (kernel_isa(),
// WAKESWEEP_ISA), one target at a time, no tiling.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define BENCH_V3 __attribute__((target("arch=x86-64-v3")))
#define BENCH_V4 __attribute__((target("arch=x86-64-v4")))
#else
#define BENCH_V3
#define BENCH_V4
#endif
#define BENCH_PLAIN_BODY                                                                           \
    for (std::size_t i = 0; i < nt; ++i) {                                                         \
        double ar = 0, ai = 0;                                                                     \
        const double xr = tr[i], xi = ti[i];                                                       \
        _Pragma("omp simd reduction(+ : ar, ai)") for (std::size_t j = 0; j < ns; ++j) {           \
            const double dx = xr - sr[j], dy = xi - si[j];                                         \
            const double q = g[j] / (dx * dx + dy * dy + 1e-300);                                  \
            ar += q * dx;                                                                          \
            ai -= q * dy;                                                                          \
        }                                                                                          \
        out_re[i] = ar, out_im[i] = ai;                                                            \
    }
#define BENCH_PLAIN_ARGS                                                                           \
    const double *__restrict tr, const double *__restrict ti, std::size_t nt,                      \
        const double *__restrict sr, const double *__restrict si, const double *__restrict g,      \
        std::size_t ns, double *__restrict out_re, double *__restrict out_im
void plain_v0(BENCH_PLAIN_ARGS){BENCH_PLAIN_BODY} BENCH_V3
    void plain_v3(BENCH_PLAIN_ARGS){BENCH_PLAIN_BODY} BENCH_V4 void plain_v4(BENCH_PLAIN_ARGS) {
    BENCH_PLAIN_BODY
}

void bench_plain(benchmark::State& state, std::size_t n) {
    const Cloud& c = cloud(false, n);
    std::vector<double> out_re(n), out_im(n);
    using Fn = void (*)(const double*, const double*, std::size_t, const double*, const double*,
                        const double*, std::size_t, double*, double*);
    const Fn fns[3] = {plain_v0, plain_v3, plain_v4};
    const Fn fn = fns[static_cast<int>(kernel_isa())];
    double best = 1e300;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        fn(c.re.data(), c.im.data(), n, c.re.data(), c.im.data(), c.g.data(), n, out_re.data(),
           out_im.data());
        const double dt =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        state.SetIterationTime(dt);
        best = std::min(best, dt);
        benchmark::DoNotOptimize(out_re.data());
    }
    state.counters["pairs_per_second"] = static_cast<double>(n) * static_cast<double>(n) / best;
    state.counters["best_seconds"] = best;
}

// The wake of wake_eval (bench_case.cpp: a wavy sheet from the trailing edge, 0.02 chords per
// vortex, its last tenth a rolled-up starting vortex, plus the nascent vortex) in the circle
// plane of the plate of chord 1 (R = 0.25): zeta = (x + sqrt(x - 2R) sqrt(x + 2R)) / 2, the
// branch outside |zeta| = R of the inverse of x = zeta + R^2 / zeta.
Cloud circle_wake(std::size_t n) {
    constexpr double R = 0.25, step = 0.02;
    Cloud c;
    const std::size_t n_wake = n - 1, n_spiral = n_wake / 10;
    auto push = [&](double x, double z, double g) {
        const std::complex<double> p(x, z);
        const std::complex<double> q = 0.5 * (p + std::sqrt(p - 2 * R) * std::sqrt(p + 2 * R));
        c.re.push_back(q.real()), c.im.push_back(q.imag()), c.g.push_back(g);
    };
    for (std::size_t j = 0; j < n_wake; ++j) {
        if (j < n_wake - n_spiral) {
            const double s = 0.52 + step * static_cast<double>(j);
            push(s, 0.02 * std::sin(0.4 * s), 2e-3 * std::cos(0.4 * s));
        } else {
            const double u =
                static_cast<double>(j - (n_wake - n_spiral)) / static_cast<double>(n_spiral);
            const double th = 25.0 * std::sqrt(u), r = 0.6 * (1.0 - u) + 0.01;
            push(0.52 + step * static_cast<double>(n_wake - n_spiral) + r * std::cos(th),
                 r * std::sin(th), -0.01);
        }
    }
    c.re.push_back(R * 1.05), c.im.push_back(0.0), c.g.push_back(5e-3); // the nascent vortex
    return c;
}

// wake_sums of circle_wake(n), one thread, its own workspace (reserved, as a Simulation does).
// max_rel_error: max over the vortices of |K - K_ref| / sum|terms of K| and the same for T.
void bench_wake_sums(benchmark::State& state, std::size_t n) {
    const Cloud c = circle_wake(n);
    constexpr double R = 0.25;
    std::vector<double> kr(n), ki(n), tr(n), ti(n);
    WakeSumsWorkspace ws;
    ws.reserve(n);
    double best = 1e300;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        wake_sums(c.view(), c.g.data(), R, kr.data(), ki.data(), tr.data(), ti.data(), 1, &ws);
        const double dt =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        state.SetIterationTime(dt);
        best = std::min(best, dt);
        benchmark::DoNotOptimize(kr.data());
    }
    std::vector<double> Kr(n), Ki(n), Tr(n), Ti(n);
    wake_sums_reference(c.view(), c.g.data(), R, Kr.data(), Ki.data(), Tr.data(), Ti.data());
    double err = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double m = R * R / (c.re[i] * c.re[i] + c.im[i] * c.im[i]);
        const double wr = m * c.re[i], wi = m * c.im[i];
        double sk = 0, st = 0;
        for (std::size_t j = 0; j < n; ++j) {
            const double mj = R * R / (c.re[j] * c.re[j] + c.im[j] * c.im[j]);
            const double d = std::hypot(c.re[i] - c.re[j], c.im[i] - c.im[j]);
            if (d > 0) sk += std::abs(c.g[j]) / d;
            sk += std::abs(c.g[j]) / std::hypot(c.re[i] - mj * c.re[j], c.im[i] - mj * c.im[j]);
            st += std::abs(c.g[j]) / std::hypot(wr - c.re[j], wi - c.im[j]);
        }
        err = std::max({err, std::abs(kr[i] - Kr[i]) / sk, std::abs(ki[i] - Ki[i]) / sk,
                        std::abs(tr[i] - Tr[i]) / st, std::abs(ti[i] - Ti[i]) / st});
    }
    state.counters["best_us"] = best * 1e6;
    state.counters["max_rel_error"] = err;
}

// Iterations so that a case takes about two seconds of kernel time (10 to 50).
benchmark::IterationCount iterations(bool fmm, std::size_t n, int threads) {
    const double pairs = fmm ? 0.0
                             : static_cast<double>(std::min<std::size_t>(n, 1'000'000'000ull / n)) *
                                   static_cast<double>(n);
    const double est = fmm ? static_cast<double>(n) * 0.6e-6 : pairs / 6.0e9;
    const double per = est / threads;
    return static_cast<benchmark::IterationCount>(std::clamp(2.0 / per, 10.0, 50.0));
}

const int k_registered = [] {
    const std::size_t sizes[] = {1000, 3000, 10000, 30000, 100000, 300000, 1000000};
    for (const bool wake : {false, true})
        for (const bool fmm : {false, true})
            for (const std::size_t n : sizes)
                for (const int threads : {1, 2}) {
                    if (wake && !fmm && n > 100000) continue; // the direct sum ignores geometry
                    const std::string name =
                        std::string(wake ? "vortex_sum_wake/" : "vortex_sum/") +
                        (fmm ? "fmm/" : "direct/") + std::to_string(n) + "/" +
                        std::to_string(threads);
                    benchmark::RegisterBenchmark(
                        name.c_str(),
                        [=](benchmark::State& s) { bench_sum(s, wake, fmm, n, threads); })
                        ->UseManualTime()
                        ->Unit(benchmark::kMillisecond)
                        ->Iterations(iterations(fmm, n, threads));
                }
    for (const std::size_t n : {1000, 3000, 10000})
        benchmark::RegisterBenchmark(("vortex_sum_plain/" + std::to_string(n) + "/1").c_str(),
                                     [=](benchmark::State& st) { bench_plain(st, n); })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond)
            ->Iterations(n > 3000 ? 10 : 30);
    for (const std::size_t n : {64, 100, 150, 200, 250, 300, 400, 500, 1000})
        benchmark::RegisterBenchmark(("wake_sums/" + std::to_string(n) + "/1").c_str(),
                                     [=](benchmark::State& st) { bench_wake_sums(st, n); })
            ->UseManualTime()
            ->Unit(benchmark::kMicrosecond)
            ->Iterations(n > 300 ? 2000 : 5000);
    const char* sets[] = {"uniform", "wake", "clustered"};
    for (int set = 0; set < 3; ++set)
        for (int e = 4; e <= 14; e += 2)
            benchmark::RegisterBenchmark(
                ("vortex_sum_tol/" + std::string(sets[set]) + "/" + std::to_string(e) + "/1")
                    .c_str(),
                [=](benchmark::State& s) {
                    bench_sum(s, set, true, 100000, 1, std::pow(10.0, -static_cast<double>(e)));
                })
                ->UseManualTime()
                ->Unit(benchmark::kMillisecond)
                ->Iterations(iterations(true, 100000, 1));
    return 0;
}();

} // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::AddCustomContext("vortex_sum_isa", cauchy_sum_isa());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
