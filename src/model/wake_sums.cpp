#include "wakesweep/model/wake_sums.hpp"

#include "kernel_targets.hpp"

#include <algorithm>
#include <cmath>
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
    double* __restrict c_vr = col + a_vr * k_block;
    double* __restrict c_vi = col + a_vi * k_block;
    (void)c_vr, (void)c_vi;
    std::size_t i = 0;
    if constexpr (G == 4)
        for (; i + 4 <= nt; i += 4) WS_GROUP(WS_LIST4, WS_RED4, cols)
    if constexpr (G >= 2)
        for (; i + 2 <= nt; i += 2) WS_GROUP(WS_LIST2, WS_RED2, cols)
    for (; i < nt; ++i) WS_GROUP(WS_LIST1, WS_RED1, cols)
}

// The pairs within one block (row zeroed), each unordered pair once: targets i ... i+3 against
// the vortices after them (both ways: their column parts go to the same row buffer, at other
// vortices), then the ordered pairs within the group of four; the last nt % 4 ordered.
WAKESWEEP_INLINE void diag_pairs(const double* __restrict ts, std::size_t nt, std::size_t k_block,
                                 double* __restrict row) {
    std::size_t i = 0;
    for (; i + 4 <= nt; i += 4) {
        {
            const double* __restrict ss = ts + i + 4;
            const std::size_t ns = nt - i - 4;
            double* __restrict c_vr = row + a_vr * k_block + i + 4;
            double* __restrict c_vi = row + a_vi * k_block + i + 4;
            WS_GROUP(WS_LIST4, WS_RED4, true)
        }
        {
            const double* __restrict ss = ts + i;
            constexpr std::size_t ns = 4;
            double *c_vr = nullptr, *c_vi = nullptr; // unused (no column parts)
            (void)c_vr, (void)c_vi;
            WS_GROUP(WS_LIST4, WS_RED4, false)
        }
    }
    const double* __restrict ss = ts + i;
    const std::size_t ns = nt - i;
    double *c_vr = nullptr, *c_vi = nullptr;
    (void)c_vr, (void)c_vi;
    for (; i < nt; ++i) WS_GROUP(WS_LIST1, WS_RED1, false)
}

// Slot of the column part of block pair (I, J > I): row-major over I < J.
inline std::size_t pair_slot(std::size_t I, std::size_t J, std::size_t nb) {
    return I * nb - I * (I + 1) / 2 + (J - I - 1);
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
    diag_pairs(ts, nI, B, rI);
    for (std::size_t J = I + 1; J < nb; ++J) {
        const std::size_t nJ = std::min(B, n - J * B);
        double* c = col + pair_slot(I, J, nb) * a_count * B;
        std::fill_n(c, a_count * B, 0.0);
        block_pairs<G, true>(ts, nI, src + J * s_count * B, nJ, B, rI, c);
    }
}

// ---- The image sums T ((T), S1-S3 of the header): shells about the centre. ----

// Shell of a vortex: b = -ilogb(rho^2), rho^2 in [2^-b, 2^(1-b)) (a factor sqrt 2 in rho per
// shell), 0 for rho >= 1 (on the circle); the last shell holds every vortex beyond 2^31 R.
constexpr int k_shells = 64;
constexpr std::size_t k_lanes = 8; // targets per Horner group (one SIMD register on AVX-512)

