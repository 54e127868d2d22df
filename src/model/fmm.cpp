#include "wakesweep/model/fmm.hpp"

#include "kernel_targets.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <omp.h>
#include <vector>

namespace wakesweep::model {

namespace {

constexpr int k_max_terms = 96;    // translations needing more terms are split further
constexpr int k_max_depth = 64;    // deeper nodes stay leaves (coincident points)
constexpr std::size_t k_lanes = 8; // SIMD lanes of the P2M and L2P loops

std::size_t pad(std::size_t p) {
    return (p + k_lanes - 1) / k_lanes * k_lanes;
}

// resize with geometric growth of the capacity. The two sums of a model stage alternate
// between sizes 2n and n, and std::vector grows from the current size: a plain resize then
// reallocated (and the kernel faulted in fresh pages) at every call as n grew.
template <class V>
void size_to(V& v, std::size_t n) {
    if (v.capacity() < n) v.reserve(std::max(n, 2 * v.capacity()));
    v.resize(n);
}

struct BuildPoint {
    double x, y, g;
    std::uint32_t index;
};

// Scratch of a tree build (one per tree: the two are built side by side).
struct BuildScratch {
    std::vector<BuildPoint> pts, tmp;                // points being partitioned
    std::vector<std::uint8_t> code;                  // quadrant of each point
    std::vector<std::array<std::uint32_t, 5>> split; // child boundaries of a level's nodes
    std::size_t bytes() const {
        return (pts.capacity() + tmp.capacity()) * sizeof(BuildPoint) + code.capacity() +
               split.capacity() * 20;
    }
};

// An adaptive quadtree over one point set, nodes in breadth-first order (the children of a
// node are consecutive, levels are contiguous), the points of every node contiguous.
struct Tree {
    std::vector<double> x, y, g;           // points in tree order (g: strengths, sources only)
    std::vector<std::uint32_t> index;      // original index of each tree point
    std::vector<double> cx, cy, r;         // node centre and radius of the disc holding its points
    std::vector<std::uint32_t> begin, end; // node point range
    std::vector<std::int32_t> child;       // first child, -1 for a leaf
    std::vector<std::uint8_t> nchild;      // number of children
    std::vector<std::int32_t> parent;      // -1 for the root
    std::vector<std::size_t> level;        // level L holds nodes [level[L], level[L + 1])

    std::size_t nodes() const { return cx.size(); }
    bool leaf(std::size_t a) const { return child[a] < 0; }
    std::size_t count(std::size_t a) const { return end[a] - begin[a]; }
    int depth() const { return static_cast<int>(level.size()) - 1; }

