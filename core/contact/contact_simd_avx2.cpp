/// The AVX2 lane kernels (4 lanes). Compiled with -mavx2 and no FMA contraction
/// (core/CMakeLists.txt); called only when the CPU has AVX2 (contact_simd.cpp).
#include <immintrin.h>

#define RHIZO_SIMD_NS simd_avx2
#include "core/contact/contact_simd_kernel.hpp"

namespace rhizo {

namespace simd_avx2 {

struct Avx2 {
    using V = double __attribute__((vector_size(32)));
    using M = long __attribute__((vector_size(32)));
    static constexpr int W = 4;
    static V splat(double x) noexcept { return _mm256_set1_pd(x); }
    static V sqrt(V x) noexcept { return _mm256_sqrt_pd(x); }  // correctly rounded, as sqrtsd
};

}  // namespace simd_avx2

template <int D>
void laneKernelAvx2(LaneBlock<D>& b, int n, const LaneUniform& u, LaneKernelKind kind,
                    double dt) noexcept {
    simd_avx2::laneKernel<simd_avx2::Avx2, D>(b, n, u, kind, dt);
}

template void laneKernelAvx2<2>(LaneBlock<2>&, int, const LaneUniform&, LaneKernelKind,
                                double) noexcept;
template void laneKernelAvx2<3>(LaneBlock<3>&, int, const LaneUniform&, LaneKernelKind,
                                double) noexcept;

}  // namespace rhizo
