#include "wakesweep/model/vortex_sums.hpp"

#include "wakesweep/model/fmm.hpp"

#include "kernel_targets.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <omp.h>
#include <string_view>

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

// Sources are streamed in blocks that stay in L1 (3 x 8 KiB) while a tile of targets is summed
// over them, k_group targets sharing every source load (register blocking). Without the tile a
// target group would fetch all sources from L3 or memory: at N >= 1e5 (4.8 MB of sources) the
// sum then fell by 10-20 % on the development machine, more on two cores sharing L3 bandwidth.
// The divider bounds the loop (one division per pair): with four targets the FMA ports and the
// divider are nearly balanced (docs/performance.md).
constexpr std::size_t k_source_block = 1024;
constexpr std::size_t k_group = 4;
constexpr std::size_t k_tile_max = 256;

// The divisor of a pair: r2 + 1e-300, as in the plain loop the kernel is measured against.
// A coincident pair (r2 == 0) has dr = di = 0 exactly, so its term q dr, q di is zero without
// a select (for |gamma| < 1e8, below which g / 1e-300 is finite); the division is
// unconditional, which GCC vectorises without AVX-512 masks (a conditional
// `r2 > 0 ? g / r2 : 0` left the AVX2 and baseline builds scalar). For r2 > 1e-284 (distances
// above 1e-142) the sum is r2 itself, so the quotient is bit for bit g / r2.
WAKESWEEP_INLINE double safe(double r2) {
    return r2 + 1e-300;
}

// Sum over sources [0, ns) for the k_group targets at tr, ti, added to acc_re, acc_im.
WAKESWEEP_INLINE void block_group(const double* __restrict tr, const double* __restrict ti,
                                  const double* __restrict sr, const double* __restrict si,
                                  const double* __restrict g, std::size_t ns,
                                  double* __restrict acc_re, double* __restrict acc_im) {
    double ar0 = 0, ai0 = 0, ar1 = 0, ai1 = 0, ar2 = 0, ai2 = 0, ar3 = 0, ai3 = 0;
    const double t0r = tr[0], t0i = ti[0], t1r = tr[1], t1i = ti[1];
    const double t2r = tr[2], t2i = ti[2], t3r = tr[3], t3i = ti[3];
#pragma omp simd reduction(+ : ar0, ai0, ar1, ai1, ar2, ai2, ar3, ai3)
    for (std::size_t j = 0; j < ns; ++j) {
        const double xr = sr[j], xi = si[j], gj = g[j];
        double dr = t0r - xr, di = t0i - xi, r2 = dr * dr + di * di;
        double q = gj / safe(r2);
        ar0 += q * dr;
        ai0 -= q * di;
        dr = t1r - xr, di = t1i - xi, r2 = dr * dr + di * di;
        q = gj / safe(r2);
        ar1 += q * dr;
        ai1 -= q * di;
        dr = t2r - xr, di = t2i - xi, r2 = dr * dr + di * di;
        q = gj / safe(r2);
        ar2 += q * dr;
        ai2 -= q * di;
        dr = t3r - xr, di = t3i - xi, r2 = dr * dr + di * di;
        q = gj / safe(r2);
        ar3 += q * dr;
        ai3 -= q * di;
    }
    acc_re[0] += ar0, acc_im[0] += ai0, acc_re[1] += ar1, acc_im[1] += ai1;
    acc_re[2] += ar2, acc_im[2] += ai2, acc_re[3] += ar3, acc_im[3] += ai3;
}

WAKESWEEP_INLINE void block_single(double tr, double ti, const double* __restrict sr,
                                   const double* __restrict si, const double* __restrict g,
                                   std::size_t ns, double* __restrict acc_re,
                                   double* __restrict acc_im) {
    double ar = 0, ai = 0;
#pragma omp simd reduction(+ : ar, ai)
    for (std::size_t j = 0; j < ns; ++j) {
        const double dr = tr - sr[j], di = ti - si[j], r2 = dr * dr + di * di;
        const double q = g[j] / safe(r2);
        ar += q * dr;
        ai -= q * di;
    }
    *acc_re += ar, *acc_im += ai;
}