    void add_node(std::uint32_t b, std::uint32_t e, std::int32_t par) {
        cx.push_back(0.0), cy.push_back(0.0), r.push_back(0.0);
        begin.push_back(b), end.push_back(e);
        child.push_back(-1), nchild.push_back(0), parent.push_back(par);
    }
    void clear_nodes() {
        for (auto* v : {&cx, &cy, &r}) v->clear();
        begin.clear(), end.clear(), child.clear(), nchild.clear(), parent.clear();
        level.clear();
    }
    std::size_t bytes() const {
        return (x.capacity() + y.capacity() + g.capacity() + cx.capacity() + cy.capacity() +
                r.capacity()) *
                   sizeof(double) +
               (index.capacity() + begin.capacity() + end.capacity() + child.capacity() +
                parent.capacity()) *
                   4 +
               nchild.capacity() + level.capacity() * sizeof(std::size_t);
    }
};

// Centre, radius and (unless a leaf) the partition of node a into at most four children.
// The partition is a branch-free count and scatter through the scratch buffer (points fall
// on either side of a centre line at random, which costs std::partition a mispredicted
// branch per point). The bounding box and the radius are exact (min, max), so their SIMD
// reductions give the same bits in any order and any ISA.
WAKESWEEP_INLINE void build_node_body(BuildPoint* __restrict p, BuildPoint* __restrict tmp,
                                      std::uint8_t* __restrict code, std::uint32_t b,
                                      std::uint32_t e, bool may_split, double* __restrict cxyr,
                                      std::uint32_t* __restrict s) {
    double x0 = p[b].x, x1 = x0, y0 = p[b].y, y1 = y0;
#pragma omp simd reduction(min : x0, y0) reduction(max : x1, y1)
    for (std::uint32_t k = b + 1; k < e; ++k) {
        x0 = std::min(x0, p[k].x), x1 = std::max(x1, p[k].x);
        y0 = std::min(y0, p[k].y), y1 = std::max(y1, p[k].y);
    }
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    double r2 = 0.0;
#pragma omp simd reduction(max : r2)
    for (std::uint32_t k = b; k < e; ++k) {
        const double dx = p[k].x - cx, dy = p[k].y - cy;
        r2 = std::max(r2, dx * dx + dy * dy);
    }
    cxyr[0] = cx, cxyr[1] = cy, cxyr[2] = std::sqrt(r2);
    s[0] = s[1] = s[2] = s[3] = s[4] = b;
    const double wx = x1 - x0, wy = y1 - y0;
    if (!may_split || (wx == 0.0 && wy == 0.0)) return;
    // Halve a side only when it is at least half the other: cells stay nearly square.
    // Quadrant q = 2 [x >= cx] + [y >= cy] over the halved sides.
    const std::uint32_t mx = 2.0 * wx >= wy ? 2u : 0u, my = 2.0 * wy >= wx ? 1u : 0u;
#pragma omp simd
    for (std::uint32_t k = b; k < e; ++k)
        code[k] = static_cast<std::uint8_t>((p[k].x >= cx ? mx : 0u) | (p[k].y >= cy ? my : 0u));
    std::uint32_t cnt[4] = {0, 0, 0, 0};
    for (std::uint32_t k = b; k < e; ++k) ++cnt[code[k]];
    std::uint32_t at[4] = {b, b + cnt[0], b + cnt[0] + cnt[1], b + cnt[0] + cnt[1] + cnt[2]};
    s[1] = at[1], s[2] = at[2], s[3] = at[3], s[4] = e;
    for (std::uint32_t k = b; k < e; ++k) tmp[at[code[k]]++] = p[k];
    std::copy(tmp + b, tmp + e, p + b);
}

// Binomial coefficients C(k + l, k) in a (terms x stride) table, symmetric in k and l.
struct Binomials {
    std::vector<double> c;
    int terms = 0;
    std::size_t stride = 0;
    void prepare(int p) {
        if (p == terms) return;
        terms = p;
        stride = pad(static_cast<std::size_t>(p));
        c.assign(stride * stride, 0.0);
        for (std::size_t k = 0; k < stride; ++k)
            for (std::size_t l = 0; l < stride; ++l)
                c[k * stride + l] =
                    (k == 0 || l == 0) ? 1.0 : c[(k - 1) * stride + l] + c[k * stride + l - 1];
    }
    double operator()(std::size_t k, std::size_t l) const { return c[k * stride + l]; }
    const double* row(std::size_t k) const { return c.data() + k * stride; }
};

// z^0 .. z^(n-1) into pr, pi (n padded to a multiple of k_lanes).
WAKESWEEP_INLINE void powers(double zr, double zi, std::size_t n, double* __restrict pr,
                             double* __restrict pi) {
    pr[0] = 1.0, pi[0] = 0.0;
    const std::size_t first = std::min(n, k_lanes);
    for (std::size_t k = 1; k < first; ++k) {
        pr[k] = pr[k - 1] * zr - pi[k - 1] * zi;
        pi[k] = pr[k - 1] * zi + pi[k - 1] * zr;
    }
    if (n <= k_lanes) return;
    // z^8, then blocks of eight from the previous block (short dependency chains)
    const double z8r = pr[7] * zr - pi[7] * zi, z8i = pr[7] * zi + pi[7] * zr;
    for (std::size_t b = k_lanes; b < n; b += k_lanes) {
#pragma omp simd
        for (std::size_t i = 0; i < k_lanes; ++i) {
            const double ar = pr[b - k_lanes + i], ai = pi[b - k_lanes + i];
            pr[b + i] = ar * z8r - ai * z8i;
            pi[b + i] = ar * z8i + ai * z8r;
        }
    }
}

// The far-field loops (P2M, M2M, M2L, L2L, L2P), each written once as an always-inline body
// on plain arrays and compiled for three instruction sets below (kernel_targets.hpp), like the
// near field's direct kernel. A build's results do not depend on the thread count (each node
// is computed by one thread in a fixed order); between builds they differ at round-off level
// (FMA contraction, vector width of the P2M and L2P lanes is fixed at k_lanes).

// Multipole of the n sources at x, y, g about cx, cy (scaled by 1 / r = inv_r): p terms into
// mr, mi. Eight sources at a time in SIMD lanes.
WAKESWEEP_INLINE void p2m_body(const double* __restrict x, const double* __restrict y,
                               const double* __restrict g, std::size_t n, double cx, double cy,
                               double inv_r, std::size_t p, double* __restrict mr,
                               double* __restrict mi) {
    alignas(64) double acc_re[k_max_terms][k_lanes], acc_im[k_max_terms][k_lanes];
    for (std::size_t k = 0; k < p; ++k)
        for (std::size_t i = 0; i < k_lanes; ++i) acc_re[k][i] = 0.0, acc_im[k][i] = 0.0;
    for (std::size_t k0 = 0; k0 < n; k0 += k_lanes) {
        const std::size_t nl = std::min(k_lanes, n - k0);
        alignas(64) double wr[k_lanes] = {}, wi[k_lanes] = {}, pr[k_lanes] = {}, pi[k_lanes] = {};
        for (std::size_t i = 0; i < nl; ++i) {
            wr[i] = (x[k0 + i] - cx) * inv_r, wi[i] = (y[k0 + i] - cy) * inv_r;
            pr[i] = g[k0 + i];
        }
        for (std::size_t k = 0; k < p; ++k) {
#pragma omp simd
            for (std::size_t i = 0; i < k_lanes; ++i) {
                acc_re[k][i] += pr[i], acc_im[k][i] += pi[i];
                const double t = pr[i] * wr[i] - pi[i] * wi[i];
                pi[i] = pr[i] * wi[i] + pi[i] * wr[i];
                pr[i] = t;
            }
        }
    }
    for (std::size_t k = 0; k < p; ++k) {
        double sr = 0.0, si = 0.0;
        for (std::size_t i = 0; i < k_lanes; ++i) sr += acc_re[k][i], si += acc_im[k][i];
        mr[k] = sr, mi[k] = si;
    }
}

// m_k(parent) += sum_{i<=k} C(k, i) d^(k-i) s^i m_i(child), d = dx + i dy (child centre
// relative to the parent's, over the parent's radius), s = r_child / r_parent. Vectorised over
// k for each i (j = k - i); each m_k still sums its terms in the order i = 0 ... k.
WAKESWEEP_INLINE void m2m_body(double dx, double dy, double s, std::size_t p,
                               const double* __restrict mr, const double* __restrict mi,
                               const double* __restrict binom, std::size_t bstride,
                               double* __restrict outr, double* __restrict outi) {
    alignas(64) double er[k_max_terms + k_lanes], ei[k_max_terms + k_lanes];
    powers(dx, dy, pad(p), er, ei);
    alignas(64) double sr[k_max_terms + k_lanes] = {}, si[k_max_terms + k_lanes] = {};
    double sk = 1.0;
    for (std::size_t i = 0; i < p; ++i) {
        const double ar = mr[i] * sk, ai = mi[i] * sk;
        sk *= s;
        const double* __restrict row = binom + i * bstride; // C(i + j, i)
        double* __restrict tr = sr + i;
        double* __restrict ti = si + i;
#pragma omp simd
        for (std::size_t j = 0; j < p - i; ++j) {
            tr[j] += row[j] * (ar * er[j] - ai * ei[j]);
            ti[j] += row[j] * (ar * ei[j] + ai * er[j]);
        }
    }
    for (std::size_t k = 0; k < p; ++k) outr[k] += sr[k], outi[k] += si[k];
}

// l_l(a) += (-r_a / D)^l / D sum_k C(k + l, k) m_k(b) (r_b / D)^k, D = Dr + i Di = c_a - c_b:
// p terms of the source multipole mr, mi into the target local lr, li.
WAKESWEEP_INLINE void m2l_body(double Dr, double Di, double rb, double ra, std::size_t p,
                               const double* __restrict mr, const double* __restrict mi,
                               const double* __restrict binom, std::size_t bstride,
                               double* __restrict lr, double* __restrict li) {
    const std::size_t pp = pad(p);
    const double n2 = Dr * Dr + Di * Di;
    const double ir = Dr / n2, ii = -Di / n2; // 1 / D
    alignas(64) double ur[k_max_terms + k_lanes], ui[k_max_terms + k_lanes];
    alignas(64) double br[k_max_terms + k_lanes] = {}, bi[k_max_terms + k_lanes] = {};
    powers(rb * ir, rb * ii, pp, ur, ui);
    for (std::size_t k = 0; k < p; ++k) {
        const double xr = mr[k] * ur[k] - mi[k] * ui[k];
        const double xi = mr[k] * ui[k] + mi[k] * ur[k];
        const double* __restrict row = binom + k * bstride;
#pragma omp simd aligned(br, bi : 64)
        for (std::size_t l = 0; l < pp; ++l) {
            br[l] += row[l] * xr;
            bi[l] += row[l] * xi;
        }
    }
    powers(-ra * ir, -ra * ii, pp, ur, ui);
#pragma omp simd
    for (std::size_t l = 0; l < p; ++l) {
        // c_l = w^l / D
        const double cr = ur[l] * ir - ui[l] * ii, ci = ur[l] * ii + ui[l] * ir;
        lr[l] += br[l] * cr - bi[l] * ci;
        li[l] += br[l] * ci + bi[l] * cr;
    }
}

// l_n(child) += s^n sum_j C(n + j, n) l_(n+j)(parent) E^j, E = ex + i ey (child centre
// relative to the parent's, over the parent's radius), s = r_child / r_parent: p terms.
// Vectorised over n for each j; each l_n still sums its terms in the order j = 0, 1, ...
WAKESWEEP_INLINE void l2l_body(double ex, double ey, double s, std::size_t p,
                               const double* __restrict lr, const double* __restrict li,
                               const double* __restrict binom, std::size_t bstride,
                               double* __restrict outr, double* __restrict outi) {
    alignas(64) double er[k_max_terms + k_lanes], ei[k_max_terms + k_lanes];
    powers(ex, ey, pad(p), er, ei);
    alignas(64) double sr[k_max_terms + k_lanes] = {}, si[k_max_terms + k_lanes] = {};
    for (std::size_t j = 0; j < p; ++j) {
        const double wr = er[j], wi = ei[j];
        const double* __restrict row = binom + j * bstride; // C(j + n, j) = C(n + j, n)
        const double* __restrict ar = lr + j;
        const double* __restrict ai = li + j;
#pragma omp simd
        for (std::size_t n = 0; n < p - j; ++n) {
            sr[n] += row[n] * (ar[n] * wr - ai[n] * wi);
            si[n] += row[n] * (ar[n] * wi + ai[n] * wr);
        }
    }
    double sn = 1.0;
    for (std::size_t n = 0; n < p; ++n) {
        outr[n] += sn * sr[n], outi[n] += sn * si[n];
        sn *= s;
    }
}

// The p-term local expansion lr, li about cx, cy (scaled by inv_r) at the n targets x, y,
// written to outr, outi (Horner, eight targets in SIMD lanes).
WAKESWEEP_INLINE void l2p_body(const double* __restrict x, const double* __restrict y,
                               std::size_t n, double cx, double cy, double inv_r, std::size_t p,
                               const double* __restrict lr, const double* __restrict li,
                               double* __restrict outr, double* __restrict outi) {
    for (std::size_t k0 = 0; k0 < n; k0 += k_lanes) {
        const std::size_t nl = std::min(k_lanes, n - k0);
        alignas(64) double wr[k_lanes] = {}, wi[k_lanes] = {}, vr[k_lanes], vi[k_lanes];
        for (std::size_t i = 0; i < nl; ++i)
            wr[i] = (x[k0 + i] - cx) * inv_r, wi[i] = (y[k0 + i] - cy) * inv_r;
        for (std::size_t i = 0; i < k_lanes; ++i) vr[i] = lr[p - 1], vi[i] = li[p - 1];
        for (std::size_t l = p - 1; l-- > 0;) {
            const double cr = lr[l], ci = li[l];
#pragma omp simd
            for (std::size_t i = 0; i < k_lanes; ++i) {
                const double t = vr[i] * wr[i] - vi[i] * wi[i] + cr;
                vi[i] = vr[i] * wi[i] + vi[i] * wr[i] + ci;
                vr[i] = t;
            }
        }
        for (std::size_t i = 0; i < nl; ++i) outr[k0 + i] = vr[i], outi[k0 + i] = vi[i];
    }
}

// One build of the loops above per instruction set, chosen by kernel_isa() (vortex_sums.hpp).
struct FarKernels {
    void (*build_node)(BuildPoint*, BuildPoint*, std::uint8_t*, std::uint32_t, std::uint32_t, bool,
                       double*, std::uint32_t*);
    void (*p2m)(const double*, const double*, const double*, std::size_t, double, double, double,
                std::size_t, double*, double*);
    void (*m2m)(double, double, double, std::size_t, const double*, const double*, const double*,
                std::size_t, double*, double*);
    void (*m2l)(double, double, double, double, std::size_t, const double*, const double*,
                const double*, std::size_t, double*, double*);
    void (*l2l)(double, double, double, std::size_t, const double*, const double*, const double*,
                std::size_t, double*, double*);
    void (*l2p)(const double*, const double*, std::size_t, double, double, double, std::size_t,
                const double*, const double*, double*, double*);
};

// clang-format off
#define WAKESWEEP_FAR_KERNELS(NAME, TARGET)                                                      \
    TARGET void build_node_##NAME(BuildPoint* p, BuildPoint* tmp, std::uint8_t* code,             \
                                  std::uint32_t b, std::uint32_t e, bool may_split, double* cxyr, \
                                  std::uint32_t* s) {                                             \
        build_node_body(p, tmp, code, b, e, may_split, cxyr, s);                                  \
    }                                                                                             \
    TARGET void p2m_##NAME(const double* x, const double* y, const double* g, std::size_t n,      \
                           double cx, double cy, double inv_r, std::size_t p, double* mr,         \
                           double* mi) {                                                          \
        p2m_body(x, y, g, n, cx, cy, inv_r, p, mr, mi);                                           \
    }                                                                                             \
    TARGET void m2m_##NAME(double dx, double dy, double s, std::size_t p, const double* mr,       \
                           const double* mi, const double* binom, std::size_t bstride,            \
                           double* outr, double* outi) {                                          \
        m2m_body(dx, dy, s, p, mr, mi, binom, bstride, outr, outi);                               \
    }                                                                                             \
    TARGET void m2l_##NAME(double Dr, double Di, double rb, double ra, std::size_t p,             \
                           const double* mr, const double* mi, const double* binom,               \
                           std::size_t bstride, double* lr, double* li) {                         \
        m2l_body(Dr, Di, rb, ra, p, mr, mi, binom, bstride, lr, li);                              \
    }                                                                                             \
    TARGET void l2l_##NAME(double ex, double ey, double s, std::size_t p, const double* lr,       \
                           const double* li, const double* binom, std::size_t bstride,            \
                           double* outr, double* outi) {                                          \
        l2l_body(ex, ey, s, p, lr, li, binom, bstride, outr, outi);                               \
    }                                                                                             \
    TARGET void l2p_##NAME(const double* x, const double* y, std::size_t n, double cx, double cy, \
                           double inv_r, std::size_t p, const double* lr, const double* li,       \
                           double* outr, double* outi) {                                          \
        l2p_body(x, y, n, cx, cy, inv_r, p, lr, li, outr, outi);                                  \
    }