// Moments of the sorted vortices [b0, b1) (one shell) for p = 1 ... P (S2 of the header), into
// c_re/c_im: c_p = sum_k G_k v_k^p, v_k = R / z_k, accumulated in source order (vectorised over
// sources).
WAKESWEEP_INLINE void shell_moments_body(const double* __restrict vr, const double* __restrict vi,
                                         const double* __restrict g, std::size_t b0, std::size_t b1,
                                         int P, double* __restrict pr, double* __restrict pi,
                                         double* __restrict c_re, double* __restrict c_im) {
    for (std::size_t k = b0; k < b1; ++k) pr[k] = g[k] * vr[k], pi[k] = g[k] * vi[k];
    for (int p = 0; p < P; ++p) {
        double sr = 0, si = 0;
#pragma omp simd reduction(+ : sr, si)
        for (std::size_t k = b0; k < b1; ++k) {
            sr += pr[k], si += pi[k];
            const double nr = pr[k] * vr[k] - pi[k] * vi[k];
            const double ni = pr[k] * vi[k] + pi[k] * vr[k];
            pr[k] = nr, pi[k] = ni;
        }
        c_re[p] = sr, c_im[p] = si;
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
    const double *C_re, *C_im;       // suffix moments, k_pmax per shell
    int pmax;
    double inv_R;
    std::size_t n; // targets past n (padding of the last group) have no direct part
};

WAKESWEEP_INLINE void image_group_body(const ShellView& s, std::size_t t0, double* __restrict T_re,
                                       double* __restrict T_im) {
    int P = 0;
    std::size_t off[k_lanes];
    double sr[k_lanes], si[k_lanes], ur[k_lanes], ui[k_lanes];
    for (std::size_t l = 0; l < k_lanes; ++l) {
        const std::size_t t = t0 + l;
        // Direct part: the sources of the shells before bs[t] (T).
        const std::size_t ne = t < s.n ? s.start[s.bs[t]] : 0;
        const double wx = s.wx[t], wy = s.wy[t];
        double dr_ = 0, di_ = 0;
#pragma omp simd reduction(+ : dr_, di_)
        for (std::size_t k = 0; k < ne; ++k) {
            const double dr = wx - s.x[k], di = wy - s.y[k];
            const double q = s.g[k] / (dr * dr + di * di + k_tiny);
            dr_ += q * dr, di_ -= q * di;
        }
        T_re[t] = dr_, T_im[t] = di_;
        P = std::max(P, s.terms[t]);
        off[l] = static_cast<std::size_t>(s.bs[t]) * static_cast<std::size_t>(s.pmax);
        ur[l] = s.ur[t], ui[l] = s.ui[t];
    }
    if (P == 0) return;
    // Horner over the group with its largest term count (more terms only lower the remainder).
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
                    double*, double*, double*, double*);
    void (*images)(const ShellView&, std::size_t, double*, double*);
};

#define WS_ISA_FNS(suffix, attr, G)                                                                \
    attr void task_##suffix(std::size_t I, std::size_t nb, std::size_t n, std::size_t B,           \
                            const double* src, double* row, double* col) {                         \
        task_body<G>(I, nb, n, B, src, row, col);                                                  \
    }                                                                                              \
    attr void moments_##suffix(const double* vr, const double* vi, const double* g,                \
                               std::size_t b0, std::size_t b1, int P, double* pr, double* pi,      \
                               double* c_re, double* c_im) {                                       \
        shell_moments_body(vr, vi, g, b0, b1, P, pr, pi, c_re, c_im);                              \
    }                                                                                              \
    attr void images_##suffix(const ShellView& s, std::size_t t0, double* T_re, double* T_im) {    \
        image_group_body(s, t0, T_re, T_im);                                                       \
    }

// Four targets per source load in every build (measured: the baseline build with 16 SSE
// registers spills, yet two or one targets were 10-20 % slower).
WS_ISA_FNS(v0, , 4)
WS_ISA_FNS(v3, WAKESWEEP_TARGET_V3, 4)
WS_ISA_FNS(v4, WAKESWEEP_TARGET_V4, 4)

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
        const int i = static_cast<int>(std::ceil(tau * (k_ptab / k_tau_max)));
        return p[std::min(std::max(i, 0), k_ptab)];
    }
};

// Below this many vortices every image sum is direct (the moments would cost more).
constexpr std::size_t k_expand_min = 64;

struct Sizes {
    std::size_t src, row, col;
};
Sizes sizes_for(std::size_t n) {
    const std::size_t B = block_size(n), nb = (n + B - 1) / B;
    return {nb * s_count * B, nb * a_count * B, nb * (nb - 1) / 2 * a_count * B};
}

template <class V>
void grow(V& v, std::size_t n) {
    if (v.size() < n) v.resize(n);
}

} // namespace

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
    const std::size_t pmax = static_cast<std::size_t>(terms_for(k_tau_max));
    grow(C_re, (k_shells + 1) * pmax), grow(C_im, (k_shells + 1) * pmax);
    grow(start, k_shells + 2), grow(rho_max, k_shells + 1);
    capacity = std::max(capacity, n);
}