WAKESWEEP_INLINE void tile_sum_body(const double* tr, const double* ti, std::size_t nt,
                                    const double* sr, const double* si, const double* g,
                                    std::size_t ns, double* acc_re, double* acc_im) {
    const std::size_t groups = nt / k_group;
    for (std::size_t j0 = 0; j0 < ns; j0 += k_source_block) {
        const std::size_t nb = std::min(k_source_block, ns - j0);
        for (std::size_t k = 0; k < groups; ++k) {
            const std::size_t i = k * k_group;
            block_group(tr + i, ti + i, sr + j0, si + j0, g + j0, nb, acc_re + i, acc_im + i);
        }
        for (std::size_t i = groups * k_group; i < nt; ++i)
            block_single(tr[i], ti[i], sr + j0, si + j0, g + j0, nb, acc_re + i, acc_im + i);
    }
}

using TileFn = void (*)(const double*, const double*, std::size_t, const double*, const double*,
                        const double*, std::size_t, double*, double*);

void tile_sum_v0(const double* tr, const double* ti, std::size_t nt, const double* sr,
                 const double* si, const double* g, std::size_t ns, double* acc_re,
                 double* acc_im) {
    tile_sum_body(tr, ti, nt, sr, si, g, ns, acc_re, acc_im);
}
WAKESWEEP_TARGET_V3
void tile_sum_v3(const double* tr, const double* ti, std::size_t nt, const double* sr,
                 const double* si, const double* g, std::size_t ns, double* acc_re,
                 double* acc_im) {
    tile_sum_body(tr, ti, nt, sr, si, g, ns, acc_re, acc_im);
}
WAKESWEEP_TARGET_V4
void tile_sum_v4(const double* tr, const double* ti, std::size_t nt, const double* sr,
                 const double* si, const double* g, std::size_t ns, double* acc_re,
                 double* acc_im) {
    tile_sum_body(tr, ti, nt, sr, si, g, ns, acc_re, acc_im);
}

// A tile of nt targets against all sources, block by block. Each target sees the blocks in
// source order and, inside a block, the same SIMD reduction whatever tile it sits in (tiles
// start at multiples of k_group): the sums do not depend on the tiling or the thread count.
void tile_sum(const double* tr, const double* ti, std::size_t nt, const double* sr,
              const double* si, const double* g, std::size_t ns, double* acc_re, double* acc_im) {
    static const TileFn fn[3] = {tile_sum_v0, tile_sum_v3, tile_sum_v4};
    fn[static_cast<int>(kernel_isa())](tr, ti, nt, sr, si, g, ns, acc_re, acc_im);
}

// ---- The FMM near field: targets in lanes (cauchy_sum_ranges_accumulate). ----

// One group of G targets (G / W registers of W lanes) from i0, m <= G of them real: the lanes
// past them repeat the last target (their results are dropped).
template <std::size_t W, std::size_t G>
WAKESWEEP_INLINE void ranges_group(const double* __restrict tx, const double* __restrict ty,
                                   std::size_t i0, std::size_t m, const double* __restrict sx,
                                   const double* __restrict sy, const double* __restrict g,
                                   const std::uint32_t* __restrict ranges, std::size_t nr,
                                   double* __restrict acc_re, double* __restrict acc_im) {
    using V = typename detail::VecOf<W>::type;
    constexpr std::size_t NV = G / W;
    double bx[G], by[G];
    for (std::size_t l = 0; l < G; ++l) {
        const std::size_t i = i0 + std::min(l, m - 1);
        bx[l] = tx[i], by[l] = ty[i];
    }
    V x[NV], y[NV], ar[NV], ai[NV];
    for (std::size_t v = 0; v < NV; ++v) {
        std::memcpy(&x[v], bx + v * W, sizeof(V)), std::memcpy(&y[v], by + v * W, sizeof(V));
        ar[v] = V{} * 0.0, ai[v] = V{} * 0.0;
    }
    for (std::size_t k = 0; k < nr; ++k) {
        for (std::size_t j = ranges[2 * k]; j < ranges[2 * k + 1]; ++j) {
            const double xs = sx[j], ys = sy[j], gj = g[j];
            for (std::size_t v = 0; v < NV; ++v) {
                const V dr = x[v] - xs, di = y[v] - ys;
                const V q = gj / (dr * dr + di * di + 1e-300); // safe(r2), as tile_sum
                ar[v] += q * dr;
                ai[v] -= q * di;
            }
        }
    }
    double orr[G], oi[G];
    for (std::size_t v = 0; v < NV; ++v)
        std::memcpy(orr + v * W, &ar[v], sizeof(V)), std::memcpy(oi + v * W, &ai[v], sizeof(V));
    for (std::size_t l = 0; l < m; ++l) acc_re[i0 + l] += orr[l], acc_im[i0 + l] += oi[l];
}