// clang-format on

WAKESWEEP_FAR_KERNELS(v0, )
WAKESWEEP_FAR_KERNELS(v3, WAKESWEEP_TARGET_V3)
WAKESWEEP_FAR_KERNELS(v4, WAKESWEEP_TARGET_V4)
#undef WAKESWEEP_FAR_KERNELS

const FarKernels& far_kernels() {
    static const FarKernels k[3] = {
        {build_node_v0, p2m_v0, m2m_v0, m2l_v0, l2l_v0, l2p_v0},
        {build_node_v3, p2m_v3, m2m_v3, m2l_v3, l2l_v3, l2p_v3},
        {build_node_v4, p2m_v4, m2m_v4, m2l_v4, l2l_v4, l2p_v4},
    };
    return k[static_cast<int>(kernel_isa())];
}

// Breadth-first, by one thread (the two trees are built side by side).
void build_tree(Tree& t, BuildScratch& w, PointsView v, const double* gamma,
                std::size_t leaf_size) {
    const FarKernels& f = far_kernels();
    const std::size_t n = v.n;
    size_to(w.pts, n), size_to(w.tmp, n), size_to(w.code, n);
    for (std::size_t i = 0; i < n; ++i)
        w.pts[i] = {v.re[i], v.im[i], gamma != nullptr ? gamma[i] : 0.0,
                    static_cast<std::uint32_t>(i)};
    t.clear_nodes();
    t.add_node(0, static_cast<std::uint32_t>(n), -1);
    t.level = {0, 1};
    for (int depth = 0;; ++depth) {
        const std::size_t lb = t.level[t.level.size() - 2], le = t.level.back();
        if (lb == le) break;
        size_to(w.split, le - lb);
        const bool may_split = depth < k_max_depth;
        for (std::size_t a = lb; a < le; ++a) {
            double cxyr[3];
            const std::uint32_t b = t.begin[a], e = t.end[a];
            f.build_node(w.pts.data(), w.tmp.data(), w.code.data(), b, e,
                         may_split && e - b > leaf_size, cxyr, w.split[a - lb].data());
            t.cx[a] = cxyr[0], t.cy[a] = cxyr[1], t.r[a] = cxyr[2];
        }
        for (std::size_t a = lb; a < le; ++a) {
            const auto& s = w.split[a - lb];
            for (int c = 0; c < 4; ++c) {
                if (s[c + 1] == s[c]) continue;
                if (t.child[a] < 0) t.child[a] = static_cast<std::int32_t>(t.nodes());
                t.add_node(s[c], s[c + 1], static_cast<std::int32_t>(a));
                ++t.nchild[a];
            }
        }
        t.level.push_back(t.nodes());
    }
    t.level.pop_back(); // the last (empty) level
    size_to(t.x, n), size_to(t.y, n), size_to(t.index, n);
    if (gamma != nullptr) size_to(t.g, n);
    for (std::size_t k = 0; k < n; ++k) {
        t.x[k] = w.pts[k].x, t.y[k] = w.pts[k].y, t.index[k] = w.pts[k].index;
        if (gamma != nullptr) t.g[k] = w.pts[k].g;
    }
}

