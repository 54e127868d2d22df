#include "wakesweep/model/wake_sums.hpp"

#include "kernel_targets.hpp"

#include <algorithm>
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
    constexpr std::size_t k_crossover = 1200;
    return n >= k_crossover;
}

namespace {

// Per-vortex arrays of a block, in this order, each k_block long: x, y, G, G x, -G y (G conj z),
// G |z|^2, m = |z|^2 - R^2.
enum : std::size_t { s_x, s_y, s_g, s_wx, s_wy, s_gz2, s_m, s_count };
// Accumulated parts of a vortex, each k_block long:
//   V = sum G_k conj(d) / |d|^2 (vortex part of K), B1 + i B2 = sum G_k conj(z_k) b,
//   B3 = sum G_k |z_k|^2 b, B4 = sum G_k b  (b = 1 / |H|^2), from which (wake_sums)
//   K = V + R^2 (B1 + i B2) - conj(z) B3,   T = R^2 B4 conj(z) - |z|^2 (B1 + i B2).
enum : std::size_t { a_vr, a_vi, a_b1, a_b2, a_b3, a_b4, a_count };

// Guards of the divisor against a coincident pair (|d|^2 = 0: i = j, or two vortices at one
// point) and a vortex on the circle (|H|^2 = 0, which the model never makes): 1e-150 replaces
// 0, so a = 1/|d|^2 is finite (it multiplies d = 0), b = 1/|H|^2 stays right, and no select
// follows the division (the AVX2 and baseline builds stay vectorised). Bit for bit the plain
// quotient for |d|^2, |H|^2 >= 1e-150 (distances above 1e-75).
constexpr double k_tiny = 1e-150;

// The pair (target t, source k). |H|^2 = |R^2 - conj(z_t) z_k|^2 = R^2 |d|^2 + m_t m_k (exact
// identity; both terms positive outside the circle, so no cancellation), one division for both:
// q = 1 / (|d|^2 |H|^2), a = |H|^2 q = 1/|d|^2, b = |d|^2 q = 1/|H|^2.
#define WS_PAIR(t)                                                                                 \
    const double dr##t = x##t - xk, di##t = y##t - yk;                                             \
    const double d2##t = std::max(dr##t * dr##t + di##t * di##t, k_tiny);                          \
    const double h2##t = std::max(R2 * d2##t + m##t * mk, k_tiny);                                 \
    WS_RECIPROCALS(t)

// One division (q = 1 / (|d|^2 |H|^2), a = |H|^2 q, b = |d|^2 q) where the divider bounds
// the loop, two where the multipliers do (a = 1/|d|^2, b = 1/|H|^2: three multiplications
// fewer per pair).
#define WS_RECIPROCALS(t)                                                                          \
    double a##t, b##t;                                                                             \
    if constexpr (one_div) {                                                                       \
        const double q##t = 1.0 / (d2##t * h2##t);                                                 \
        a##t = h2##t * q##t, b##t = d2##t * q##t;                                                  \
    } else {                                                                                       \
        a##t = 1.0 / d2##t, b##t = 1.0 / h2##t;                                                    \
    }

// What source k adds to target t.
#define WS_ROW(t)                                                                                  \
    {                                                                                              \
        const double ga = gk * a##t;                                                               \
        vr##t += ga * dr##t;                                                                       \
        vi##t -= ga * di##t;                                                                       \
        b1##t += b##t * wxk;                                                                       \
        b2##t += b##t * wyk;                                                                       \
        b3##t += b##t * gz2k;                                                                      \
        b4##t += b##t * gk;                                                                        \
    }

// What target t adds to source k (d_kt = -d_tk).
#define WS_COL(t)                                                                                  \
    {                                                                                              \
        const double ga = g##t * a##t;                                                             \
        cvr -= ga * dr##t;                                                                         \
        cvi += ga * di##t;                                                                         \
        cb1 += b##t * wx##t;                                                                       \
        cb2 += b##t * wy##t;                                                                       \
        cb3 += b##t * gz2##t;                                                                      \
        cb4 += b##t * g##t;                                                                        \
    }

#define WS_LOAD_TARGET(t)                                                                          \
    const double x##t = ts[s_x * k_block + i + t], y##t = ts[s_y * k_block + i + t];               \
    const double g##t = ts[s_g * k_block + i + t], wx##t = ts[s_wx * k_block + i + t];             \
    const double wy##t = ts[s_wy * k_block + i + t], gz2##t = ts[s_gz2 * k_block + i + t];         \
    const double m##t = ts[s_m * k_block + i + t];                                                 \
    double vr##t = 0, vi##t = 0, b1##t = 0, b2##t = 0, b3##t = 0, b4##t = 0;                       \
    (void)g##t, (void)wx##t, (void)wy##t, (void)gz2##t;

#define WS_STORE_ROW(t)                                                                            \
    row[a_vr * k_block + i + t] += vr##t, row[a_vi * k_block + i + t] += vi##t;                    \
    row[a_b1 * k_block + i + t] += b1##t, row[a_b2 * k_block + i + t] += b2##t;                    \
    row[a_b3 * k_block + i + t] += b3##t, row[a_b4 * k_block + i + t] += b4##t;

#define WS_LOAD_SOURCE                                                                             \
    const double xk = ss[s_x * k_block + k], yk = ss[s_y * k_block + k];                           \
    const double gk = ss[s_g * k_block + k], wxk = ss[s_wx * k_block + k];                         \
    const double wyk = ss[s_wy * k_block + k], gz2k = ss[s_gz2 * k_block + k];                     \
    const double mk = ss[s_m * k_block + k];

constexpr std::size_t k_block_small = 256;

// Block size: 256 (the sources of a block, 14 KiB, and its column parts, 12 KiB, stay in L1),
// larger from N = 8192 on so that there are at most 32 blocks (528 tasks) and the column
// buffers stay at 48 bytes per vortex per block.
std::size_t block_size(std::size_t n) {
    if (n <= 32 * k_block_small) return k_block_small;
    return (n / 32 + 8) / 8 * 8;
}

#define WS_PRAGMA_(...) _Pragma(#__VA_ARGS__)
#define WS_PRAGMA(...) WS_PRAGMA_(__VA_ARGS__)
#define WS_LIST4(M) M(0) M(1) M(2) M(3)
#define WS_LIST2(M) M(0) M(1)
#define WS_LIST1(M) M(0)
#define WS_RED1 vr0, vi0, b10, b20, b30, b40
#define WS_RED2 WS_RED1, vr1, vi1, b11, b21, b31, b41
#define WS_RED4 WS_RED2, vr2, vi2, b12, b22, b32, b42, vr3, vi3, b13, b23, b33, b43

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
                double cvr = 0, cvi = 0, cb1 = 0, cb2 = 0, cb3 = 0, cb4 = 0;                       \
                LIST(WS_COL)                                                                       \
                c_vr[k] += cvr, c_vi[k] += cvi, c_b1[k] += cb1, c_b2[k] += cb2;                    \
                c_b3[k] += cb3, c_b4[k] += cb4;                                                    \
            }                                                                                      \
        }                                                                                          \
        LIST(WS_STORE_ROW)                                                                         \
    }