// Groups of G targets (several independent divisions per source keep the divider busy), the
// rest one register of W at a time (so a leaf pads fewer than W lanes).
template <std::size_t W, std::size_t G>
WAKESWEEP_INLINE void ranges_body(const double* tx, const double* ty, std::size_t nt,
                                  const double* sx, const double* sy, const double* g,
                                  const std::uint32_t* ranges, std::size_t nr, double* acc_re,
                                  double* acc_im) {
    std::size_t i0 = 0;
    for (; i0 + G <= nt; i0 += G)
        ranges_group<W, G>(tx, ty, i0, G, sx, sy, g, ranges, nr, acc_re, acc_im);
    for (; i0 < nt; i0 += W)
        ranges_group<W, W>(tx, ty, i0, std::min(W, nt - i0), sx, sy, g, ranges, nr, acc_re, acc_im);
}

using RangesFn = void (*)(const double*, const double*, std::size_t, const double*, const double*,
                          const double*, const std::uint32_t*, std::size_t, double*, double*);

#define WS_RANGES_FN(suffix, attr, W, G)                                                           \
    attr void ranges_##suffix(const double* tx, const double* ty, std::size_t nt,                  \
                              const double* sx, const double* sy, const double* g,                 \
                              const std::uint32_t* ranges, std::size_t nr, double* acc_re,         \
                              double* acc_im) {                                                    \
        ranges_body<W, G>(tx, ty, nt, sx, sy, g, ranges, nr, acc_re, acc_im);                      \
    }
WS_RANGES_FN(v0, , 2, 8)
WS_RANGES_FN(v3, WAKESWEEP_TARGET_V3, 4, 8)
WS_RANGES_FN(v4, WAKESWEEP_TARGET_V4, 8, 16)
#undef WS_RANGES_FN

// What the processor runs (the tests the target_clones resolver made before).
KernelIsa best_isa() {
#if defined(WAKESWEEP_X86_ISAS)
#if defined(WAKESWEEP_HAVE_V4)
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl"))
        return KernelIsa::x86_64_v4;
#endif
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
        __builtin_cpu_supports("bmi2"))
        return KernelIsa::x86_64_v3;
#endif
    return KernelIsa::baseline;
}

KernelIsa choose_isa() {
    const KernelIsa best = best_isa();
    const char* env = std::getenv("WAKESWEEP_ISA");
    if (env == nullptr || *env == '\0') return best;
    const std::string_view v(env);
    KernelIsa want = best;
    if (v == "default" || v == "baseline")
        want = KernelIsa::baseline;
    else if (v == "x86-64-v3")
        want = KernelIsa::x86_64_v3;
    else if (v == "x86-64-v4")
        want = KernelIsa::x86_64_v4;
    // A build the processor cannot run is never chosen: the best one below it is.
    return std::min(want, best);
}

} // namespace

KernelIsa kernel_isa() {
    static const KernelIsa isa = choose_isa();
    return isa;
}

const char* kernel_isa_name(KernelIsa isa) {
    switch (isa) {
    case KernelIsa::x86_64_v4:
        return "x86-64-v4 (AVX-512)";
    case KernelIsa::x86_64_v3:
        return "x86-64-v3 (AVX2)";
    case KernelIsa::baseline:
        break;
    }
    return "baseline";
}

