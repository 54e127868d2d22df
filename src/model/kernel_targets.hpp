#pragma once
// Private to src/model: the per-ISA compilation of the hot loops (vortex_sums.cpp,
// wake_sums.cpp, fmm.cpp). A kernel body is written once as an always-inline function and
// compiled three times, into functions with the target attributes below; kernel_isa()
// (vortex_sums.hpp) picks the one every call uses. GCC on x86-64 only; elsewhere (or with
// WAKESWEEP_NO_CLONES) all three are the portable build.

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(WAKESWEEP_NO_CLONES)
#define WAKESWEEP_X86_ISAS 1
#define WAKESWEEP_TARGET_V3 __attribute__((target("arch=x86-64-v3")))
#if !defined(WAKESWEEP_NO_AVX512)
#define WAKESWEEP_HAVE_V4 1
#define WAKESWEEP_TARGET_V4 __attribute__((target("arch=x86-64-v4")))
#else
#define WAKESWEEP_TARGET_V4 WAKESWEEP_TARGET_V3
#endif
#define WAKESWEEP_INLINE inline __attribute__((always_inline))
#else
#define WAKESWEEP_TARGET_V3
#define WAKESWEEP_TARGET_V4
#define WAKESWEEP_INLINE inline
#endif

#include <cstddef>

namespace wakesweep::model::detail {

// GCC vector of W doubles, W = the width of one register of the build (8 AVX-512, 4 AVX2,
// 2 SSE2): kernels that keep their accumulators in registers across a loop, with no reduction
// across lanes (GCC 12 takes no dependent vector_size, hence the specialisations). Used only
// inside always-inline bodies, never passed across a call (that would change the ABI per ISA).
template <std::size_t W>
struct VecOf;
template <>
struct VecOf<8> {
    typedef double type __attribute__((vector_size(64)));
};
template <>
struct VecOf<4> {
    typedef double type __attribute__((vector_size(32)));
};
template <>
struct VecOf<2> {
    typedef double type __attribute__((vector_size(16)));
};

} // namespace wakesweep::model::detail
