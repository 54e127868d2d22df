#pragma once
// Both O(N^2) sums of one wake evaluation: one division and seven multiplications per
// unordered pair of vortices, the image sums by expansions about the circle centre.
//
// clang-format off
// For vortices z_j outside the circle |z| = R with strengths G_j, images w_j = R^2/conj(z_j):
//   K_i = sum_{j != i} G_j / (z_i - z_j) - sum_j G_j / (z_i - w_j)   (velocity, Eq. 19)
//   T_i = sum_j G_j / (w_i - z_j)                                    (image sums of Eq. 23)
//
// (K) The image part of K is a function of T_i alone. With H_ij = R^2 - conj(z_i) z_j,
//     z_i - w_j = -conj(H_ij)/conj(z_j) and w_i - z_j = H_ij/conj(z_i), so
//     -sum_j G_j/(z_i - w_j) = sum_j G_j conj(z_j)/conj(H_ij) and conj(T_i) = z_i sum_j G_j/conj(H_ij);
//     conj(z_j) = (R^2 - conj(H_ij))/z_i gives (exactly)
//       K_i = V_i + (R^2 conj(T_i)/z_i - sum_j G_j) / z_i,   V_i = sum_{j != i} G_j/(z_i - z_j).
//     Rounding: an error e |terms of T_i| becomes e R^2/(|z_i| |z_j|) <= e times the image terms.
// (V) V by symmetric pairs: d = z_i - z_j, a = 1/|d|^2, V_i += G_j conj(d) a, V_j -= G_i conj(d) a.
// (T) T_i: the sources near the circle directly, the others by the expansion about the centre.
//     With v = R/z (|v| < 1 outside) and u_i = conj(v_i) = R/conj(z_i) (w_i = R u_i):
//       1/(w_i - z_j) = -(1/z_j) / (1 - w_i/z_j) = -(1/R) sum_{p>=0} u_i^p v_j^(p+1),   (S1)
//     convergent with ratio tau_ij = |u_i v_j| = R^2/(|z_i||z_j|) < 1, so over a set S of sources
//       T_i(S) = -(1/R) sum_{p=0}^{P-1} u_i^p c_{p+1}(S),   c_p(S) = sum_{j in S} G_j v_j^p,      (S2)
//     |c_p| <= sum |G| (scaled moments). The remainder of P terms of a source is at most
//     |G_j| tau^P/(|z_j| (1 - tau)), and its term |G_j/(w_i - z_j)| >= |G_j|/(|z_j| (1 + tau)):
//       |remainder| / |term| <= tau^P (1 + tau)/(1 - tau).                                      (S3)
//     Shells: vortices are sorted (counting sort) by b = -ilogb(rho^2), rho = R/|z| (a factor
//     sqrt 2 in rho per shell); c_p are running sums from the farthest shell inwards (each
//     shell's vortices in order, the powers vectorised: lanes p = 8m+1 ... 8m+8), a shell's row
//     the sums once it is added (suffix sums over the shells outside). Target i expands from b:
//     tau_i = rho_i max_{shells >= b} rho <= 0.5, with the fewest P such that (S3) <= 1e-14 at
//     tau_i (49 at 0.5, 10 at 0.03); the vortices of the shells before b (pairs near the circle,
//     few in a wake) are summed directly, as the reference does. A shell's moments stop at the
//     P of min(rho_max(all) rho_max(shells >= b), 0.5), a bound on the tau of every pair that
//     uses them, rounded up to whole chunks of 8 terms (more terms, never fewer), so far shells
//     cost few terms. Targets in groups of 8: the direct part with the group's targets in the
//     lanes, the expansion by Horner in y = u^K with K interleaved chains (K = 4 / 2 / 1 with
//     AVX-512 / AVX2 / the baseline build, up to K - 1 terms more).
// (F) Small N (below wake_sums_fused_below(), per instruction set: the measured crossover with
//     the expansions): T shares the pair pass. With H_ij = R^2 - conj(z_i) z_j (Hermitian:
//     H_ji = conj(H_ij)), T_i = conj(z_i) S_i, S_i = sum_j G_j/H_ij; a pair i < j adds
//     G_j conj(H_ij)/|H_ij|^2 to S_i and G_i H_ij/|H_ij|^2 to S_j, and the diagonal G_i/H_ii with
//     H_ii = R^2 - |z_i|^2. One division per unordered pair for both fractions:
//       q = 1/(|d|^2 |H|^2),  1/|d|^2 = |H|^2 q,  1/|H|^2 = |d|^2 q.
//     Rounding: |H_ij| >= |z_i||z_j| - R^2, so H loses at most (|z_i||z_j| + R^2)/(|z_i||z_j| - R^2)
//     ulps (1e3 for two vortices at 1.001 R), within 1e-12 of the terms.
// clang-format on
//
// Pairs with d = 0 (i = j, or coincident vortices) lose their vortex term, as in
// cauchy_sum_reference (tests/unit/test_wake_sums.cpp).
//
// The vortices are cut into blocks; a block pair (I, J > I) is one task that adds to both
// blocks (symmetric pairs), a diagonal block its own pairs once each. Every task writes its
// column part to its own slot and the slots are added in block order afterwards; each image
// target (in groups of 8) is summed by one thread, the moments serially in a fixed order; so
// the result does not depend on the thread count or the schedule (bit-identical).
// With AVX-512 and AVX2 the pair pass is written in GCC vector types of the register width (8,
// 4 doubles): a group of four targets keeps its row sums in the lanes over all its sources (its
// tile of 8, the rest of its block, the later blocks) and adds the lanes once at the end; the
// baseline build keeps `omp simd` source loops, one reduction per loop (faster there).
// Source loops are padded to multiples of 8 with zero-strength sources (no scalar remainder).
// Compiled for each KernelIsa (vortex_sums.hpp), the setup loops too; OpenMP over tasks and
// target groups, no parallel region at all for one thread or below 5e5 pairs.