const char* cauchy_sum_isa() {
    return kernel_isa_name(kernel_isa());
}

void cauchy_sum_ranges_accumulate(PointsView targets, const double* src_re, const double* src_im,
                                  const double* gamma, const std::uint32_t* ranges,
                                  std::size_t n_ranges, double* acc_re, double* acc_im) {
    if (targets.n == 0 || n_ranges == 0) return;
    static const RangesFn fn[3] = {ranges_v0, ranges_v3, ranges_v4};
    fn[static_cast<int>(kernel_isa())](targets.re, targets.im, targets.n, src_re, src_im, gamma,
                                       ranges, n_ranges, acc_re, acc_im);
}

void cauchy_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                double* out_im, const KernelOptions& options) {
    const std::size_t nt = targets.n, ns = sources.n;
    if (nt == 0) return;
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    // A parallel region costs a few microseconds on idle cores: from 5e5 pairs (80 us of work)
    // on two threads are faster (N = 1000: 6.5 -> 12.5 G pairs/s). On cores shared with other
    // work every region may wait for a descheduled thread: run such cases with threads: 1.
    const bool parallel = threads > 1 && nt * ns >= 500000;
    // Tiles are multiples of k_group; smaller ones when there are few targets, so that every
    // thread gets several. The tile size changes nothing in the results (see tile_sum).
    const std::size_t want =
        (nt + 4 * static_cast<std::size_t>(threads) - 1) / (4 * static_cast<std::size_t>(threads));
    const std::size_t tile =
        std::clamp((want + k_group - 1) / k_group * k_group, k_group, k_tile_max);
    const std::size_t tiles = (nt + tile - 1) / tile;
    // Dynamic: on cores shared with other work a descheduled thread then holds one tile, not
    // half of them.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (parallel)
    for (std::size_t t = 0; t < tiles; ++t) {
        double acc_re[k_tile_max], acc_im[k_tile_max];
        const std::size_t i0 = t * tile, n = std::min(tile, nt - i0);
        std::fill_n(acc_re, n, 0.0);
        std::fill_n(acc_im, n, 0.0);
        tile_sum(targets.re + i0, targets.im + i0, n, sources.re, sources.im, gamma, ns, acc_re,
                 acc_im);
        std::copy_n(acc_re, n, out_re + i0);
        std::copy_n(acc_im, n, out_im + i0);
    }
}

bool fmm_preferred(std::size_t n_targets, std::size_t n_sources) {
    // Direct: n_t n_s / 6.3e9 s on a core; FMM: about c (n_t + n_s) s. The FMM wins when
    // h = n_t n_s / (n_t + n_s) passes the crossover, measured for the model's wake
    // evaluations (n vortices: h = 2n/3 and n/2 for its two sums) on one core: the FMM is
    // faster from n ~ 1100 vortices (h ~ 700) on, 1.9x at 3000, 4.9x at 1e4. Both costs
    // scale alike with threads, so the rule depends on the sizes only (docs/performance.md).
    constexpr double k_crossover = 1000.0;
    if (n_targets == 0 || n_sources == 0) return false;
    const double nt = static_cast<double>(n_targets), ns = static_cast<double>(n_sources);
    return nt * ns / (nt + ns) >= k_crossover;
}

void vortex_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                double* out_im, const KernelOptions& options) {
    KernelKind kind = options.kind;
    if (kind == KernelKind::automatic)
        kind = fmm_preferred(targets.n, sources.n) ? KernelKind::fmm : KernelKind::direct;
    switch (kind) {
    case KernelKind::reference:
        cauchy_sum_reference(targets, sources, gamma, out_re, out_im);
        return;
    case KernelKind::fmm: {
        FmmOptions fo;
        fo.tolerance = options.fmm_tolerance;
        fo.threads = options.threads;
        fmm_cauchy_sum(targets, sources, gamma, out_re, out_im, fo, options.fmm_workspace);
        return;
    }
    case KernelKind::direct:
    case KernelKind::automatic:
        break;
    }
    cauchy_sum(targets, sources, gamma, out_re, out_im, options);
}

} // namespace wakesweep::model
