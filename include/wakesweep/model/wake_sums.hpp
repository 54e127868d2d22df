#pragma once
// Both O(N^2) sums of one wake evaluation in one pass, with one division per pair of vortices
// (the two Cauchy sums of vortex_sums.hpp take three per ordered pair: 3 N^2 in all).
//
// For vortices z_j outside the circle |z| = R with strengths G_j, images z_j' = R^2/conj(z_j):
//   K_i = sum_{j != i} G_j / (z_i - z_j) - sum_j G_j / (z_i - z_j')   (velocity, Eq. 19)
//   T_i = sum_j G_j / (z_i' - z_j)                                    (image sums of Eq. 23)
// With d = z_i - z_j and H_ij = R^2 - conj(z_i) z_j (so H_ji = conj(H_ij)):
//   1 / (z_i - z_j')  = -conj(z_j) H_ij / |H_ij|^2,   1 / (z_i' - z_j) = conj(z_i) conj(H_ij) /
//   |H_ij|^2,
// so the pair {i, j} needs only 1/|d|^2 and 1/|H|^2, both from q = 1 / (|d|^2 |H|^2):
//   K_i += G_j conj(d) a + G_j conj(z_j) H b,   K_j += -G_i conj(d) a + G_i conj(z_i) conj(H) b,
//   T_i += conj(z_i) G_j conj(H) b,             T_j += conj(z_j) G_i H b,
//   a = |H|^2 q = 1/|d|^2,  b = |d|^2 q = 1/|H|^2.
// Pairs with d = 0 (i = j, or coincident vortices) lose their vortex term, pairs with H = 0
// their image term, as in cauchy_sum_reference (tests/unit/test_wake_sums.cpp).
//
// The vortices are cut into blocks; a block pair (I, J > I) is one task that adds to both
// blocks (symmetric pairs), a diagonal block sums its ordered pairs. Every task writes its
// column part to its own slot and the slots are added in block order afterwards, so the
// result does not depend on the thread count or the schedule (bit-identical).
// Compiled for each KernelIsa (vortex_sums.hpp); OpenMP over tasks.

#include "wakesweep/model/vortex_sums.hpp"

#include <cstddef>
#include <vector>

namespace wakesweep::model {

// Buffers of wake_sums, reused from call to call (sized at the first call of a size).
class WakeSumsWorkspace {
  public:
    std::vector<double> src; // per vortex: x, y, G, G x, -G y in blocks
    std::vector<double> col; // column parts of the off-diagonal tasks
    std::vector<double> row; // row parts of every block
};

void wake_sums(PointsView vortices, const double* gamma, double R, double* K_re, double* K_im,
               double* T_re, double* T_im, int threads = 0, WakeSumsWorkspace* ws = nullptr);

// The `auto` rule of a wake evaluation of n vortices (a free wake): the FMM (two
// fmm_cauchy_sum calls) from the crossover measured on the development machine
// (docs/performance.md: n ~ 1000-1200 on AVX-512, below 1000 on AVX2), wake_sums below it.
// Sizes only, so a case is reproducible.
bool wake_fmm_preferred(std::size_t n);

// The same sums with the reference loop (two cauchy_sum_reference calls), for the tests.
void wake_sums_reference(PointsView vortices, const double* gamma, double R, double* K_re,
                         double* K_im, double* T_re, double* T_im);

} // namespace wakesweep::model