// The pairs of the targets (nt vortices at ts) and the sources (ns at ss), G targets at a
// time: row parts added to row; with `cols` (the unordered pairs of blocks I < J), the column
// parts of the sources added to col, else (a diagonal block, ss = ts) the ordered pairs.
template <std::size_t G, bool one_div, bool cols>
WAKESWEEP_INLINE void block_pairs(const double* __restrict ts, std::size_t nt,
                                  const double* __restrict ss, std::size_t ns, double R2,
                                  std::size_t k_block, double* __restrict row,
                                  double* __restrict col) {
    double* __restrict c_vr = col + a_vr * k_block;
    double* __restrict c_vi = col + a_vi * k_block;
    double* __restrict c_b1 = col + a_b1 * k_block;
    double* __restrict c_b2 = col + a_b2 * k_block;
    double* __restrict c_b3 = col + a_b3 * k_block;
    double* __restrict c_b4 = col + a_b4 * k_block;
    (void)c_vr, (void)c_vi, (void)c_b1, (void)c_b2, (void)c_b3, (void)c_b4;
    std::size_t i = 0;
    if constexpr (G == 4)
        for (; i + 4 <= nt; i += 4) WS_GROUP(WS_LIST4, WS_RED4, cols)
    if constexpr (G >= 2)
        for (; i + 2 <= nt; i += 2) WS_GROUP(WS_LIST2, WS_RED2, cols)
    for (; i < nt; ++i) WS_GROUP(WS_LIST1, WS_RED1, cols)
}

// Task I: its diagonal block, then its pairs with J = I+1 ... in order.
template <std::size_t G, bool one_div>
WAKESWEEP_INLINE void task_body(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,
                                double R2, const double* src, double* row, double* col) {
    const std::size_t nI = std::min(B, n - I * B);
    const double* ts = src + I * s_count * B;
    double* rI = row + I * a_count * B;
    std::fill_n(rI, a_count * B, 0.0);
    block_pairs<G, one_div, false>(ts, nI, ts, nI, R2, B, rI, nullptr);
    for (std::size_t J = I + 1; J < nb; ++J) {
        const std::size_t nJ = std::min(B, n - J * B);
        // Slot of pair (I, J): row-major over I < J.
        const std::size_t slot = I * nb - I * (I + 1) / 2 + (J - I - 1);
        double* c = col + slot * a_count * B;
        std::fill_n(c, a_count * B, 0.0);
        block_pairs<G, one_div, true>(ts, nI, src + J * s_count * B, nJ, R2, B, rI, c);
    }
}