#include "wakesweep/model/vortex_sums.hpp"

#include <cstddef>
#include <vector>

namespace wakesweep::model {

// Buffers of wake_sums, reused from call to call. reserve(n) sizes them for every vortex
// count up to n (a Simulation calls it for its final count, so its time loop never
// allocates); without it they grow by half as the wake grows.
class WakeSumsWorkspace {
  public:
    void reserve(std::size_t n);

    std::size_t capacity = 0; // largest vortex count every buffer fits
    std::vector<double> src;  // per vortex: x, y, G in blocks
    std::vector<double> col;  // column parts of the off-diagonal tasks
    std::vector<double> row;  // row parts of every block
    // Shells (T): the vortices sorted by shell, their images w, u = R/conj z, v = R/z,
    // power scratch, T per sorted target; rho per vortex and its shell.
    std::vector<double> sx, sy, sg, swx, swy, sur, sui, svr, svi, pr, pi, t_re, t_im, rho;
    std::vector<std::size_t> perm, start; // sorted position -> vortex; first of each shell
    std::vector<unsigned char> shell;
    std::vector<int> bs, terms;     // per sorted target: first expanded shell, terms
    std::vector<double> C_re, C_im; // suffix moments, per shell
    std::vector<double> rho_max;    // largest rho of the shells b ...
};

void wake_sums(PointsView vortices, const double* gamma, double R, double* K_re, double* K_im,
               double* T_re, double* T_im, int threads = 0, WakeSumsWorkspace* ws = nullptr);

// Below this vortex count wake_sums takes the fused pass (F) with the instruction set in use
// (kernel_isa()): 90 with AVX-512, 70 with AVX2, 60 with the baseline build.
std::size_t wake_sums_fused_below();

// The `auto` rule of a wake evaluation of n vortices (a free wake): the FMM (two
// fmm_cauchy_sum calls) from the crossover measured on the development machine with AVX2
// forced (docs/performance.md: n ~ 2300; ~4000 with AVX-512, ~1250 with the baseline build),
// wake_sums below it. Sizes only, so a case is reproducible.
bool wake_fmm_preferred(std::size_t n);

// The largest vortex count a free-wake case with this kernel and at most n_max vortices
// passes to wake_sums (0: none), for WakeSumsWorkspace::reserve.
std::size_t wake_sums_capacity(KernelKind kind, std::size_t n_max);

// The same sums with the reference loop (two cauchy_sum_reference calls), for the tests.
void wake_sums_reference(PointsView vortices, const double* gamma, double R, double* K_re,
                         double* K_im, double* T_re, double* T_im);

} // namespace wakesweep::model
