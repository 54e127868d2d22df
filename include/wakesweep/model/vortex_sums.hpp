#pragma once
// The one O(N^2) kernel of the model: the Cauchy sum
//
//     out(t_i) = sum_j  gamma_j / (t_i - s_j)          (pairs with t_i == s_j are skipped)
//
// over complex targets t_i and sources s_j held as structure-of-arrays (real and imaginary
// parts in separate arrays). Every wake sum of the paper is of this form: the conjugate
// velocity of the wake and its images at the vortices (Eq. 19 differentiated), the load
// coefficients b-+ (targets -+R, Eq. 23) and the inner sums of c-+ and d (targets the image
// points R^2 / conj(zeta_j), Eq. 23).
//
// Three evaluations of the same sum: the plain reference loop (tests), the direct sum
// (cache-tiled, register-blocked, vectorised, OpenMP) and the fast multipole method of
// fmm.hpp; vortex_sum() dispatches between them by KernelOptions::kind.
//
// Results do not depend on the number of threads: each target is summed by one thread in a
// fixed order (and a fixed SIMD lane split), so a case is bit-identical however it is
// scheduled. This holds for the direct sum and for the FMM alike.

#include "wakesweep/model/kernel_kind.hpp"

#include <cstddef>
#include <cstdint>

namespace wakesweep::model {

struct PointsView {
    const double* re = nullptr; // real parts
    const double* im = nullptr; // imaginary parts
    std::size_t n = 0;
};

class FmmWorkspace;

struct KernelOptions {
    int threads = 0;                       // OpenMP threads for this call; 0 = the OpenMP default
    KernelKind kind = KernelKind::direct;  // evaluation used by vortex_sum()
    double fmm_tolerance = 1.0e-10;        // FMM error bound relative to sum_j |terms| [-]
    FmmWorkspace* fmm_workspace = nullptr; // reused FMM buffers (may be null: allocated per call)
};

// Plain double loop, kept as the reference the fast versions are tested against.
void cauchy_sum_reference(PointsView targets, PointsView sources, const double* gamma,
                          double* out_re, double* out_im);

// Direct sum: targets in tiles of up to 256 that each stream the sources in blocks of 1024
// (24 KiB, L1-resident while the tile's targets are summed over them), four targets sharing
// every source load; OpenMP over tiles; the build for kernel_isa().
void cauchy_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                double* out_im, const KernelOptions& options = {});

// The FMM's near field of one leaf: adds to acc_re/acc_im the sums over the source ranges
// [ranges[2k], ranges[2k+1]) of (src_re, src_im, gamma), k = 0 ... n_ranges - 1. Targets sit
// in SIMD lanes (a group of them in registers for all ranges), sources are broadcast one at a
// time: no reduction across lanes and no remainder loop, whatever the range lengths (the
// near-field ranges are short: 90-300 sources). Each target is summed in source order, so the
// result does not depend on how the targets are grouped. The build for kernel_isa().
void cauchy_sum_ranges_accumulate(PointsView targets, const double* src_re, const double* src_im,
                                  const double* gamma, const std::uint32_t* ranges,
                                  std::size_t n_ranges, double* acc_re, double* acc_im);

// The dispatch every model sum goes through: reference, direct, fmm, or automatic (the FMM
// when fmm_preferred(targets.n, sources.n), else the direct sum).
void vortex_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                double* out_im, const KernelOptions& options = {});

// The `auto` rule: the crossover measured on the development machine (docs/performance.md).
// It depends on the sizes only, never on threads or timing, so a case is reproducible.
bool fmm_preferred(std::size_t n_targets, std::size_t n_sources);

// The instruction set every kernel (direct sum, FMM near field, wake_sums) runs with: each is
// compiled for x86-64 baseline (SSE2), x86-64-v3 (AVX2, FMA) and x86-64-v4 (AVX-512) and the
// best the processor supports is chosen once, at the first call. The environment variable
// WAKESWEEP_ISA = default | x86-64-v3 | x86-64-v4 forces a lower one (e.g. to measure the
// AVX2 code on an AVX-512 machine); one the processor lacks gives the best below it, any
// other value is ignored. GCC on x86-64 only; elsewhere every name is the portable build.
enum class KernelIsa { baseline = 0, x86_64_v3 = 1, x86_64_v4 = 2 };
KernelIsa kernel_isa();
const char* kernel_isa_name(KernelIsa isa);

// Name of the instruction set the kernels dispatch to (kernel_isa_name(kernel_isa())).
const char* cauchy_sum_isa();

} // namespace wakesweep::model
