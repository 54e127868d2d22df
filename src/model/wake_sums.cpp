#include "wakesweep/model/wake_sums.hpp"

#include "kernel_targets.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <omp.h>

namespace wakesweep::model {

void wake_sums_reference(PointsView v, const double* gamma, double R, double* K_re, double* K_im,
                         double* T_re, double* T_im) {
    const std::size_t n = v.n;
    std::vector<double> sr(2 * n), si(2 * n), sg(2 * n), ir(n), ii(n);
    for (std::size_t j = 0; j < n; ++j) {
        const double m = R * R / (v.re[j] * v.re[j] + v.im[j] * v.im[j]); // R^2 / conj z = m z
        ir[j] = m * v.re[j], ii[j] = m * v.im[j];
        sr[j] = v.re[j], si[j] = v.im[j], sg[j] = gamma[j];
        sr[n + j] = ir[j], si[n + j] = ii[j], sg[n + j] = -gamma[j];
    }
    cauchy_sum_reference(v, {sr.data(), si.data(), 2 * n}, sg.data(), K_re, K_im);
    cauchy_sum_reference({ir.data(), ii.data(), n}, v, gamma, T_re, T_im);
}

bool wake_fmm_preferred(std::size_t n) {
    // Equal cost (wake_eval, one core, docs/performance.md) at about 2300 with AVX2, 4000 with
    // AVX-512 and 1250 with the baseline build; the rule is one for all (sizes only), set for
    // AVX2, the common instruction set of cluster nodes.
    constexpr std::size_t k_crossover = 2300;
    return n >= k_crossover;
}

std::size_t wake_sums_capacity(KernelKind kind, std::size_t n_max) {
    if (kind == KernelKind::direct) return n_max;
    if (kind != KernelKind::automatic) return 0;
    std::size_t n = n_max;
    while (n > 0 && wake_fmm_preferred(n)) --n;
    return n;
}

namespace {

// ---- The vortex-vortex part V ((V) of the header): symmetric pairs in blocks. ----

// Per-vortex arrays of a block, each k_block long: x, y, G.
enum : std::size_t { s_x, s_y, s_g, s_count };
// Accumulated parts of a vortex, each k_block long: V = sum G_k conj(d) / |d|^2.
enum : std::size_t { a_vr, a_vi, a_count };

// Guard of the divisor against a coincident pair (|d|^2 = 0: i = j, or two vortices at one
// point): |d|^2 + 1e-300, so a = 1/|d|^2 is finite (it multiplies d = 0) and neither a select
// nor a max follows (GCC's AVX2 and baseline builds vectorise neither). Bit for bit the plain
// quotient for |d|^2 > 1e-284, as in vortex_sums.cpp.
constexpr double k_tiny = 1e-300;

// The pair pass of the baseline build: `omp simd` source loops (the vector pass below was 2-4 %
// slower there, N = 300-400), a row-sum reduction per source loop.
#define WS_PAIR(t)                                                                                 \
    const double dr##t = x##t - xk, di##t = y##t - yk;                                             \
    const double a##t = 1.0 / (dr##t * dr##t + (di##t * di##t + k_tiny));

// What source k adds to target t.
#define WS_ROW(t)                                                                                  \
    {                                                                                              \
        const double ga = gk * a##t;                                                               \
        vr##t += ga * dr##t;                                                                       \
        vi##t -= ga * di##t;                                                                       \
    }

// What target t adds to source k (d_kt = -d_tk).
#define WS_COL(t)                                                                                  \
    {                                                                                              \
        const double ga = g##t * a##t;                                                             \
        cvr -= ga * dr##t;                                                                         \
        cvi += ga * di##t;                                                                         \
    }

#define WS_LOAD_TARGET(t)                                                                          \
    const double x##t = ts[s_x * k_block + i + t], y##t = ts[s_y * k_block + i + t];               \
    const double g##t = ts[s_g * k_block + i + t];                                                 \
    double vr##t = 0, vi##t = 0;                                                                   \
    (void)g##t;

#define WS_STORE_ROW(t) row[a_vr * k_block + i + t] += vr##t, row[a_vi * k_block + i + t] += vi##t;

#define WS_LOAD_SOURCE                                                                             \
    const double xk = ss[s_x * k_block + k], yk = ss[s_y * k_block + k];                           \
    const double gk = ss[s_g * k_block + k];

constexpr std::size_t k_block_small = 256;

// Block size: 256 (the sources of a block, 6 KiB, and its column parts, 4 KiB, stay in L1),
// larger from N = 8192 on so that there are at most 32 blocks (528 tasks) and the column
// buffers stay at 16 bytes per vortex per block.
std::size_t block_size(std::size_t n) {
    if (n <= 32 * k_block_small) return k_block_small;
    return (n / 32 + 8) / 8 * 8;
}

#define WS_PRAGMA_(...) _Pragma(#__VA_ARGS__)
#define WS_PRAGMA(...) WS_PRAGMA_(__VA_ARGS__)
#define WS_LIST4(M) M(0) M(1) M(2) M(3)
#define WS_LIST2(M) M(0) M(1)
#define WS_LIST1(M) M(0)
#define WS_RED1 vr0, vi0
#define WS_RED2 WS_RED1, vr1, vi1
#define WS_RED4 WS_RED2, vr2, vi2, vr3, vi3

// Targets i ... i+G-1 against the sources [0, ns) of ss: row parts; with `cols`, the
// column parts too (the unordered pairs of two blocks).
#define WS_GROUP(LIST, RED, cols)                                                                  \
    {                                                                                              \
        LIST(WS_LOAD_TARGET)                                                                       \
        WS_PRAGMA(omp simd reduction(+ : RED))                                                     \
        for (std::size_t k = 0; k < ns; ++k) {                                                     \
            WS_LOAD_SOURCE                                                                         \
            LIST(WS_PAIR)                                                                          \
            LIST(WS_ROW)                                                                           \
            if constexpr (cols) {                                                                  \
                double cvr = 0, cvi = 0;                                                           \
                LIST(WS_COL)                                                                       \
                c_vr[k] += cvr, c_vi[k] += cvi;                                                    \
            }                                                                                      \
        }                                                                                          \
        LIST(WS_STORE_ROW)                                                                         \
    }

// The pairs of the targets (nt vortices at ts) and the sources (ns at ss), G targets at a
// time: row parts added to row; with `cols` (the unordered pairs of blocks I < J), the column
// parts of the sources added to col, else (a diagonal block, ss = ts) the ordered pairs.
template <std::size_t G, bool cols>
WAKESWEEP_INLINE void block_pairs(const double* __restrict ts, std::size_t nt,
                                  const double* __restrict ss, std::size_t ns, std::size_t k_block,
                                  double* __restrict row, double* __restrict col) {
    double* __restrict c_vr = cols ? col + a_vr * k_block : nullptr;
    double* __restrict c_vi = cols ? col + a_vi * k_block : nullptr;
    (void)c_vr, (void)c_vi;
    std::size_t i = 0;
    if constexpr (G == 4)
        for (; i + 4 <= nt; i += 4) WS_GROUP(WS_LIST4, WS_RED4, cols)
    if constexpr (G >= 2)
        for (; i + 2 <= nt; i += 2) WS_GROUP(WS_LIST2, WS_RED2, cols)
    for (; i < nt; ++i) WS_GROUP(WS_LIST1, WS_RED1, cols)
}

// Source counts are padded to a multiple of k_pad (one AVX-512 register) with sources of zero
// strength at the centre (wake_sums fills them): they add exact zeros to the row parts, their
// column parts are never read, and the source loops run without a scalar remainder (a
// quarter of the time of the pair pass at N = 300 before).
constexpr std::size_t k_pad = 8;
inline std::size_t padded(std::size_t n, std::size_t k_block) {
    return std::min(k_block, (n + k_pad - 1) / k_pad * k_pad);
}

// Slot of the column part of block pair (I, J > I): row-major over I < J.
inline std::size_t pair_slot(std::size_t I, std::size_t J, std::size_t nb) {
    return I * nb - I * (I + 1) / 2 + (J - I - 1);
}

// The pairs within one block (row zeroed), each unordered pair once, in tiles of k_pad
// targets: a tile against the vortices after it (both ways: their column parts go to the same
// row buffer, at other vortices), then the ordered pairs within the tile (i = k adds zero,
// d = 0); the last nt % k_pad ordered. Sources up to ntp >= nt (padding), so that every source
// loop but the last has a multiple of k_pad iterations.
template <std::size_t G>
WAKESWEEP_INLINE void diag_pairs(const double* __restrict ts, std::size_t nt, std::size_t ntp,
                                 std::size_t k_block, double* __restrict row) {
    std::size_t i = 0;
    for (; i + k_pad <= nt; i += k_pad) {
        block_pairs<G, true>(ts + i, k_pad, ts + i + k_pad, ntp - i - k_pad, k_block, row + i,
                             row + i + k_pad);
        block_pairs<G, false>(ts + i, k_pad, ts + i, k_pad, k_block, row + i, nullptr);
    }
    block_pairs<1, false>(ts + i, nt - i, ts + i, ntp - i, k_block, row + i, nullptr);
}

// Task I: its diagonal block, then its pairs with J = I+1 ... in order; G targets per source
// load.
template <std::size_t G>
WAKESWEEP_INLINE void task_body(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,
                                const double* src, double* row, double* col) {
    const std::size_t nI = std::min(B, n - I * B);
    const double* ts = src + I * s_count * B;
    double* rI = row + I * a_count * B;
    std::fill_n(rI, a_count * B, 0.0);
    diag_pairs<G>(ts, nI, padded(nI, B), B, rI);
    for (std::size_t J = I + 1; J < nb; ++J) {
        const std::size_t nJ = padded(std::min(B, n - J * B), B);
        double* c = col + pair_slot(I, J, nb) * a_count * B;
        std::fill_n(c, a_count * B, 0.0);
        block_pairs<G, true>(ts, nI, src + J * s_count * B, nJ, B, rI, c);
    }
}

// Block J's row sums (width doubles) plus the column parts of its pairs (I, J), I = 0 ... J-1,
// in that order (the fixed order that makes the result independent of the threads).
WAKESWEEP_INLINE double* reduce_block(double* row, const double* col, std::size_t J, std::size_t nb,
                                      std::size_t width) {
    double* r = row + J * width;
    for (std::size_t I = 0; I < J; ++I) {
        const double* c = col + pair_slot(I, J, nb) * width;
        for (std::size_t m = 0; m < width; ++m) r[m] += c[m];
    }
    return r;
}

using detail::VecOf; // kernel_targets.hpp

// The pair pass in GCC vector types of the instruction set's width W (8, 4, 2 doubles): a group
// of G targets keeps its row sums in W lanes over all its sources (its own tile, the rest of
// its block, the blocks after it) and adds them up once; before, each of those source loops
// was an `omp simd` reduction whose lanes GCC combined by scalar adds at its end (about a
// quarter of the pair pass's samples at N = 300 with AVX-512 fell outside its inner loops; the
// vector pass is 12 % faster there, no faster with AVX2 and 2-4 % slower with the baseline
// build, which are bound by their multiplications and the divider; the baseline build keeps
// the `omp simd` pass, task_body). One division per two pairs (q = 1/(D_s D_t)) was
// tried again here and was 5-22 % slower with AVX2 and the baseline build (N = 200-400).
template <std::size_t W>
using Vec = typename VecOf<W>::type;

// Vectors by value only between always-inline functions of one build (-Wpsabi warns of the
// calling convention of a call that never happens).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
template <std::size_t W>
WAKESWEEP_INLINE Vec<W> load_vec(const double* p) {
    Vec<W> v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

template <std::size_t W>
WAKESWEEP_INLINE void store_vec(double* p, const Vec<W>& v) {
    std::memcpy(p, &v, sizeof v);
}

// Sum of the lanes, pairwise (lane l with l + W/2, ...).
template <std::size_t W>
WAKESWEEP_INLINE double lane_sum(const Vec<W>& v) {
    if constexpr (W == 8) {
        const double a = (v[0] + v[4]) + (v[2] + v[6]), b = (v[1] + v[5]) + (v[3] + v[7]);
        return a + b;
    } else if constexpr (W == 4) {
        return (v[0] + v[2]) + (v[1] + v[3]);
    } else {
        return v[0] + v[1];
    }
}

// The sources [0, ns) of ss (ns a multiple of W) against the G targets (x, y, g): row sums into
// vr, vi; with `cols`, the column parts of the sources added to col (a_count parts, stride B).
template <std::size_t W, std::size_t G, bool cols>
WAKESWEEP_INLINE void pair_segment(const Vec<W> (&x)[G], const Vec<W> (&y)[G], const Vec<W> (&g)[G],
                                   Vec<W> (&vr)[G], Vec<W> (&vi)[G], const double* __restrict ss,
                                   std::size_t ns, std::size_t B, double* __restrict col) {
    using V = Vec<W>;
    for (std::size_t k = 0; k < ns; k += W) {
        const V xk = load_vec<W>(ss + s_x * B + k), yk = load_vec<W>(ss + s_y * B + k);
        const V gk = load_vec<W>(ss + s_g * B + k);
        V cvr = V{} + 0.0, cvi = V{} + 0.0;
#pragma GCC unroll 4
        for (std::size_t t = 0; t < G; ++t) {
            const V dr = x[t] - xk, di = y[t] - yk;
            const V a = 1.0 / (dr * dr + (di * di + k_tiny));
            const V ga = gk * a;
            vr[t] += ga * dr;
            vi[t] -= ga * di;
            if constexpr (cols) {
                const V gt = g[t] * a;
                cvr -= gt * dr;
                cvi += gt * di;
            }
        }
        if constexpr (cols) {
            store_vec<W>(col + a_vr * B + k, load_vec<W>(col + a_vr * B + k) + cvr);
            store_vec<W>(col + a_vi * B + k, load_vec<W>(col + a_vi * B + k) + cvi);
        }
    }
}

// Targets i ... i+G-1 of block I (at ts, nI of them, padded to ntp): the sources from s0 of its
// own block (ordered pairs up to s1, unordered, with column parts into rI, after it), then
// every block J > I (column parts into their slots); their row sums added to rI.
template <std::size_t W, std::size_t G>
WAKESWEEP_INLINE void pair_group(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,
                                 const double* src, double* rI, double* col, std::size_t i,
                                 std::size_t s0, std::size_t s1, std::size_t ntp) {
    using V = Vec<W>;
    const double* ts = src + I * s_count * B;
    V x[G], y[G], g[G], vr[G], vi[G];
    for (std::size_t t = 0; t < G; ++t) {
        x[t] = V{} + ts[s_x * B + i + t], y[t] = V{} + ts[s_y * B + i + t];
        g[t] = V{} + ts[s_g * B + i + t];
        vr[t] = V{} + 0.0, vi[t] = V{} + 0.0;
    }
    pair_segment<W, G, false>(x, y, g, vr, vi, ts + s0, s1 - s0, B, nullptr);
    if (s1 < ntp) pair_segment<W, G, true>(x, y, g, vr, vi, ts + s1, ntp - s1, B, rI + s1);
    for (std::size_t J = I + 1; J < nb; ++J) {
        const std::size_t nJ = padded(std::min(B, n - J * B), B);
        pair_segment<W, G, true>(x, y, g, vr, vi, src + J * s_count * B, nJ, B,
                                 col + pair_slot(I, J, nb) * a_count * B);
    }
    for (std::size_t t = 0; t < G; ++t) {
        rI[a_vr * B + i + t] += lane_sum<W>(vr[t]);
        rI[a_vi * B + i + t] += lane_sum<W>(vi[t]);
    }
}

// Task I: the pairs of block I's targets, in tiles of k_pad: a tile's groups against the tile
// (ordered pairs, i = k adds zero) and the vortices after it; the last nI % k_pad targets one
// at a time against themselves and the padding (ordered), each then against the blocks after.
template <std::size_t W, std::size_t G>
WAKESWEEP_INLINE void task_body_v(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,
                                  const double* src, double* row, double* col) {
    const std::size_t nI = std::min(B, n - I * B), ntp = padded(nI, B);
    double* rI = row + I * a_count * B;
    std::fill_n(rI, a_count * B, 0.0);
    for (std::size_t J = I + 1; J < nb; ++J)
        std::fill_n(col + pair_slot(I, J, nb) * a_count * B, a_count * B, 0.0);
    std::size_t i = 0;
    for (; i + k_pad <= nI; i += k_pad)
        for (std::size_t t = i; t < i + k_pad; t += G)
            pair_group<W, G>(I, nb, n, B, src, rI, col, t, i, i + k_pad, ntp);
    for (std::size_t t = i; t < nI; ++t)
        pair_group<W, 1>(I, nb, n, B, src, rI, col, t, i, ntp, ntp);
}

#pragma GCC diagnostic pop

// ---- Small N: V and T in one pass over the unordered pairs ((F) of the header). ----

// Accumulated parts of a vortex in the fused pass: V and S = sum_k G_k / H_ik.
enum : std::size_t { f_vr, f_vi, f_sr, f_si, f_count };

// Guard of |d|^2 in the fused pass: the divisor is (|d|^2 + k_tiny_f) |H|^2, and for d = 0
// (i = k) it must stay a normal number so that b = (|d|^2 + k_tiny_f) q = 1/|H|^2 keeps full
// precision: |H|^2 >= (|z|^2 - R^2)^2 is far above 1e-100 for any vortex off the circle (and
// |d|^2 |H|^2 ~ 4 |z|^6 stays finite for |z| < 1e50). Bit for bit |d|^2 for |d|^2 > 1e-184.
constexpr double k_tiny_f = 1e-200;

// One division for both fractions of a pair: q = 1/(D E), D = |d|^2, E = |H|^2, a = E q = 1/D,
// b = D q = 1/E; H_tk = R^2 - conj(z_t) z_k = hr + i hi.
#define WF_PAIR(t)                                                                                 \
    const double dr##t = x##t - xk, di##t = y##t - yk;                                             \
    const double hr##t = R2 - (x##t * xk + y##t * yk), hi##t = y##t * xk - x##t * yk;              \
    const double D##t = dr##t * dr##t + (di##t * di##t + k_tiny_f);                                \
    const double E##t = hr##t * hr##t + hi##t * hi##t;                                             \
    const double q##t = 1.0 / (D##t * E##t);                                                       \
    const double a##t = E##t * q##t, b##t = D##t * q##t;

// What source k adds to target t: V += G_k conj(d) a, S += G_k / H_tk = G_k conj(H_tk) b.
#define WF_ROW(t)                                                                                  \
    {                                                                                              \
        const double ga = gk * a##t, gb = gk * b##t;                                               \
        vr##t += ga * dr##t;                                                                       \
        vi##t -= ga * di##t;                                                                       \
        sr##t += gb * hr##t;                                                                       \
        si##t -= gb * hi##t;                                                                       \
    }

// What target t adds to source k: d_kt = -d_tk, 1/H_kt = 1/conj(H_tk) = H_tk b.
#define WF_COL(t)                                                                                  \
    {                                                                                              \
        const double ga = g##t * a##t, gb = g##t * b##t;                                           \
        cvr -= ga * dr##t;                                                                         \
        cvi += ga * di##t;                                                                         \
        csr += gb * hr##t;                                                                         \
        csi += gb * hi##t;                                                                         \
    }

#define WF_LOAD_TARGET(t)                                                                          \
    const double x##t = ts[s_x * k_block + i + t], y##t = ts[s_y * k_block + i + t];               \
    const double g##t = ts[s_g * k_block + i + t];                                                 \
    double vr##t = 0, vi##t = 0, sr##t = 0, si##t = 0;                                             \
    (void)g##t;

#define WF_STORE_ROW(t)                                                                            \
    row[f_vr * k_block + i + t] += vr##t, row[f_vi * k_block + i + t] += vi##t;                    \
    row[f_sr * k_block + i + t] += sr##t, row[f_si * k_block + i + t] += si##t;

#define WF_RED1 vr0, vi0, sr0, si0
#define WF_RED2 WF_RED1, vr1, vi1, sr1, si1
#define WF_RED4 WF_RED2, vr2, vi2, sr2, si2, vr3, vi3, sr3, si3

// The source loop of G targets (an `omp simd` reduction) with both fractions per pair.
#define WF_GROUP(LIST, RED, cols)                                                                  \
    {                                                                                              \
        LIST(WF_LOAD_TARGET)                                                                       \
        WS_PRAGMA(omp simd reduction(+ : RED))                                                     \
        for (std::size_t k = 0; k < ns; ++k) {                                                     \
            WS_LOAD_SOURCE                                                                         \
            LIST(WF_PAIR)                                                                          \
            LIST(WF_ROW)                                                                           \
            if constexpr (cols) {                                                                  \
                double cvr = 0, cvi = 0, csr = 0, csi = 0;                                         \
                LIST(WF_COL)                                                                       \
                c_vr[k] += cvr, c_vi[k] += cvi, c_sr[k] += csr, c_si[k] += csi;                    \
            }                                                                                      \
        }                                                                                          \
        LIST(WF_STORE_ROW)                                                                         \
    }

// The fused pass (f_count parts per vortex) in `omp simd` source loops: block_pairs_f the pairs
// of nt targets at ts and ns sources at ss, G targets at a time, row parts into row and, with
// `cols` (blocks I < J), the column parts of the sources into col; diag_pairs_f the pairs
// within a block (row zeroed) in tiles of k_pad targets, a tile against the vortices after it
// (both ways), then the ordered pairs within the tile, the last nt % k_pad ordered, with
// sources up to ntp >= nt (padding). The ordered pairs of a diagonal group include i = k: its
// V term is zero (d = 0), its S term G_i / H_ii the diagonal of the image sum.
template <std::size_t G, bool cols>
WAKESWEEP_INLINE void block_pairs_f(const double* __restrict ts, std::size_t nt,
                                    const double* __restrict ss, std::size_t ns,
                                    std::size_t k_block, double R2, double* __restrict row,
                                    double* __restrict col) {
    double* __restrict c_vr = cols ? col + f_vr * k_block : nullptr;
    double* __restrict c_vi = cols ? col + f_vi * k_block : nullptr;
    double* __restrict c_sr = cols ? col + f_sr * k_block : nullptr;
    double* __restrict c_si = cols ? col + f_si * k_block : nullptr;
    (void)c_vr, (void)c_vi, (void)c_sr, (void)c_si;
    std::size_t i = 0;
    if constexpr (G == 4)
        for (; i + 4 <= nt; i += 4) WF_GROUP(WS_LIST4, WF_RED4, cols)
    if constexpr (G >= 2)
        for (; i + 2 <= nt; i += 2) WF_GROUP(WS_LIST2, WF_RED2, cols)
    for (; i < nt; ++i) WF_GROUP(WS_LIST1, WF_RED1, cols)
}

template <std::size_t G>
WAKESWEEP_INLINE void diag_pairs_f(const double* __restrict ts, std::size_t nt, std::size_t ntp,
                                   std::size_t k_block, double R2, double* __restrict row) {
    std::size_t i = 0;
    for (; i + k_pad <= nt; i += k_pad) {
        block_pairs_f<G, true>(ts + i, k_pad, ts + i + k_pad, ntp - i - k_pad, k_block, R2, row + i,
                               row + i + k_pad);
        block_pairs_f<G, false>(ts + i, k_pad, ts + i, k_pad, k_block, R2, row + i, nullptr);
    }
    block_pairs_f<1, false>(ts + i, nt - i, ts + i, ntp - i, k_block, R2, row + i, nullptr);
}

template <std::size_t G>
WAKESWEEP_INLINE void task_body_f(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,
                                  double R2, const double* src, double* row, double* col) {
    const std::size_t nI = std::min(B, n - I * B);
    const double* ts = src + I * s_count * B;
    double* rI = row + I * f_count * B;
    std::fill_n(rI, f_count * B, 0.0);
    diag_pairs_f<G>(ts, nI, padded(nI, B), B, R2, rI);
    for (std::size_t J = I + 1; J < nb; ++J) {
        const std::size_t nJ = padded(std::min(B, n - J * B), B);
        double* c = col + pair_slot(I, J, nb) * f_count * B;
        std::fill_n(c, f_count * B, 0.0);
        block_pairs_f<G, true>(ts, nI, src + J * s_count * B, nJ, B, R2, rI, c);
    }
}

// ---- The image sums T ((T), S1-S3 of the header): shells about the centre. ----

// Shell of a vortex: b = -ilogb(rho^2), rho^2 in [2^-b, 2^(1-b)) (a factor sqrt 2 in rho per
// shell), 0 for rho >= 1 (on the circle); the last shell holds every vortex beyond 2^31 R.
constexpr int k_shells = 64;
constexpr std::size_t k_lanes = 8; // targets per Horner group (one SIMD register on AVX-512)

// Moments c_p = sum_k G_k v_k^p, v_k = R / z_k (S2 of the header), vectorised over p: lane l of
// chunk m holds c_{8m+l+1}. The sorted vortices [b0, b1) (one shell) are added, in source order,
// to the running sums acc of the shells after it (so that acc is then the suffix sum of shell
// b0's row, with no reduction across lanes), `chunks` chunks of k_mlanes terms each (the terms
// past a shell's P are more than its bound needs, not fewer). Per source the powers v^1 ... v^8
// by a tree of depth 3, then v^(8m+l+1) = v^(8(m-1)+l+1) v^8. GCC vector types (one AVX-512
// register, two AVX2 or four SSE2 ones) so that the powers are built in registers (an array
// of them went through the stack: stalled store forwarding, 60 % of the loop), each of the
// instruction set's width (one vector of 8 lowered by GCC for AVX2 or SSE2 was 1.7x slower).
constexpr std::size_t k_mlanes = 8;
template <std::size_t W> // doubles per register of the instruction set: 8, 4 or 2
WAKESWEEP_INLINE void shell_moments_body(const double* __restrict vr, const double* __restrict vi,
                                         const double* __restrict g, std::size_t b0, std::size_t b1,
                                         int chunks, double* __restrict acc_re,
                                         double* __restrict acc_im) {
    using V = typename VecOf<W>::type;
    constexpr std::size_t NV = k_mlanes / W;
    for (std::size_t k = b0; k < b1; ++k) {
        double r[k_mlanes], i[k_mlanes]; // v^(l+1)
        r[0] = vr[k], i[0] = vi[k];
        r[1] = r[0] * r[0] - i[0] * i[0], i[1] = 2 * r[0] * i[0];
        r[2] = r[1] * r[0] - i[1] * i[0], i[2] = r[1] * i[0] + i[1] * r[0];
        r[3] = r[1] * r[1] - i[1] * i[1], i[3] = 2 * r[1] * i[1];
        r[4] = r[3] * r[0] - i[3] * i[0], i[4] = r[3] * i[0] + i[3] * r[0];
        r[5] = r[3] * r[1] - i[3] * i[1], i[5] = r[3] * i[1] + i[3] * r[1];
        r[6] = r[3] * r[2] - i[3] * i[2], i[6] = r[3] * i[2] + i[3] * r[2];
        r[7] = r[3] * r[3] - i[3] * i[3], i[7] = 2 * r[3] * i[3];
        const double gk = g[k], r8 = r[7], i8 = i[7];
        V pr[NV], pi[NV]; // G v^(l+1), W lanes per register
        for (std::size_t j = 0; j < NV; ++j) {
            if constexpr (W == 8) {
                pr[j] = V{r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7]} * gk;
                pi[j] = V{i[0], i[1], i[2], i[3], i[4], i[5], i[6], i[7]} * gk;
            } else if constexpr (W == 4) {
                pr[j] = V{r[4 * j], r[4 * j + 1], r[4 * j + 2], r[4 * j + 3]} * gk;
                pi[j] = V{i[4 * j], i[4 * j + 1], i[4 * j + 2], i[4 * j + 3]} * gk;
            } else {
                pr[j] = V{r[2 * j], r[2 * j + 1]} * gk;
                pi[j] = V{i[2 * j], i[2 * j + 1]} * gk;
            }
        }
        for (int m = 0; m < chunks; ++m) {
            double* pa = acc_re + static_cast<std::size_t>(m) * k_mlanes;
            double* pb = acc_im + static_cast<std::size_t>(m) * k_mlanes;
            for (std::size_t j = 0; j < NV; ++j) {
                V ar, ai;
                std::memcpy(&ar, pa + j * W, sizeof ar), std::memcpy(&ai, pb + j * W, sizeof ai);
                ar += pr[j], ai += pi[j];
                std::memcpy(pa + j * W, &ar, sizeof ar), std::memcpy(pb + j * W, &ai, sizeof ai);
                const V nr = pr[j] * r8 - pi[j] * i8, ni = pr[j] * i8 + pi[j] * r8;
                pr[j] = nr, pi[j] = ni;
            }
        }
    }
}

// T at the sorted targets [t0, t0 + k_lanes) (t0 + k_lanes <= n): the direct part over the
// sources before shell bs[t] (T), then the expansion (S2) with P[t] terms of the
// suffix moments C[bs[t]] (row k_shells of C is zero), Horner in u_t = conj(v_t) = R / conj(z_t).
struct ShellView {
    const double *x, *y, *g;         // sorted vortices
    const double *wx, *wy, *ur, *ui; // their images R^2 / conj z and u = R / conj z
    const std::size_t* start;        // first sorted vortex of each shell
    const int *bs, *terms;           // per sorted target: first expanded shell, terms
    const int* slot;                 // per shell: its row of C (an empty shell shares the next's)
    const double *C_re, *C_im;       // suffix moments, pmax per row (a multiple of k_mlanes)
    int pmax;
    double inv_R;
    std::size_t n; // targets past n (padding of the last group) have no direct part
};

template <std::size_t W>
WAKESWEEP_INLINE void image_group_body(const ShellView& s, std::size_t t0, double* __restrict T_re,
                                       double* __restrict T_im) {
    using V = typename VecOf<W>::type;
    constexpr std::size_t NV = k_lanes / W;
    int P = 0;
    std::size_t off[k_lanes], ne_max = 0;
    double sr[k_lanes], si[k_lanes], ur[k_lanes], ui[k_lanes], ne[k_lanes];
    for (std::size_t l = 0; l < k_lanes; ++l) {
        const std::size_t t = t0 + l;
        const std::size_t n_direct = t < s.n ? s.start[s.bs[t]] : 0;
        ne[l] = static_cast<double>(n_direct), ne_max = std::max(ne_max, n_direct);
        P = std::max(P, s.terms[t]);
        off[l] = static_cast<std::size_t>(s.slot[s.bs[t]]) * static_cast<std::size_t>(s.pmax);
        ur[l] = s.ur[t], ui[l] = s.ui[t];
    }
    // Direct part: the sources of the shells before bs[t] (T), in source order, the group's
    // targets in the lanes (a source past a target's count adds an exact zero to it).
    V wx[NV], wy[NV], nv[NV], dre[NV], dim[NV];
    for (std::size_t j = 0; j < NV; ++j) {
        std::memcpy(&wx[j], s.wx + t0 + j * W, sizeof(V));
        std::memcpy(&wy[j], s.wy + t0 + j * W, sizeof(V));
        std::memcpy(&nv[j], ne + j * W, sizeof(V));
        dre[j] = V{} + 0.0, dim[j] = V{} + 0.0;
    }
    for (std::size_t k = 0; k < ne_max; ++k) {
        const double xk = s.x[k], yk = s.y[k], gk = s.g[k], kd = static_cast<double>(k);
        for (std::size_t j = 0; j < NV; ++j) {
            const V dr = wx[j] - xk, di = wy[j] - yk;
            const V g = kd < nv[j] ? V{} + gk : V{} + 0.0;
            const V q = g / (dr * dr + di * di + k_tiny);
            dre[j] += q * dr, dim[j] -= q * di;
        }
    }
    for (std::size_t j = 0; j < NV; ++j) {
        std::memcpy(T_re + t0 + j * W, &dre[j], sizeof(V));
        std::memcpy(T_im + t0 + j * W, &dim[j], sizeof(V));
    }
    if (P == 0) return;
    // Horner over the group with its largest term count (more terms only lower the remainder).
    bool one_row = true; // the usual case (targets sorted by shell): one row of C, no gathers
    for (std::size_t l = 1; l < k_lanes; ++l) one_row &= off[l] == off[0];
    if (one_row) {
        // K interleaved Horner chains (K = W / 2, at least 1; 4 registers of chains in every
        // build: one chain of one AVX-512 register waited on its FMA latency), in y = u^K:
        // S(u) = sum_r u^r Q_r(y), Q_r(y) = sum_m c_{Km+r} y^m, then Horner in u over r. Up to
        // K - 1 terms past P from the row (whole chunks of moments: more terms, not fewer).
        constexpr std::size_t K = W >= 4 ? W / 2 : 1;
        const double* __restrict cr = s.C_re + off[0];
        const double* __restrict ci = s.C_im + off[0];
        const std::size_t M = (static_cast<std::size_t>(P) + K - 1) / K;
        V Ur[NV], Ui[NV], Yr[NV], Yi[NV], Qr[K][NV], Qi[K][NV];
        for (std::size_t j = 0; j < NV; ++j) {
            std::memcpy(&Ur[j], ur + j * W, sizeof(V)), std::memcpy(&Ui[j], ui + j * W, sizeof(V));
            Yr[j] = Ur[j], Yi[j] = Ui[j];
            for (std::size_t e = 1; e < K; e *= 2) { // y = u^K, K a power of two
                const V r = Yr[j] * Yr[j] - Yi[j] * Yi[j], i = 2.0 * Yr[j] * Yi[j];
                Yr[j] = r, Yi[j] = i;
            }
            for (std::size_t r = 0; r < K; ++r)
                Qr[r][j] = V{} + cr[K * (M - 1) + r], Qi[r][j] = V{} + ci[K * (M - 1) + r];
        }
        for (std::size_t m = M - 1; m-- > 0;) {
            for (std::size_t r = 0; r < K; ++r) {
                const double c_r = cr[K * m + r], c_i = ci[K * m + r];
                for (std::size_t j = 0; j < NV; ++j) {
                    const V nr = c_r + Yr[j] * Qr[r][j] - Yi[j] * Qi[r][j];
                    const V ni = c_i + Yr[j] * Qi[r][j] + Yi[j] * Qr[r][j];
                    Qr[r][j] = nr, Qi[r][j] = ni;
                }
            }
        }
        for (std::size_t j = 0; j < NV; ++j) {
            V Sr = Qr[K - 1][j], Si = Qi[K - 1][j];
            for (std::size_t r = K - 1; r-- > 0;) {
                const V nr = Qr[r][j] + Ur[j] * Sr - Ui[j] * Si;
                const V ni = Qi[r][j] + Ur[j] * Si + Ui[j] * Sr;
                Sr = nr, Si = ni;
            }
            V tr, ti;
            std::memcpy(&tr, T_re + t0 + j * W, sizeof(V)),
                std::memcpy(&ti, T_im + t0 + j * W, sizeof(V));
            tr -= s.inv_R * Sr, ti -= s.inv_R * Si;
            std::memcpy(T_re + t0 + j * W, &tr, sizeof(V)),
                std::memcpy(T_im + t0 + j * W, &ti, sizeof(V));
        }
        return;
    }
    for (std::size_t l = 0; l < k_lanes; ++l)
        sr[l] = s.C_re[off[l] + P - 1], si[l] = s.C_im[off[l] + P - 1];
    for (int p = P - 2; p >= 0; --p) {
#pragma omp simd
        for (std::size_t l = 0; l < k_lanes; ++l) {
            const double nr = s.C_re[off[l] + p] + ur[l] * sr[l] - ui[l] * si[l];
            const double ni = s.C_im[off[l] + p] + ur[l] * si[l] + ui[l] * sr[l];
            sr[l] = nr, si[l] = ni;
        }
    }
    for (std::size_t l = 0; l < k_lanes; ++l)
        T_re[t0 + l] -= s.inv_R * sr[l], T_im[t0 + l] -= s.inv_R * si[l];
}

// One build per instruction set (kernel_targets.hpp).
struct IsaFns {
    void (*task)(std::size_t, std::size_t, std::size_t, std::size_t, const double*, double*,
                 double*);
    void (*moments)(const double*, const double*, const double*, std::size_t, std::size_t, int,
                    double*, double*);
    void (*images)(const ShellView&, std::size_t, double*, double*);
    void (*task_f)(std::size_t, std::size_t, std::size_t, std::size_t, double, const double*,
                   double*, double*);
};

#define WS_ISA_FNS(suffix, attr, G, GF, W, VK)                                                     \
    attr void task_##suffix(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,           \
                            const double* src, double* row, double* col) {                         \
        if constexpr (VK)                                                                          \
            task_body_v<W, G>(I, nb, n, B, src, row, col);                                         \
        else                                                                                       \
            task_body<G>(I, nb, n, B, src, row, col);                                              \
    }                                                                                              \
    attr void moments_##suffix(const double* vr, const double* vi, const double* g,                \
                               std::size_t b0, std::size_t b1, int chunks, double* acc_re,         \
                               double* acc_im) {                                                   \
        shell_moments_body<W>(vr, vi, g, b0, b1, chunks, acc_re, acc_im);                          \
    }                                                                                              \
    attr void images_##suffix(const ShellView& s, std::size_t t0, double* T_re, double* T_im) {    \
        image_group_body<W>(s, t0, T_re, T_im);                                                    \
    }                                                                                              \
    attr void task_f_##suffix(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,         \
                              double R2, const double* src, double* row, double* col) {            \
        task_body_f<GF>(I, nb, n, B, R2, src, row, col);                                           \
    }

