#pragma once
// Which evaluation of the wake's Cauchy sums a case uses (case key solver.kernel): its own
// header so that the kernels (vortex_sums.hpp) need not see the case description.

namespace wakesweep::model {

// Evaluation of the wake's Cauchy sums: direct (O(N^2) SIMD sum), reference (plain loop, for
// tests), fmm (fast multipole method, error bounded by fmm_tolerance), automatic (YAML `auto`,
// a C++ keyword: fmm above the measured crossover in N, direct below).
enum class KernelKind { direct, reference, fmm, automatic };

} // namespace wakesweep::model
