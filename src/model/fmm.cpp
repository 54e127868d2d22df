#include "wakesweep/model/fmm.hpp"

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
// branch per point).
void build_node(Tree& t, BuildScratch& w, std::size_t a, std::size_t level_begin, int depth,
                std::size_t leaf_size) {
    const std::uint32_t b = t.begin[a], e = t.end[a];
    BuildPoint* p = w.pts.data();
    double x0 = p[b].x, x1 = x0, y0 = p[b].y, y1 = y0;
    for (std::uint32_t k = b + 1; k < e; ++k) {
        x0 = std::min(x0, p[k].x), x1 = std::max(x1, p[k].x);
        y0 = std::min(y0, p[k].y), y1 = std::max(y1, p[k].y);
    }
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    double r2 = 0.0;
    for (std::uint32_t k = b; k < e; ++k) {
        const double dx = p[k].x - cx, dy = p[k].y - cy;
        r2 = std::max(r2, dx * dx + dy * dy);
    }
    t.cx[a] = cx, t.cy[a] = cy, t.r[a] = std::sqrt(r2);
    auto& s = w.split[a - level_begin];
    s = {b, b, b, b, b};
    const double wx = x1 - x0, wy = y1 - y0;
    if (e - b <= leaf_size || depth >= k_max_depth || (wx == 0.0 && wy == 0.0)) return;
    // Halve a side only when it is at least half the other: cells stay nearly square.
    // Quadrant q = 2 [x >= cx] + [y >= cy] over the halved sides.
    const std::uint32_t mx = 2.0 * wx >= wy ? 2u : 0u, my = 2.0 * wy >= wx ? 1u : 0u;
    std::uint8_t* code = w.code.data();
    std::uint32_t cnt[4] = {0, 0, 0, 0};
    for (std::uint32_t k = b; k < e; ++k) {
        const std::uint32_t q = (p[k].x >= cx ? mx : 0u) | (p[k].y >= cy ? my : 0u);
        code[k] = static_cast<std::uint8_t>(q);
        ++cnt[q];
    }
    std::uint32_t at[4] = {b, b + cnt[0], b + cnt[0] + cnt[1], b + cnt[0] + cnt[1] + cnt[2]};
    s = {b, at[1], at[2], at[3], e};
    BuildPoint* tmp = w.tmp.data();
    for (std::uint32_t k = b; k < e; ++k) tmp[at[code[k]]++] = p[k];
    std::copy(tmp + b, tmp + e, p + b);
}