// Four targets per source load in the pair pass and the fused pass in every build (measured
// on the Zen 5 machine, N = 200-400: with the vector pair pass two targets were no faster with
// AVX2 and 3 % slower with the baseline build, whose 16 SSE registers spill with four; in the
// fused pass two or one were no faster, 2-15 %, at N = 64 ... 300). Then the doubles per
// register W (moments, image groups, vector pair pass) and whether the pair pass is the vector
// one (task_body_v: AVX-512, AVX2) or the `omp simd` one (task_body: the baseline build, where
// the vector pass was 2-4 % slower at N = 300-400, 80 % of the time being the pair pass's
// multiplications and divisions either way).
WS_ISA_FNS(v0, , 4, 4, 2, false)
WS_ISA_FNS(v3, WAKESWEEP_TARGET_V3, 4, 4, 4, true)
WS_ISA_FNS(v4, WAKESWEEP_TARGET_V4, 4, 4, 8, true)

// Terms P(tau) = the fewest with tau^P (1 + tau) / (1 - tau) <= k_eps (S3), tabulated at
// tau = k_tau_max i / k_ptab, i = 0 ... k_ptab; a target takes the entry at or above its tau.
constexpr double k_tau_max = 0.5;
constexpr double k_eps = 1e-14;
constexpr int k_ptab = 256;