// Four targets per source load; one division per pair for AVX2 and the baseline (where the
// divider bounds the loop), two for AVX-512 (where the multipliers do): measured on the
// development machine (docs/performance.md).
using TaskFn = void (*)(std::size_t, std::size_t, std::size_t, std::size_t, double, const double*,
                        double*, double*);

void task_v0(std::size_t I, std::size_t nb, std::size_t n, std::size_t B, double R2,
             const double* src, double* row, double* col) {
    task_body<4, true>(I, nb, n, B, R2, src, row, col);
}
WAKESWEEP_TARGET_V3
void task_v3(std::size_t I, std::size_t nb, std::size_t n, std::size_t B, double R2,
             const double* src, double* row, double* col) {
    task_body<4, true>(I, nb, n, B, R2, src, row, col);
}
WAKESWEEP_TARGET_V4
void task_v4(std::size_t I, std::size_t nb, std::size_t n, std::size_t B, double R2,
             const double* src, double* row, double* col) {
    task_body<4, false>(I, nb, n, B, R2, src, row, col);
}

} // namespace

void wake_sums(PointsView v, const double* gamma, double R, double* K_re, double* K_im,
               double* T_re, double* T_im, int threads_in, WakeSumsWorkspace* ws_in) {
    const std::size_t n = v.n;
    if (n == 0) return;
    WakeSumsWorkspace local;
    WakeSumsWorkspace& ws = ws_in != nullptr ? *ws_in : local;
    const std::size_t B = block_size(n), nb = (n + B - 1) / B;
    const std::size_t pairs = nb * (nb - 1) / 2;
    if (ws.src.size() < nb * s_count * B) ws.src.resize(nb * s_count * B);
    if (ws.row.size() < nb * a_count * B) ws.row.resize(nb * a_count * B);
    if (ws.col.size() < pairs * a_count * B) ws.col.resize(pairs * a_count * B);
    double* src = ws.src.data();
    const double R2 = R * R;
    for (std::size_t j = 0; j < n; ++j) {
        double* s = src + (j / B) * s_count * B + j % B;
        const double x = v.re[j], y = v.im[j], g = gamma[j], z2 = x * x + y * y;
        s[s_x * B] = x, s[s_y * B] = y, s[s_g * B] = g, s[s_wx * B] = g * x, s[s_wy * B] = -g * y;
        s[s_gz2 * B] = g * z2, s[s_m * B] = z2 - R2;
    }
    const int threads = threads_in > 0 ? threads_in : omp_get_max_threads();
    // The same threshold as cauchy_sum: from 5e5 pairs (about 4e5 here at 3 sums per pair).
    const bool parallel = threads > 1 && nb > 1 && n * n >= 250000;
    static const TaskFn fn[3] = {task_v0, task_v3, task_v4};
    const TaskFn task = fn[static_cast<int>(kernel_isa())];
    double* row = ws.row.data();
    double* col = ws.col.data();
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (parallel)
    for (std::size_t I = 0; I < nb; ++I) task(I, nb, n, B, R2, src, row, col);
    // Block J: its row part, then the column parts of the pairs (I, J), I = 0 ... J-1, in order.
    for (std::size_t J = 0; J < nb; ++J) {
        const std::size_t nJ = std::min(B, n - J * B);
        double* r = row + J * a_count * B;
        for (std::size_t I = 0; I < J; ++I) {
            const std::size_t slot = I * nb - I * (I + 1) / 2 + (J - I - 1);
            const double* c = col + slot * a_count * B;
            for (std::size_t m = 0; m < a_count * B; ++m) r[m] += c[m];
        }
        for (std::size_t k = 0; k < nJ; ++k) {
            const std::size_t j = J * B + k;
            const double x = v.re[j], y = v.im[j], z2 = x * x + y * y;
            const double b1 = r[a_b1 * B + k], b2 = r[a_b2 * B + k];
            const double b3 = r[a_b3 * B + k], b4 = r[a_b4 * B + k];
            // K = V + R^2 (B1 + i B2) - conj(z) B3,  T = R^2 B4 conj(z) - |z|^2 (B1 + i B2)
            K_re[j] = r[a_vr * B + k] + R2 * b1 - x * b3;
            K_im[j] = r[a_vi * B + k] + R2 * b2 + y * b3;
            T_re[j] = R2 * b4 * x - z2 * b1;
            T_im[j] = -R2 * b4 * y - z2 * b2;
        }
    }
}

} // namespace wakesweep::model