struct FarEntry {
    std::uint32_t node; // source node
    std::int32_t terms; // expansion terms of this translation
};

// Work units of a tree: the nodes holding more than 1/64 of the points (`top`, few, done in
// breadth-first order by one thread) and the subtrees below them (`roots`, shared among the
// threads dynamically). A descheduled thread (the cores are shared) then delays one subtree,
// not every level. The split changes no result: each node is computed in the same way.
struct Partition {
    std::vector<std::uint32_t> top, roots;
    void make(const Tree& t) {
        top.clear(), roots.clear();
        const std::size_t big = t.count(0) / 64;
        for (std::size_t a = 0; a < t.nodes(); ++a) {
            const bool parent_top =
                t.parent[a] < 0 || t.count(static_cast<std::size_t>(t.parent[a])) > big;
            if (!parent_top) continue;
            if (t.count(a) > big && !t.leaf(a)) {
                top.push_back(static_cast<std::uint32_t>(a));
            } else {
                roots.push_back(static_cast<std::uint32_t>(a));
            }
        }
    }
};

// Per-thread lists of the node being evaluated, and counters.
struct Scratch {
    std::vector<std::uint32_t> queue;  // candidate source nodes
    std::vector<FarEntry> far;         // M2L sources
    std::vector<std::uint32_t> near;   // near source nodes, then their merged ranges
    std::vector<std::uint32_t> ranges; // merge scratch
    std::size_t m2l = 0, m2l_terms = 0, near_pairs = 0, near_ranges = 0, near_sources = 0;
    std::size_t bytes() const {
        return (queue.capacity() + near.capacity() + ranges.capacity()) * 4 +
               far.capacity() * sizeof(FarEntry);
    }
};

} // namespace