int terms_for(double tau) {
    if (tau <= 0) return 0;
    int P = 1;
    double t = tau;
    while (t * (1 + tau) / (1 - tau) > k_eps) t *= tau, ++P;
    return P;
}

struct TermTable {
    int p[k_ptab + 1];
    TermTable() {
        for (int i = 0; i <= k_ptab; ++i) p[i] = terms_for(k_tau_max * i / k_ptab);
    }
    int operator()(double tau) const {
        // ceil (a library call in the baseline build) for x >= 0
        const double x = tau * (k_ptab / k_tau_max);
        int i = static_cast<int>(std::min(x, double{k_ptab}));
        i += static_cast<double>(i) < x;
        return p[std::min(std::max(i, 0), k_ptab)];
    }
};

// The fused pass (F) below this many vortices, per instruction set: where it and the
// expansions cost the same (wake_sums alone, one thread, the wake of bench wake_sums/N/1 at N =
// 48 ... 112 in steps of 8, both paths forced, each build forced with WAKESWEEP_ISA on the AMD
// EPYC Zen 5 development machine, 24 Dec 2026: equal at about 90 with AVX-512, 68 with AVX2, 60
// with the baseline build; 190 / 110 / 80 before the vector pair pass, moments and image
// groups of the expansion path).
std::size_t fused_below(KernelIsa isa) {
    switch (isa) {
    case KernelIsa::x86_64_v4:
        return 90;
    case KernelIsa::x86_64_v3:
        return 70;
    case KernelIsa::baseline:
        return 60;
    }
    return 0;
}
constexpr std::size_t k_fused_max = 90; // the largest fused_below