void wake_sums(PointsView v, const double* gamma, double R, double* K_re, double* K_im,
               double* T_re, double* T_im, int threads_in, WakeSumsWorkspace* ws_in) {
    const std::size_t n = v.n;
    if (n == 0) return;
    WakeSumsWorkspace local;
    WakeSumsWorkspace& ws = ws_in != nullptr ? *ws_in : local;
    const std::size_t B = block_size(n), nb = (n + B - 1) / B;
    {
        // Grows only for a size above every earlier one (none after reserve(n_max)).
        const Sizes s = sizes_for(n);
        if (n > ws.capacity || ws.src.size() < s.src || ws.col.size() < s.col ||
            ws.row.size() < s.row)
            ws.reserve(std::max(n, ws.capacity + ws.capacity / 2));
    }
    static const TermTable term_table;
    const int pmax = terms_for(k_tau_max);
    const double R2 = R * R;
    double* src = ws.src.data();
    double c0 = 0; // sum G ((K))
    for (std::size_t j = 0; j < n; ++j) {
        double* s = src + (j / B) * s_count * B + j % B;
        const double x = v.re[j], y = v.im[j], g = gamma[j], z2 = x * x + y * y;
        s[s_x * B] = x, s[s_y * B] = y, s[s_g * B] = g;
        c0 += g;
        const double rho2 = R2 / z2;
        ws.rho[j] = std::sqrt(rho2);
        ws.shell[j] = static_cast<unsigned char>(rho2 >= 1.0      ? 0
                                                 : rho2 < 0x1p-62 ? k_shells - 1
                                                                  : -std::ilogb(rho2));
    }
    // Counting sort of the vortices by shell (stable: source order within a shell).
    std::size_t* start = ws.start.data();
    std::fill_n(start, k_shells + 2, std::size_t{0});
    for (std::size_t j = 0; j < n; ++j) ++start[ws.shell[j] + 2];
    for (int b = 0; b < k_shells; ++b) start[b + 2] += start[b + 1];
    for (std::size_t j = 0; j < n; ++j) ws.perm[start[ws.shell[j] + 1]++] = j;
    // now start[b] = first sorted vortex of shell b, start[k_shells] = n
    const bool expand = n >= k_expand_min;
    for (std::size_t t = 0; t < n; ++t) {
        const std::size_t j = ws.perm[t];
        const double x = v.re[j], y = v.im[j], z2 = x * x + y * y;
        const double m = R2 / z2, u = R / z2; // as wake_sums_reference: w = m z
        ws.sx[t] = x, ws.sy[t] = y, ws.sg[t] = gamma[j];
        ws.swx[t] = m * x, ws.swy[t] = m * y;
        ws.sur[t] = u * x, ws.sui[t] = u * y;  // u = R / conj z
        ws.svr[t] = u * x, ws.svi[t] = -u * y; // v = R / z
    }
    // Largest rho of the shells b ... (exact, from the data), and the suffix moments (S2).
    double* rho_max = ws.rho_max.data();
    rho_max[k_shells] = 0;
    for (int b = k_shells - 1; b >= 0; --b) {
        double r = rho_max[b + 1];
        for (std::size_t t = start[b]; t < start[b + 1]; ++t) r = std::max(r, ws.rho[ws.perm[t]]);
        rho_max[b] = r;
    }
    static const IsaFns fns[3] = {{task_v0, moments_v0, images_v0},
                                  {task_v3, moments_v3, images_v3},
                                  {task_v4, moments_v4, images_v4}};
    const IsaFns& fn = fns[static_cast<int>(kernel_isa())];
    double* C_re = ws.C_re.data();
    double* C_im = ws.C_im.data();
    const std::size_t P = static_cast<std::size_t>(pmax);
    std::fill_n(C_re + k_shells * P, P, 0.0), std::fill_n(C_im + k_shells * P, P, 0.0);
    int first_expanded = k_shells; // the nearest shell any target expands
    for (std::size_t t = 0; t < n; ++t) {
        const double rt = ws.rho[ws.perm[t]];
        int b = 0;
        if (!expand) b = k_shells;
        while (b < k_shells && rt * rho_max[b] > k_tau_max) ++b;
        ws.bs[t] = b;
        ws.terms[t] = b < k_shells ? term_table(rt * rho_max[b]) : 0;
        first_expanded = std::min(first_expanded, b);
    }
    for (std::size_t t = n; t < n + k_lanes; ++t) ws.bs[t] = k_shells, ws.terms[t] = 0;
    for (int b = k_shells - 1; b >= first_expanded; --b) {
        double* cr = C_re + static_cast<std::size_t>(b) * P;
        double* ci = C_im + static_cast<std::size_t>(b) * P;
        // Shell b serves targets t with tau_tk <= min(rho_t rho_max[b], k_tau_max), rho_t <=
        // rho_max[0]: its terms beyond P(that tau) are below the bound for every target.
        const int Pb = term_table(std::min(rho_max[0] * rho_max[b], k_tau_max));
        fn.moments(ws.svr.data(), ws.svi.data(), ws.sg.data(), start[b], start[b + 1], Pb,
                   ws.pr.data(), ws.pi.data(), cr, ci);
        for (std::size_t p = static_cast<std::size_t>(Pb); p < P; ++p) cr[p] = ci[p] = 0;
        for (std::size_t p = 0; p < P; ++p) cr[p] += cr[P + p], ci[p] += ci[P + p];
    }
    const ShellView sv{ws.sx.data(),  ws.sy.data(),  ws.sg.data(), ws.swx.data(), ws.swy.data(),
                       ws.sur.data(), ws.sui.data(), start,        ws.bs.data(),  ws.terms.data(),
                       C_re,          C_im,          pmax,         1.0 / R,       n};
    // The sorted targets past n are copies of vortex 0 whose results are dropped.
    for (std::size_t t = n; t < n + k_lanes; ++t) {
        ws.sx[t] = ws.sx[0], ws.sy[t] = ws.sy[0], ws.sg[t] = 0;
        ws.swx[t] = ws.swx[0], ws.swy[t] = ws.swy[0], ws.sur[t] = 0, ws.sui[t] = 0;
    }
    const int threads = threads_in > 0 ? threads_in : omp_get_max_threads();
    // The same threshold as cauchy_sum: from 5e5 pairs.
    const bool parallel = threads > 1 && nb > 1 && n * n >= 250000;
    double* row = ws.row.data();
    double* col = ws.col.data();
    double* tr = ws.t_re.data();
    double* ti = ws.t_im.data();
    const std::size_t ng = (n + k_lanes - 1) / k_lanes;
#pragma omp parallel num_threads(threads) if (parallel)
    {
#pragma omp for schedule(dynamic, 1) nowait
        for (std::size_t I = 0; I < nb; ++I) fn.task(I, nb, n, B, src, row, col);
#pragma omp for schedule(dynamic, 16)
        for (std::size_t gi = 0; gi < ng; ++gi) fn.images(sv, gi * k_lanes, tr, ti);
    }
    for (std::size_t t = 0; t < n; ++t) T_re[ws.perm[t]] = tr[t], T_im[ws.perm[t]] = ti[t];
    // Block J: its row part, then the column parts of the pairs (I, J), I = 0 ... J-1, in order.
    for (std::size_t J = 0; J < nb; ++J) {
        const std::size_t nJ = std::min(B, n - J * B);
        double* r = row + J * a_count * B;
        for (std::size_t I = 0; I < J; ++I) {
            const double* c = col + pair_slot(I, J, nb) * a_count * B;
            for (std::size_t m = 0; m < a_count * B; ++m) r[m] += c[m];
        }
        for (std::size_t k = 0; k < nJ; ++k) {
            const std::size_t j = J * B + k;
            const double x = v.re[j], y = v.im[j], z2 = x * x + y * y;
            // (K): K = V + (R^2 conj(T) / z - sum G) / z, 1/z = conj(z) / |z|^2.
            const double izr = x / z2, izi = -y / z2;
            const double tr_ = T_re[j], ti_ = -T_im[j]; // conj T
            const double ar = R2 * (tr_ * izr - ti_ * izi) - c0;
            const double ai = R2 * (tr_ * izi + ti_ * izr);
            K_re[j] = r[a_vr * B + k] + (ar * izr - ai * izi);
            K_im[j] = r[a_vi * B + k] + (ar * izi + ai * izr);
        }
    }
}

} // namespace wakesweep::model