struct FmmWorkspace::Impl {
    Tree src, tgt;
    BuildScratch src_build, tgt_build;            // tree build scratch
    Partition src_work, tgt_work;                 // top nodes and subtree roots
    std::vector<std::vector<std::uint32_t>> down; // per target node: candidates for its children
    std::vector<std::int32_t> local_terms;        // terms of each target node's local expansion
    std::vector<double> m_re, m_im, l_re, l_im;   // multipoles (source nodes), locals (target)
    std::vector<double> out_re, out_im;           // results in target tree order
    std::vector<Scratch> scratch;                 // per thread
    Binomials binom;
    FmmStats stats;

    std::size_t bytes() const {
        std::size_t b = src.bytes() + tgt.bytes() + src_build.bytes() + tgt_build.bytes();
        for (const auto& v : down) b += v.capacity() * 4 + sizeof(v);
        for (const auto& v : scratch) b += v.bytes() + sizeof(v);
        b += local_terms.capacity() * 4;
        b += (src_work.top.capacity() + src_work.roots.capacity() + tgt_work.top.capacity() +
              tgt_work.roots.capacity()) *
             4;
        b += (m_re.capacity() + m_im.capacity() + l_re.capacity() + l_im.capacity() +
              out_re.capacity() + out_im.capacity() + binom.c.capacity()) *
             sizeof(double);
        return b;
    }
};

FmmWorkspace::FmmWorkspace() : m_impl(std::make_unique<Impl>()) {}
FmmWorkspace::~FmmWorkspace() = default;
FmmWorkspace::FmmWorkspace(const FmmWorkspace&) : FmmWorkspace() {}
FmmWorkspace& FmmWorkspace::operator=(const FmmWorkspace&) {
    return *this;
}
FmmWorkspace::FmmWorkspace(FmmWorkspace&&) noexcept = default;
FmmWorkspace& FmmWorkspace::operator=(FmmWorkspace&&) noexcept = default;
const FmmStats& FmmWorkspace::stats() const {
    return m_impl->stats;
}
std::size_t FmmWorkspace::bytes() const {
    return m_impl->bytes();
}