// Breadth-first, by one thread (the two trees are built side by side).
void build_tree(Tree& t, BuildScratch& w, PointsView v, const double* gamma,
                std::size_t leaf_size) {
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
        for (std::size_t a = lb; a < le; ++a) build_node(t, w, a, lb, depth, leaf_size);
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
void powers(double zr, double zi, std::size_t n, double* pr, double* pi) {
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
    std::size_t m2l = 0, m2l_terms = 0, near_pairs = 0;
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

// Multipole of a source leaf, eight sources at a time in SIMD lanes.
void Evaluation::p2m(std::size_t b) {
    const Tree& S = m_src;
    const std::size_t p = static_cast<std::size_t>(m_terms);
    double acc_re[k_max_terms][k_lanes], acc_im[k_max_terms][k_lanes];
    for (std::size_t k = 0; k < p; ++k)
        for (std::size_t i = 0; i < k_lanes; ++i) acc_re[k][i] = 0.0, acc_im[k][i] = 0.0;
    const double cx = S.cx[b], cy = S.cy[b];
    const double inv_r = S.r[b] > 0.0 ? 1.0 / S.r[b] : 0.0;
    for (std::uint32_t k0 = S.begin[b]; k0 < S.end[b]; k0 += k_lanes) {
        const std::size_t nl = std::min<std::size_t>(k_lanes, S.end[b] - k0);
        double wr[k_lanes] = {}, wi[k_lanes] = {}, pr[k_lanes] = {}, pi[k_lanes] = {};
        for (std::size_t i = 0; i < nl; ++i) {
            wr[i] = (S.x[k0 + i] - cx) * inv_r, wi[i] = (S.y[k0 + i] - cy) * inv_r;
            pr[i] = S.g[k0 + i];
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
    double* mr = m_w.m_re.data() + b * m_stride;
    double* mi = m_w.m_im.data() + b * m_stride;
    for (std::size_t k = 0; k < p; ++k) {
        double sr = 0.0, si = 0.0;
        for (std::size_t i = 0; i < k_lanes; ++i) sr += acc_re[k][i], si += acc_im[k][i];
        mr[k] = sr, mi[k] = si;
    }
}

// m_k(parent) += sum_{i<=k} C(k, i) d^(k-i) s^i m_i(child), d = (c1 - c) / r, s = r1 / r.
void Evaluation::m2m(std::size_t c, std::size_t b) {
    const Tree& S = m_src;
    const std::size_t p = static_cast<std::size_t>(m_terms);
    const Binomials& B = m_w.binom;
    const double inv_r = S.r[b] > 0.0 ? 1.0 / S.r[b] : 0.0;
    double dr_[k_max_terms + k_lanes], di_[k_max_terms + k_lanes];
    powers((S.cx[c] - S.cx[b]) * inv_r, (S.cy[c] - S.cy[b]) * inv_r, m_stride, dr_, di_);
    const double s = S.r[c] * inv_r;
    double ar[k_max_terms], ai[k_max_terms];
    const double* mr = m_w.m_re.data() + c * m_stride;
    const double* mi = m_w.m_im.data() + c * m_stride;
    double sk = 1.0;
    for (std::size_t i = 0; i < p; ++i) ar[i] = mr[i] * sk, ai[i] = mi[i] * sk, sk *= s;
    double* outr = m_w.m_re.data() + b * m_stride;
    double* outi = m_w.m_im.data() + b * m_stride;
    for (std::size_t k = 0; k < p; ++k) {
        double sr = 0.0, si = 0.0;
        for (std::size_t i = 0; i <= k; ++i) {
            const double w = B(i, k - i);
            const double er = dr_[k - i], ei = di_[k - i];
            sr += w * (ar[i] * er - ai[i] * ei);
            si += w * (ar[i] * ei + ai[i] * er);
        }
        outr[k] += sr, outi[k] += si;
    }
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

// l_l(a) += (-r_a / D)^l / D sum_k C(k + l, k) m_k(b) (r_b / D)^k, D = c_a - c_b.
void Evaluation::m2l(std::size_t a, const FarEntry& f) {
    const Tree& S = m_src;
    const Tree& T = m_tgt;
    const std::size_t b = f.node;
    const std::size_t p = static_cast<std::size_t>(f.terms), pp = pad(p);
    const Binomials& B = m_w.binom;
    const double Dr = T.cx[a] - S.cx[b], Di = T.cy[a] - S.cy[b];
    const double n2 = Dr * Dr + Di * Di;
    const double ir = Dr / n2, ii = -Di / n2; // 1 / D
    alignas(64) double ur[k_max_terms + k_lanes], ui[k_max_terms + k_lanes];
    alignas(64) double br[k_max_terms + k_lanes] = {}, bi[k_max_terms + k_lanes] = {};
    powers(S.r[b] * ir, S.r[b] * ii, pp, ur, ui);
    const double* mr = m_w.m_re.data() + b * m_stride;
    const double* mi = m_w.m_im.data() + b * m_stride;
    for (std::size_t k = 0; k < p; ++k) {
        const double xr = mr[k] * ur[k] - mi[k] * ui[k];
        const double xi = mr[k] * ui[k] + mi[k] * ur[k];
        const double* row = B.row(k);
#pragma omp simd aligned(br, bi : 64)
        for (std::size_t l = 0; l < pp; ++l) {
            br[l] += row[l] * xr;
            bi[l] += row[l] * xi;
        }
    }
    const double ra = T.r[a];
    powers(-ra * ir, -ra * ii, pp, ur, ui);
    double* lr = m_w.l_re.data() + a * m_stride;
    double* li = m_w.l_im.data() + a * m_stride;
#pragma omp simd
    for (std::size_t l = 0; l < p; ++l) {
        // c_l = w^l / D
        const double cr = ur[l] * ir - ui[l] * ii, ci = ur[l] * ii + ui[l] * ir;
        lr[l] += br[l] * cr - bi[l] * ci;
        li[l] += br[l] * ci + bi[l] * cr;
    }
}

// l_n(child) += (r1/r)^n sum_j C(n + j, n) l_(n+j)(parent) E^j, E = (c1 - c) / r.
void Evaluation::l2l(std::size_t par, std::size_t c) {
    const Tree& T = m_tgt;
    const std::size_t p = static_cast<std::size_t>(m_w.local_terms[par]);
    const Binomials& B = m_w.binom;
    const double inv_r = T.r[par] > 0.0 ? 1.0 / T.r[par] : 0.0;
    double er[k_max_terms + k_lanes], ei[k_max_terms + k_lanes];
    powers((T.cx[c] - T.cx[par]) * inv_r, (T.cy[c] - T.cy[par]) * inv_r, pad(p), er, ei);
    const double s = T.r[c] * inv_r;
    const double* lr = m_w.l_re.data() + par * m_stride;
    const double* li = m_w.l_im.data() + par * m_stride;
    double* outr = m_w.l_re.data() + c * m_stride;
    double* outi = m_w.l_im.data() + c * m_stride;
    double sn = 1.0;
    for (std::size_t n = 0; n < p; ++n) {
        double sr = 0.0, si = 0.0;
        const double* row = B.row(n);
        for (std::size_t j = 0; j + n < p; ++j) {
            const double w = row[j];
            sr += w * (lr[n + j] * er[j] - li[n + j] * ei[j]);
            si += w * (lr[n + j] * ei[j] + li[n + j] * er[j]);
        }
        outr[n] += sn * sr, outi[n] += sn * si;
        sn *= s;
    }
}

// Local expansion at the targets of leaf a (Horner, eight targets in SIMD lanes) plus the
// direct sum over its near field.
void Evaluation::l2p_near(std::size_t a, const Scratch& sc) {
    const Tree& T = m_tgt;
    const Tree& S = m_src;
    const std::uint32_t b0 = T.begin[a], b1 = T.end[a];
    double* outr = m_w.out_re.data();
    double* outi = m_w.out_im.data();
    const std::size_t p = static_cast<std::size_t>(m_w.local_terms[a]);
    if (p > 0) {
        const double* lr = m_w.l_re.data() + a * m_stride;
        const double* li = m_w.l_im.data() + a * m_stride;
        const double cx = T.cx[a], cy = T.cy[a];
        const double inv_r = T.r[a] > 0.0 ? 1.0 / T.r[a] : 0.0;
        for (std::uint32_t k0 = b0; k0 < b1; k0 += k_lanes) {
            const std::size_t nl = std::min<std::size_t>(k_lanes, b1 - k0);
            double wr[k_lanes] = {}, wi[k_lanes] = {}, vr[k_lanes], vi[k_lanes];
            for (std::size_t i = 0; i < nl; ++i)
                wr[i] = (T.x[k0 + i] - cx) * inv_r, wi[i] = (T.y[k0 + i] - cy) * inv_r;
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
    } else {
        std::fill(outr + b0, outr + b1, 0.0);
        std::fill(outi + b0, outi + b1, 0.0);
    }
    const PointsView targets{T.x.data() + b0, T.y.data() + b0, b1 - b0};
    const auto& nr = sc.near;
    for (std::size_t i = 0; i < nr.size(); i += 2) {
        const std::uint32_t s0 = nr[i], s1 = nr[i + 1];
        cauchy_sum_accumulate(targets, {S.x.data() + s0, S.y.data() + s0, s1 - s0}, S.g.data() + s0,
                              outr + b0, outi + b0);
    }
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
        for (std::size_t i = 0; i < s.near.size(); i += 2)
            s.near_pairs += T.count(a) * (s.near[i + 1] - s.near[i]);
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
    for (Scratch& s : m_w.scratch) s.m2l = s.m2l_terms = s.near_pairs = 0;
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
