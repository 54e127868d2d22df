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
// Results do not depend on the number of threads: each target is summed by one thread in a
// fixed order (and a fixed SIMD lane split), so a case is bit-identical however it is
// scheduled.

#include <cstddef>

namespace wakesweep::model {

struct PointsView {
    const double* re = nullptr; // real parts
    const double* im = nullptr; // imaginary parts
    std::size_t n = 0;
};

struct KernelOptions {
    int threads = 0; // OpenMP threads for this call; 0 = the current OpenMP default
};

// Plain double loop, kept as the reference the fast version is tested against.
void cauchy_sum_reference(PointsView targets, PointsView sources, const double* gamma,
                          double* out_re, double* out_im);

// Cache-blocked, register-blocked, OpenMP-parallel and vectorised version (runtime
// dispatch to an AVX-512 or AVX2 clone where the processor has it).
void cauchy_sum(PointsView targets, PointsView sources, const double* gamma, double* out_re,
                double* out_im, const KernelOptions& options = {});

// Name of the instruction set the fast kernel dispatches to on this processor.
const char* cauchy_sum_isa();

} // namespace wakesweep::model