int fmm_terms(double rho, double factor, double tolerance) {
    // 2 rho^p factor <= tolerance
    if (rho <= 0.0) return 1;
    const double p = std::ceil(std::log(tolerance / (2.0 * factor)) / std::log(rho));
    if (!(p < static_cast<double>(k_max_terms))) return k_max_terms + 1;
    return std::max(1, static_cast<int>(p));
}

namespace {

// Source and target trees with their expansions: the evaluation.
class Evaluation {
  public:
    Evaluation(FmmWorkspace::Impl& w, const FmmOptions& o, int threads, bool parallel)
        : m_w(w), m_src(w.src), m_tgt(w.tgt), m_opt(o), m_threads(threads), m_par(parallel) {
        m_tol = std::clamp(o.tolerance, 1.0e-15, 0.5);
        m_opt.ratio = std::clamp(o.ratio, 0.05, 0.95);
        // The worst geometry factor (d + r_a + r_b) / (d - r_a - r_b) of an accepted pair is
        // (1 + 3 rho) / (1 - rho) (r_a = r_b): the multipoles carry the terms it needs.
        const double rho = m_opt.ratio;
        m_terms = std::min(k_max_terms, fmm_terms(rho, (1.0 + 3.0 * rho) / (1.0 - rho), m_tol));
        m_stride = pad(static_cast<std::size_t>(m_terms));
        m_w.binom.prepare(m_terms);
    }

    void upward();
    void downward();

  private:
    void classify(std::size_t a, Scratch& s);
    void p2m(std::size_t b);
    void m2m(std::size_t child, std::size_t parent);
    void up_node(std::size_t b);
    void up_subtree(std::size_t b);
    void m2l(std::size_t a, const FarEntry& f);
    void l2l(std::size_t parent, std::size_t child);
    void l2p_near(std::size_t a, const Scratch& s);
    void down_node(std::size_t a, Scratch& s);
    void down_subtree(std::size_t a, Scratch& s);

