#include "wakesweep/model/vortex_sums.hpp"

#include <algorithm>
#include <omp.h>

namespace wakesweep::model {

void cauchy_sum_reference(PointsView targets, PointsView sources, const double* gamma,
                          double* out_re, double* out_im) {
    for (std::size_t i = 0; i < targets.n; ++i) {
        double sr = 0.0, si = 0.0;
        for (std::size_t j = 0; j < sources.n; ++j) {
            const double dr = targets.re[i] - sources.re[j];
            const double di = targets.im[i] - sources.im[j];
            const double r2 = dr * dr + di * di;
            if (r2 == 0.0) continue;
            // gamma / d = gamma conj(d) / |d|^2
            sr += gamma[j] * dr / r2;
            si -= gamma[j] * di / r2;
        }
        out_re[i] = sr;
        out_im[i] = si;
    }
}

namespace {

// Sources are streamed in blocks that stay in L1 while a group of targets is summed over
// them; kTargets targets share every source load (register blocking).
constexpr std::size_t kSourceBlock = 1024;
constexpr std::size_t kTargets = 4;

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(WAKESWEEP_NO_CLONES)
#define WAKESWEEP_KERNEL_CLONES                                                                    \
    __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define WAKESWEEP_KERNEL_CLONES
#endif

// Sum over sources [j0, j1) for targets [i0, i0 + kTargets), accumulating into acc.
WAKESWEEP_KERNEL_CLONES
void block_group(const double* __restrict tr, const double* __restrict ti,
                 const double* __restrict sr, const double* __restrict si,
                 const double* __restrict g, std::size_t ns, double* __restrict acc) {
    double ar0 = 0, ai0 = 0, ar1 = 0, ai1 = 0, ar2 = 0, ai2 = 0, ar3 = 0, ai3 = 0;
    const double t0r = tr[0], t0i = ti[0], t1r = tr[1], t1i = ti[1];
    const double t2r = tr[2], t2i = ti[2], t3r = tr[3], t3i = ti[3];
#pragma omp simd reduction(+ : ar0, ai0, ar1, ai1, ar2, ai2, ar3, ai3)
    for (std::size_t j = 0; j < ns; ++j) {
        const double xr = sr[j], xi = si[j], gj = g[j];
        double dr = t0r - xr, di = t0i - xi, r2 = dr * dr + di * di;
        double q = r2 > 0.0 ? gj / r2 : 0.0;
        ar0 += q * dr;
        ai0 -= q * di;
        dr = t1r - xr, di = t1i - xi, r2 = dr * dr + di * di;
        q = r2 > 0.0 ? gj / r2 : 0.0;
        ar1 += q * dr;
        ai1 -= q * di;
        dr = t2r - xr, di = t2i - xi, r2 = dr * dr + di * di;
        q = r2 > 0.0 ? gj / r2 : 0.0;
        ar2 += q * dr;
        ai2 -= q * di;
        dr = t3r - xr, di = t3i - xi, r2 = dr * dr + di * di;
        q = r2 > 0.0 ? gj / r2 : 0.0;
        ar3 += q * dr;
        ai3 -= q * di;
    }
    acc[0] += ar0, acc[1] += ai0, acc[2] += ar1, acc[3] += ai1;
    acc[4] += ar2, acc[5] += ai2, acc[6] += ar3, acc[7] += ai3;
}

WAKESWEEP_KERNEL_CLONES
void block_single(double tr, double ti, const double* __restrict sr, const double* __restrict si,
                  const double* __restrict g, std::size_t ns, double* __restrict acc) {
    double ar = 0, ai = 0;
#pragma omp simd reduction(+ : ar, ai)
    for (std::size_t j = 0; j < ns; ++j) {
        const double dr = tr - sr[j], di = ti - si[j], r2 = dr * dr + di * di;
        const double q = r2 > 0.0 ? g[j] / r2 : 0.0;
        ar += q * dr;
        ai -= q * di;
    }
    acc[0] += ar, acc[1] += ai;
}

int isa_probe() {
#if defined(__GNUC__) && defined(__x86_64__)
    // The same tests the target_clones resolver makes.
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) return 2;
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return 1;
#endif
    return 0;
}

} // namespace

const char* cauchy_sum_isa() {
    switch (isa_probe()) {
    case 2:
        return "x86-64-v4 (AVX-512)";
    case 1:
        return "x86-64-v3 (AVX2)";
    default:
        return "baseline";
    }
}

void cauchy_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                double* out_im, const KernelOptions& options) {
    const std::size_t nt = targets.n, ns = sources.n;
    if (nt == 0) return;
    const std::size_t groups = nt / kTargets;
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    // A parallel region costs microseconds (more when the cores are shared with other cases):
    // below ~4e6 pairs (about 1.5 ms of work) one thread is faster.
    const bool parallel = threads > 1 && nt * ns > 4000000;
    // Each target group is owned by one thread and visits the source blocks in the same
    // order whatever the thread count: the sums are bit-identical for any schedule.
#pragma omp parallel for schedule(static) num_threads(threads) if (parallel)
    for (std::size_t gi = 0; gi < groups + (nt % kTargets); ++gi) {
        if (gi < groups) {
            const std::size_t i0 = gi * kTargets;
            double acc[2 * kTargets] = {0, 0, 0, 0, 0, 0, 0, 0};
            for (std::size_t j0 = 0; j0 < ns; j0 += kSourceBlock) {
                const std::size_t nb = std::min(kSourceBlock, ns - j0);
                block_group(targets.re + i0, targets.im + i0, sources.re + j0, sources.im + j0,
                            gamma + j0, nb, acc);
            }
            for (std::size_t k = 0; k < kTargets; ++k) {
                out_re[i0 + k] = acc[2 * k];
                out_im[i0 + k] = acc[2 * k + 1];
            }
        } else {
            const std::size_t i = groups * kTargets + (gi - groups);
            double acc[2] = {0, 0};
            for (std::size_t j0 = 0; j0 < ns; j0 += kSourceBlock) {
                const std::size_t nb = std::min(kSourceBlock, ns - j0);
                block_single(targets.re[i], targets.im[i], sources.re + j0, sources.im + j0,
                             gamma + j0, nb, acc);
            }
            out_re[i] = acc[0];
            out_im[i] = acc[1];
        }
    }
}

} // namespace wakesweep::model