// -ilogb(x) of a normal x from its exponent bits (ilogb is a library call).
inline int minus_ilogb(double x) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    return 1023 - static_cast<int>((bits >> 52) & 0x7ff);
}

struct Sizes {
    std::size_t src, row, col;
};
Sizes sizes_for(std::size_t n) {
    const std::size_t B = block_size(n), nb = (n + B - 1) / B;
    const std::size_t a = n < k_fused_max ? std::size_t{f_count} : std::size_t{a_count};
    return {nb * s_count * B, nb * a * B, nb * (nb - 1) / 2 * a * B};
}

template <class V>
void grow(V& v, std::size_t n) {
    if (v.size() < n) v.resize(n);
}

} // namespace

std::size_t wake_sums_fused_below() {
    return fused_below(kernel_isa());
}

void WakeSumsWorkspace::reserve(std::size_t n) {
    // Every size up to n fits (the block size changes with n, so take the largest).
    Sizes s{0, 0, 0};
    for (std::size_t m = 1; m <= n; ++m) {
        const Sizes t = sizes_for(m);
        s.src = std::max(s.src, t.src), s.row = std::max(s.row, t.row);
        s.col = std::max(s.col, t.col);
    }
    grow(src, s.src), grow(row, s.row), grow(col, s.col);
    const std::size_t nl = n + k_lanes;
    for (auto* v : {&sx, &sy, &sg, &swx, &swy, &sur, &sui, &svr, &svi, &pr, &pi, &t_re, &t_im})
        grow(*v, nl);
    grow(rho, n), grow(perm, nl), grow(shell, n), grow(bs, nl), grow(terms, nl);
    const std::size_t prow = (static_cast<std::size_t>(terms_for(k_tau_max)) + k_mlanes - 1) /
                             k_mlanes * k_mlanes; // a row of C: whole chunks
    grow(C_re, (k_shells + 1) * prow), grow(C_im, (k_shells + 1) * prow);
    grow(start, k_shells + 2), grow(rho_max, k_shells + 1);
    capacity = std::max(capacity, n);
}