    FmmWorkspace::Impl& m_w;
    Tree& m_src;
    Tree& m_tgt;
    FmmOptions m_opt;
    double m_tol = 1e-10;
    int m_threads = 1;
    bool m_par = false;
    const FarKernels& m_fn = far_kernels(); // the build of kernel_isa()
    int m_terms = 1;          // terms of the multipoles (the most any translation uses)
    std::size_t m_stride = 8; // padded terms
};

// Dual-tree traversal for target node a over its candidate source nodes (those its parent
// passed down; the source root for the target root). Far pairs go to s.far, near ones to
// s.near (as merged point ranges for a leaf), and pairs to resolve further down to down[a].
void Evaluation::classify(std::size_t a, Scratch& s) {
    const Tree& S = m_src;
    const Tree& T = m_tgt;
    auto& far = s.far;
    auto& near = s.near;
    auto& down = m_w.down[a];
    auto& q = s.queue;
    far.clear(), near.clear(), down.clear(), q.clear();
    if (T.parent[a] < 0) {
        q.push_back(0);
    } else {
        const auto& c = m_w.down[static_cast<std::size_t>(T.parent[a])];
        q.assign(c.begin(), c.end());
    }
    const bool a_leaf = T.leaf(a);
    const double ra = T.r[a];
    const double na = static_cast<double>(T.count(a));
    for (std::size_t i = 0; i < q.size(); ++i) {
        const std::uint32_t b = q[i];
        const double rb = S.r[b];
        const double d = std::hypot(T.cx[a] - S.cx[b], T.cy[a] - S.cy[b]);
        if (d > ra + rb) {
            const double rho = std::max(rb / (d - ra), ra / (d - rb));
            if (rho <= m_opt.ratio) {
                const int p = fmm_terms(rho, (d + ra + rb) / (d - ra - rb), m_tol);
                if (p <= m_terms) {
                    // A leaf of few targets against few sources: the direct sum is cheaper
                    // than a translation (about 3 pairs per p^2/4 + 100 cycles).
                    const double pairs = na * static_cast<double>(S.count(b));
                    const double pd = static_cast<double>(p);
                    if (a_leaf && pairs <= 0.75 * pd * pd + 300.0) {
                        near.push_back(b);
                    } else {
                        far.push_back({b, p});
                    }
                    continue;
                }
            }
        }
        const bool b_leaf = S.leaf(b);
        if (a_leaf && b_leaf) {
            near.push_back(b);
        } else if (a_leaf || (!b_leaf && rb > ra)) {
            const std::uint32_t c0 = static_cast<std::uint32_t>(S.child[b]);
            for (std::uint32_t c = 0; c < S.nchild[b]; ++c) q.push_back(c0 + c);
        } else {
            down.push_back(b);
        }
    }
    if (!a_leaf) return;
    // Source ranges of the near field, merged where contiguous (longer vector loops).
    std::sort(near.begin(), near.end(),
              [&S](std::uint32_t u, std::uint32_t v) { return S.begin[u] < S.begin[v]; });
    auto& ranges = s.ranges;
    ranges.clear();
    for (const std::uint32_t b : near) {
        if (!ranges.empty() && ranges.back() == S.begin[b]) {
            ranges.back() = S.end[b];
        } else {
            ranges.push_back(S.begin[b]);
            ranges.push_back(S.end[b]);
        }
    }
    near.swap(ranges);
}

// Multipole of a source leaf.
void Evaluation::p2m(std::size_t b) {
    const Tree& S = m_src;
    const std::uint32_t k0 = S.begin[b];
    m_fn.p2m(S.x.data() + k0, S.y.data() + k0, S.g.data() + k0, S.count(b), S.cx[b], S.cy[b],
             S.r[b] > 0.0 ? 1.0 / S.r[b] : 0.0, static_cast<std::size_t>(m_terms),
             m_w.m_re.data() + b * m_stride, m_w.m_im.data() + b * m_stride);
}

// Child c's multipole added to its parent b's.
void Evaluation::m2m(std::size_t c, std::size_t b) {
    const Tree& S = m_src;
    const double inv_r = S.r[b] > 0.0 ? 1.0 / S.r[b] : 0.0;
    m_fn.m2m((S.cx[c] - S.cx[b]) * inv_r, (S.cy[c] - S.cy[b]) * inv_r, S.r[c] * inv_r,
             static_cast<std::size_t>(m_terms), m_w.m_re.data() + c * m_stride,
             m_w.m_im.data() + c * m_stride, m_w.binom.c.data(), m_w.binom.stride,
             m_w.m_re.data() + b * m_stride, m_w.m_im.data() + b * m_stride);
}

void Evaluation::up_node(std::size_t b) {
    const Tree& S = m_src;
    if (S.leaf(b)) {
        p2m(b);
        return;
    }
    std::fill_n(m_w.m_re.data() + b * m_stride, m_terms, 0.0);
    std::fill_n(m_w.m_im.data() + b * m_stride, m_terms, 0.0);
    const std::size_t c0 = static_cast<std::size_t>(S.child[b]);
    for (std::size_t c = c0; c < c0 + S.nchild[b]; ++c) m2m(c, b);
}

void Evaluation::up_subtree(std::size_t b) {
    const Tree& S = m_src;
    if (!S.leaf(b)) {
        const std::size_t c0 = static_cast<std::size_t>(S.child[b]);
        for (std::size_t c = c0; c < c0 + S.nchild[b]; ++c) up_subtree(c);
    }
    up_node(b);
}

void Evaluation::upward() {
    const std::size_t ns = m_src.nodes();
    size_to(m_w.m_re, ns * m_stride);
    size_to(m_w.m_im, ns * m_stride);
    const auto& roots = m_w.src_work.roots;
    const auto& top = m_w.src_work.top;
    const std::int64_t count = static_cast<std::int64_t>(roots.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(m_threads) if (m_par && count > 1)
    for (std::int64_t k = 0; k < count; ++k) up_subtree(roots[static_cast<std::size_t>(k)]);
    // Top nodes children first (breadth-first order reversed).
    for (std::size_t k = top.size(); k-- > 0;) up_node(top[k]);
}

// Source node f.node's multipole (f.terms terms) added to target node a's local expansion.
void Evaluation::m2l(std::size_t a, const FarEntry& f) {
    const Tree& S = m_src;
    const Tree& T = m_tgt;
    const std::size_t b = f.node;
    m_fn.m2l(T.cx[a] - S.cx[b], T.cy[a] - S.cy[b], S.r[b], T.r[a],
             static_cast<std::size_t>(f.terms), m_w.m_re.data() + b * m_stride,
             m_w.m_im.data() + b * m_stride, m_w.binom.c.data(), m_w.binom.stride,
             m_w.l_re.data() + a * m_stride, m_w.l_im.data() + a * m_stride);
}

// Parent par's local expansion shifted to child c and added to its own.
void Evaluation::l2l(std::size_t par, std::size_t c) {
    const Tree& T = m_tgt;
    const double inv_r = T.r[par] > 0.0 ? 1.0 / T.r[par] : 0.0;
    m_fn.l2l((T.cx[c] - T.cx[par]) * inv_r, (T.cy[c] - T.cy[par]) * inv_r, T.r[c] * inv_r,
             static_cast<std::size_t>(m_w.local_terms[par]), m_w.l_re.data() + par * m_stride,
             m_w.l_im.data() + par * m_stride, m_w.binom.c.data(), m_w.binom.stride,
             m_w.l_re.data() + c * m_stride, m_w.l_im.data() + c * m_stride);
}

// Local expansion at the targets of leaf a plus the direct sum over its near field.
void Evaluation::l2p_near(std::size_t a, const Scratch& sc) {
    const Tree& T = m_tgt;
    const Tree& S = m_src;
    const std::uint32_t b0 = T.begin[a], b1 = T.end[a];
    double* outr = m_w.out_re.data();
    double* outi = m_w.out_im.data();
    const std::size_t p = static_cast<std::size_t>(m_w.local_terms[a]);
    if (p > 0) {
        m_fn.l2p(T.x.data() + b0, T.y.data() + b0, b1 - b0, T.cx[a], T.cy[a],
                 T.r[a] > 0.0 ? 1.0 / T.r[a] : 0.0, p, m_w.l_re.data() + a * m_stride,
                 m_w.l_im.data() + a * m_stride, outr + b0, outi + b0);
    } else {
        std::fill(outr + b0, outr + b1, 0.0);
        std::fill(outi + b0, outi + b1, 0.0);
    }
    const PointsView targets{T.x.data() + b0, T.y.data() + b0, b1 - b0};
    cauchy_sum_ranges_accumulate(targets, S.x.data(), S.y.data(), S.g.data(), sc.near.data(),
                                 sc.near.size() / 2, outr + b0, outi + b0);
}

void Evaluation::down_node(std::size_t a, Scratch& s) {
    const Tree& T = m_tgt;
    classify(a, s);
    const std::int32_t par = T.parent[a];
    const std::int32_t par_terms = par < 0 ? 0 : m_w.local_terms[static_cast<std::size_t>(par)];
    std::int32_t terms = par_terms;
    for (const FarEntry& f : s.far) {
        terms = std::max(terms, f.terms);
        s.m2l_terms += static_cast<std::size_t>(f.terms) * static_cast<std::size_t>(f.terms);
    }
    s.m2l += s.far.size();
    m_w.local_terms[a] = terms;
    std::fill_n(m_w.l_re.data() + a * m_stride, terms, 0.0);
    std::fill_n(m_w.l_im.data() + a * m_stride, terms, 0.0);
    // Fixed order: this node's translations in list order, then the parent's local.
    for (const FarEntry& f : s.far) m2l(a, f);
    if (par_terms > 0) l2l(static_cast<std::size_t>(par), a);
    if (T.leaf(a)) {
        for (std::size_t i = 0; i < s.near.size(); i += 2) {
            s.near_pairs += T.count(a) * (s.near[i + 1] - s.near[i]);
            s.near_sources += s.near[i + 1] - s.near[i];
        }
        s.near_ranges += s.near.size() / 2;
        l2p_near(a, s);
    }
}

void Evaluation::down_subtree(std::size_t a, Scratch& s) {
    down_node(a, s);
    const Tree& T = m_tgt;
    if (T.leaf(a)) return;
    const std::size_t c0 = static_cast<std::size_t>(T.child[a]);
    for (std::size_t c = c0; c < c0 + T.nchild[a]; ++c) down_subtree(c, s);
}

void Evaluation::downward() {
    const Tree& T = m_tgt;
    const std::size_t nt = T.nodes();
    size_to(m_w.l_re, nt * m_stride);
    size_to(m_w.l_im, nt * m_stride);
    // Never shrunk: the lists keep their capacity from call to call (no allocation churn).
    if (m_w.down.size() < nt) m_w.down.resize(nt);
    size_to(m_w.local_terms, nt); // each node sets its own
    size_to(m_w.out_re, T.x.size());
    size_to(m_w.out_im, T.x.size());
    m_w.scratch.resize(static_cast<std::size_t>(m_threads));
    for (Scratch& s : m_w.scratch)
        s.m2l = s.m2l_terms = s.near_pairs = s.near_ranges = s.near_sources = 0;
    for (const std::uint32_t a : m_w.tgt_work.top) down_node(a, m_w.scratch[0]);
    const auto& roots = m_w.tgt_work.roots;
    const std::int64_t count = static_cast<std::int64_t>(roots.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(m_threads) if (m_par && count > 1)
    for (std::int64_t k = 0; k < count; ++k)
        down_subtree(roots[static_cast<std::size_t>(k)],
                     m_w.scratch[static_cast<std::size_t>(omp_get_thread_num())]);
    FmmStats& st = m_w.stats;
    st = FmmStats{};
    st.order = m_terms;
    for (const Scratch& s : m_w.scratch) {
        st.m2l += s.m2l, st.m2l_terms += s.m2l_terms, st.near_pairs += s.near_pairs;
        st.near_ranges += s.near_ranges, st.near_sources += s.near_sources;
    }
    st.source_nodes = m_src.nodes(), st.target_nodes = T.nodes();
    st.source_depth = m_src.depth(), st.target_depth = T.depth();
}

} // namespace

void fmm_cauchy_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                    double* out_im, const FmmOptions& options, FmmWorkspace* workspace,
                    FmmStats* stats) {
    if (targets.n == 0) return;
    if (sources.n == 0) {
        std::fill_n(out_re, targets.n, 0.0);
        std::fill_n(out_im, targets.n, 0.0);
        return;
    }
    std::unique_ptr<FmmWorkspace> local;
    if (workspace == nullptr) local = std::make_unique<FmmWorkspace>();
    FmmWorkspace::Impl& w = (workspace != nullptr ? *workspace : *local).impl();
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    const bool parallel = threads > 1 && targets.n + sources.n > 4000;
    const std::size_t leaf = std::max<std::size_t>(options.leaf_size, 1);
    const double t0 = omp_get_wtime();
    // Three parallel regions in all (the trees side by side, the upward and the downward
    // pass over subtrees): on cores shared with other work every barrier waits for a
    // descheduled thread, so there are as few as the data flow allows.
#pragma omp parallel sections num_threads(2) if (parallel)
    {
#pragma omp section
        build_tree(w.src, w.src_build, sources, gamma, leaf);
#pragma omp section
        build_tree(w.tgt, w.tgt_build, targets, nullptr, leaf);
    }
    const double t1 = omp_get_wtime();
    w.src_work.make(w.src);
    w.tgt_work.make(w.tgt);
    Evaluation e(w, options, threads, parallel);
    e.upward();
    const double t3 = omp_get_wtime();
    e.downward();
    const double t4 = omp_get_wtime();
    w.stats.build_time = t1 - t0;
    w.stats.upward_time = t3 - t1, w.stats.downward_time = t4 - t3;
    const Tree& T = w.tgt;
    for (std::size_t k = 0; k < targets.n; ++k) {
        out_re[T.index[k]] = w.out_re[k];
        out_im[T.index[k]] = w.out_im[k];
    }
    if (stats != nullptr) *stats = w.stats;
}

} // namespace wakesweep::model
