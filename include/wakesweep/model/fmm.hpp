#pragma once
// A 2-D fast multipole method for the Cauchy sums of vortex_sums.hpp,
//
//     out(t_i) = sum_j gamma_j / (t_i - s_j)      (real strengths, pairs with t_i == s_j skipped),
//
// in the complex form of Greengard & Rokhlin (J. Comput. Phys. 73, 1987) for the logarithmic
// potential, whose derivative this is. Sources and targets each get an adaptive quadtree
// (cells shrink to the bounding box of their points and halve only their long side when it is
// more than twice the short one, so a wake sheet or a cluster of images gets cells that follow
// it). A node has a centre c and the radius r of the disc around c holding its points.
//
// Expansions, scaled by the node radius so that every coefficient is bounded by sum |gamma|:
// clang-format off
//   multipole  sum_j g_j / (t - s_j) = sum_k m_k r^k / (t - c)^(k+1),
//              m_k = sum_j g_j ((s_j - c) / r)^k
//   local      sum_l l_l ((t - c) / r)^l
//   M2L        (source node b, target node a, D = c_a - c_b)
//              l_l += (-r_a / D)^l / D  sum_k C(k+l, k) m_k (r_b / D)^k
//   M2M, L2L   the binomial shifts of the same series (exact for the first p terms).
// clang-format on
// Dual-tree traversal (target node a against source node b): the pair is far when d = |D| >
// r_a + r_b and rho = max(r_b / (d - r_a), r_a / (d - r_b)) <= FmmOptions::ratio; then a
// p-term M2L errs by at most
//   |error| <= (rho_b^p + rho_a^p) (d + r_a + r_b) / (d - r_a - r_b) * sum_j |g_j / (t - s_j)|
// (the neglected terms of the double series with k >= p or l >= p), so each translation uses
// the smallest p that meets the tolerance. Near pairs of leaves are summed directly with the
// direct kernel. Hence, up to rounding, at every target
//   |out_fmm(t_i) - out(t_i)| <= tolerance * sum_j |g_j / (t_i - s_j)|.
//
// Deterministic: the trees, lists and every per-node sum are built in a fixed order; each node
// and each target is computed by one thread, so results are bit-identical for any thread count.
// The far-field loops (tree build, P2M, M2M, M2L, L2L, L2P) and the near field are compiled for
// baseline x86-64, x86-64-v3 and x86-64-v4 and run the build of kernel_isa() (WAKESWEEP_ISA
// forces one); the builds differ from each other at round-off level (FMA contraction).

#include "wakesweep/model/vortex_sums.hpp"

#include <cstddef>
#include <memory>

namespace wakesweep::model {

// leaf_size and ratio: the fastest of leaf 32...400 and ratio 0.5...0.7 at N = 1e5 for uniform,
// wake-like and clustered points (docs/performance.md).
struct FmmOptions {
    double tolerance = 1.0e-10;  // error bound per target, relative to sum_j |terms| [-]
    int threads = 0;             // OpenMP threads; 0 = the OpenMP default
    std::size_t leaf_size = 128; // a node with more points (of its tree) is split [-]
    double ratio = 0.6;          // largest M2L convergence ratio rho accepted [-]
};

// What the last evaluation did (for benchmarks and tests).
struct FmmStats {
    int order = 0;                // largest number of expansion terms p used [-]
    std::size_t source_nodes = 0; // nodes of the source tree [-]
    std::size_t target_nodes = 0; // nodes of the target tree [-]
    int source_depth = 0;         // levels of the source tree [-]
    int target_depth = 0;         // levels of the target tree [-]
    std::size_t m2l = 0;          // multipole-to-local translations [-]
    std::size_t m2l_terms = 0;    // sum of p^2 over them [-]
    std::size_t near_pairs = 0;   // source-target pairs summed directly [-]
    std::size_t near_ranges = 0;  // direct-kernel calls (a target leaf, a source range) [-]
    std::size_t near_sources = 0; // sum of the source counts of those calls [-]
    double build_time = 0;        // wall time of the two tree builds [s]
    double lists_time = 0;        // wall time of the dual-tree traversal [s]
    double upward_time = 0;       // wall time of P2M and M2M [s]
    double downward_time = 0;     // wall time of traversal, M2L, L2L, L2P, near field [s]
};

// Buffers of one FMM evaluation, kept between calls so that a time loop does not allocate
// (one call at a time: a workspace is not shared by concurrent calls). Copying gives an
// empty workspace (it is scratch).
class FmmWorkspace {
  public:
    FmmWorkspace();
    ~FmmWorkspace();
    FmmWorkspace(const FmmWorkspace&);
    FmmWorkspace& operator=(const FmmWorkspace&);
    FmmWorkspace(FmmWorkspace&&) noexcept;
    FmmWorkspace& operator=(FmmWorkspace&&) noexcept;

    const FmmStats& stats() const;
    std::size_t bytes() const; // heap memory held [B]

    struct Impl;
    Impl& impl() { return *m_impl; }

  private:
    std::unique_ptr<Impl> m_impl;
};

// Number of terms a translation with convergence ratio rho and geometry factor
// (d + r_a + r_b) / (d - r_a - r_b) needs for the tolerance.
int fmm_terms(double rho, double factor, double tolerance);

// The sum by the FMM. workspace may be null (buffers allocated for this call); stats may be
// null.
void fmm_cauchy_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                    double* out_im, const FmmOptions& options = {},
                    FmmWorkspace* workspace = nullptr, FmmStats* stats = nullptr);

} // namespace wakesweep::model