namespace {

const IsaFns k_fns[3] = {{task_v0, moments_v0, images_v0, task_f_v0},
                         {task_v3, moments_v3, images_v3, task_f_v3},
                         {task_v4, moments_v4, images_v4, task_f_v4}};

// The whole of wake_sums, built once per instruction set (its per-vortex loops of divisions and
// square roots vectorise too) and calling that set's kernels.
template <int Isa>
WAKESWEEP_INLINE void wake_sums_body(PointsView v, const double* gamma, double R, double* K_re,
                                     double* K_im, double* T_re, double* T_im, int threads_in,
                                     WakeSumsWorkspace& ws) {
    const std::size_t n = v.n;
    const std::size_t B = block_size(n), nb = (n + B - 1) / B;
    {
        // Grows only for a size above every earlier one (none after reserve(n_max)).
        const Sizes s = sizes_for(n);
        if (n > ws.capacity || ws.src.size() < s.src || ws.col.size() < s.col ||
            ws.row.size() < s.row)
            ws.reserve(std::max(n, ws.capacity + ws.capacity / 2));
    }
    const IsaFns& fn = k_fns[Isa];
    constexpr KernelIsa isa = static_cast<KernelIsa>(Isa);
    const double R2 = R * R;
    double* src = ws.src.data();
    double c0 = 0; // sum G ((K))
    for (std::size_t I = 0; I < nb; ++I) {
        double* s = src + I * s_count * B;
        const std::size_t j0 = I * B, nI = std::min(B, n - j0);
        for (std::size_t k = 0; k < nI; ++k) {
            const double x = v.re[j0 + k], y = v.im[j0 + k], g = gamma[j0 + k];
            s[s_x * B + k] = x, s[s_y * B + k] = y, s[s_g * B + k] = g;
            c0 += g;
        }
        for (std::size_t k = nI; k < padded(nI, B); ++k) // padding: no strength, at the centre
            s[s_x * B + k] = 0, s[s_y * B + k] = 0, s[s_g * B + k] = 0;
    }
    const int threads = threads_in > 0 ? threads_in : omp_get_max_threads();
    // The same threshold as cauchy_sum: from 5e5 pairs.
    const bool parallel = threads > 1 && nb > 1 && n * n >= 250000;
    double* row = ws.row.data();
    double* col = ws.col.data();
    if (n < fused_below(isa)) {
        // (F): V and S in one pass, T = conj(z) S, K from T ((K)).
        if (parallel) {
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
            for (std::size_t I = 0; I < nb; ++I) fn.task_f(I, nb, n, B, R2, src, row, col);
        } else {
            for (std::size_t I = 0; I < nb; ++I) fn.task_f(I, nb, n, B, R2, src, row, col);
        }
        for (std::size_t J = 0; J < nb; ++J) {
            const std::size_t nJ = std::min(B, n - J * B);
            const double* r = reduce_block(row, col, J, nb, f_count * B);
            for (std::size_t k = 0; k < nJ; ++k) {
                const std::size_t j = J * B + k;
                const double x = v.re[j], y = v.im[j], z2 = x * x + y * y;
                const double sr = r[f_sr * B + k], si = r[f_si * B + k];
                const double tr_ = x * sr + y * si, ti_ = x * si - y * sr; // conj(z) S
                T_re[j] = tr_, T_im[j] = ti_;
                const double izr = x / z2, izi = -y / z2;
                const double ar = R2 * (tr_ * izr + ti_ * izi) - c0; // conj T = tr_ - i ti_
                const double ai = R2 * (tr_ * izi - ti_ * izr);
                K_re[j] = r[f_vr * B + k] + (ar * izr - ai * izi);
                K_im[j] = r[f_vi * B + k] + (ar * izi + ai * izr);
            }
        }
        return;
    }
    static const TermTable term_table;
    const int pmax = terms_for(k_tau_max);
    // rho^2 = R^2/|z|^2 and R/|z|^2 per vortex, kept (in the power scratch) for the sorted copy.
    double* m_ = ws.pr.data();
    double* u_ = ws.pi.data();
    double* rho = ws.rho.data();
    for (std::size_t j = 0; j < n; ++j) { // vectorised (-fno-math-errno for this file)
        const double x = v.re[j], y = v.im[j], z2 = x * x + y * y;
        const double rho2 = R2 / z2;
        m_[j] = rho2, u_[j] = R / z2;
        rho[j] = std::sqrt(rho2);
    }
    // Shell of each vortex.
    for (std::size_t j = 0; j < n; ++j) {
        const double rho2 = m_[j];
        const int b = rho2 >= 1.0 ? 0 : rho2 < 0x1p-62 ? k_shells - 1 : minus_ilogb(rho2);
        ws.shell[j] = static_cast<unsigned char>(b);
    }
    // Counting sort of the vortices by shell (stable: source order within a shell).
    std::size_t* start = ws.start.data();
    std::fill_n(start, k_shells + 2, std::size_t{0});
    for (std::size_t j = 0; j < n; ++j) ++start[ws.shell[j] + 2];
    for (int b = 0; b < k_shells; ++b) start[b + 2] += start[b + 1];
    for (std::size_t j = 0; j < n; ++j) ws.perm[start[ws.shell[j] + 1]++] = j;
    // now start[b] = first sorted vortex of shell b, start[k_shells] = n
    // The largest rho of each shell (exact, from the data), over its sorted range (a running
    // max per vortex in shell_max[b] waited on the store of the one before).
    double shell_max[k_shells];
    for (int b = 0; b < k_shells; ++b) {
        double m = 0;
        for (std::size_t t = start[b]; t < start[b + 1]; ++t) m = std::max(m, rho[ws.perm[t]]);
        shell_max[b] = m;
    }
    {
        const std::size_t* __restrict pm = ws.perm.data();
        double* __restrict sx = ws.sx.data();
        double* __restrict sy = ws.sy.data();
        double* __restrict sg = ws.sg.data();
        double* __restrict swx = ws.swx.data();
        double* __restrict swy = ws.swy.data();
        double* __restrict sur = ws.sur.data();
        double* __restrict sui = ws.sui.data();
        double* __restrict svr = ws.svr.data();
        double* __restrict svi = ws.svi.data();
#pragma omp simd
        for (std::size_t t = 0; t < n; ++t) {
            const std::size_t j = pm[t];
            const double x = v.re[j], y = v.im[j];
            const double m = m_[j], u = u_[j]; // as wake_sums_reference: w = m z
            sx[t] = x, sy[t] = y, sg[t] = gamma[j];
            swx[t] = m * x, swy[t] = m * y;
            sur[t] = u * x, sui[t] = u * y;  // u = R / conj z
            svr[t] = u * x, svi[t] = -u * y; // v = R / z
        }
    }
    // Largest rho of the shells b ..., and the suffix moments (S2).
    double* rho_max = ws.rho_max.data();
    rho_max[k_shells] = 0;
    for (int b = k_shells - 1; b >= 0; --b) rho_max[b] = std::max(rho_max[b + 1], shell_max[b]);
    double* C_re = ws.C_re.data();
    double* C_im = ws.C_im.data();
    // Rows of C: whole chunks of k_mlanes terms (pmax rounded up), the last row (k_shells) zero.
    const std::size_t P = (static_cast<std::size_t>(pmax) + k_mlanes - 1) / k_mlanes * k_mlanes;
    double* acc_re = C_re + k_shells * P; // running suffix sums, in the zero row until the end
    double* acc_im = C_im + k_shells * P;
    std::fill_n(acc_re, P, 0.0), std::fill_n(acc_im, P, 0.0);
    int first_expanded = k_shells; // the nearest shell any target expands
    int slot[k_shells + 1];        // row of C per shell: an empty shell has its successor's sums
    slot[k_shells] = k_shells;
    for (std::size_t t = 0; t < n; ++t) {
        const double rt = ws.rho[ws.perm[t]];
        int b = 0;
        while (b < k_shells && rt * rho_max[b] > k_tau_max) ++b;
        ws.bs[t] = b;
        ws.terms[t] = b < k_shells ? term_table(rt * rho_max[b]) : 0;
        first_expanded = std::min(first_expanded, b);
    }
    for (std::size_t t = n; t < n + k_lanes; ++t) ws.bs[t] = k_shells, ws.terms[t] = 0;
    for (int b = k_shells - 1; b >= first_expanded; --b) {
        if (start[b] == start[b + 1]) { // empty: no moments to add
            slot[b] = slot[b + 1];
            continue;
        }
        // Shell b serves targets t with tau_tk <= min(rho_t rho_max[b], k_tau_max), rho_t <=
        // rho_max[0]: its terms beyond P(that tau) are below the bound for every target.
        const int Pb = term_table(std::min(rho_max[0] * rho_max[b], k_tau_max));
        const int chunks = (Pb + static_cast<int>(k_mlanes) - 1) / static_cast<int>(k_mlanes);
        fn.moments(ws.svr.data(), ws.svi.data(), ws.sg.data(), start[b], start[b + 1], chunks,
                   acc_re, acc_im);
        slot[b] = b;
        std::copy_n(acc_re, P, C_re + static_cast<std::size_t>(b) * P);
        std::copy_n(acc_im, P, C_im + static_cast<std::size_t>(b) * P);
    }
    std::fill_n(acc_re, P, 0.0), std::fill_n(acc_im, P, 0.0); // row k_shells: zero again
    const ShellView sv{ws.sx.data(),  ws.sy.data(),        ws.sg.data(),  ws.swx.data(),
                       ws.swy.data(), ws.sur.data(),       ws.sui.data(), start,
                       ws.bs.data(),  ws.terms.data(),     slot,          C_re,
                       C_im,          static_cast<int>(P), 1.0 / R,       n};
    // The sorted targets past n are copies of vortex 0 whose results are dropped.
    for (std::size_t t = n; t < n + k_lanes; ++t) {
        ws.sx[t] = ws.sx[0], ws.sy[t] = ws.sy[0], ws.sg[t] = 0;
        ws.swx[t] = ws.swx[0], ws.swy[t] = ws.swy[0], ws.sur[t] = 0, ws.sui[t] = 0;
    }
    double* tr = ws.t_re.data();
    double* ti = ws.t_im.data();
    const std::size_t ng = (n + k_lanes - 1) / k_lanes;
    if (parallel) {
#pragma omp parallel num_threads(threads)
        {
#pragma omp for schedule(dynamic, 1) nowait
            for (std::size_t I = 0; I < nb; ++I) fn.task(I, nb, n, B, src, row, col);
#pragma omp for schedule(dynamic, 16)
            for (std::size_t gi = 0; gi < ng; ++gi) fn.images(sv, gi * k_lanes, tr, ti);
        }
    } else { // no parallel region: a team of one costs microseconds (libgomp allocates it)
        for (std::size_t I = 0; I < nb; ++I) fn.task(I, nb, n, B, src, row, col);
        for (std::size_t gi = 0; gi < ng; ++gi) fn.images(sv, gi * k_lanes, tr, ti);
    }
    for (std::size_t t = 0; t < n; ++t) T_re[ws.perm[t]] = tr[t], T_im[ws.perm[t]] = ti[t];
    // Block J: its row part, then the column parts of the pairs (I, J), I = 0 ... J-1, in order.
    for (std::size_t J = 0; J < nb; ++J) {
        const std::size_t nJ = std::min(B, n - J * B), j0 = J * B;
        const double* __restrict r = reduce_block(row, col, J, nb, a_count * B);
        const double* __restrict xs = v.re + j0;
        const double* __restrict ys = v.im + j0;
        const double* __restrict tre = T_re + j0;
        const double* __restrict tim = T_im + j0;
        double* __restrict kre = K_re + j0;
        double* __restrict kim = K_im + j0;
#pragma omp simd // (restrict: scalar divisions before, a fifth of this function's time)
        for (std::size_t k = 0; k < nJ; ++k) {
            const double x = xs[k], y = ys[k], z2 = x * x + y * y;
            // (K): K = V + (R^2 conj(T) / z - sum G) / z, 1/z = conj(z) / |z|^2.
            const double izr = x / z2, izi = -y / z2;
            const double tr_ = tre[k], ti_ = -tim[k]; // conj T
            const double ar = R2 * (tr_ * izr - ti_ * izi) - c0;
            const double ai = R2 * (tr_ * izi + ti_ * izr);
            kre[k] = r[a_vr * B + k] + (ar * izr - ai * izi);
            kim[k] = r[a_vi * B + k] + (ar * izi + ai * izr);
        }
    }
}

#define WS_ENTRY(suffix, attr, isa)                                                                \
    attr void wake_sums_##suffix(PointsView v, const double* gamma, double R, double* K_re,        \
                                 double* K_im, double* T_re, double* T_im, int threads,            \
                                 WakeSumsWorkspace& ws) {                                          \
        wake_sums_body<isa>(v, gamma, R, K_re, K_im, T_re, T_im, threads, ws);                     \
    }
WS_ENTRY(v0, , 0)
WS_ENTRY(v3, WAKESWEEP_TARGET_V3, 1)
WS_ENTRY(v4, WAKESWEEP_TARGET_V4, 2)

} // namespace

void wake_sums(PointsView v, const double* gamma, double R, double* K_re, double* K_im,
               double* T_re, double* T_im, int threads_in, WakeSumsWorkspace* ws_in) {
    const std::size_t n = v.n;
    if (n == 0) return;
    WakeSumsWorkspace local;
    WakeSumsWorkspace& ws = ws_in != nullptr ? *ws_in : local;
    switch (kernel_isa()) {
    case KernelIsa::x86_64_v4:
        return wake_sums_v4(v, gamma, R, K_re, K_im, T_re, T_im, threads_in, ws);
    case KernelIsa::x86_64_v3:
        return wake_sums_v3(v, gamma, R, K_re, K_im, T_re, T_im, threads_in, ws);
    case KernelIsa::baseline:
        break;
    }
    wake_sums_v0(v, gamma, R, K_re, K_im, T_re, T_im, threads_in, ws);
}

} // namespace wakesweep::model
