/// The AVX-512 lane kernels (8 lanes). Compiled with -mavx512f -mavx512dq -mavx512vl and no FMA
/// contraction (core/CMakeLists.txt); called only when the CPU has AVX-512 F, DQ and VL
/// (contact_simd.cpp).
#include <immintrin.h>

#define RHIZO_SIMD_NS simd_avx512
#include "core/contact/contact_simd_kernel.hpp"

namespace rhizo {

namespace simd_avx512 {

struct Avx512 {
    using V = double __attribute__((vector_size(64)));
    using M = long __attribute__((vector_size(64)));
    static constexpr int W = 8;
    static V splat(double x) noexcept { return _mm512_set1_pd(x); }
    static V sqrt(V x) noexcept {
        return _mm512_maskz_sqrt_pd(0xFF, x);
    }  // correctly rounded, as sqrtsd
};

}  // namespace simd_avx512

template <int D>
void laneKernelAvx512(LaneBlock<D>& b, int n, const LaneUniform& u, LaneKernelKind kind,
                      double dt) noexcept {
    simd_avx512::laneKernel<simd_avx512::Avx512, D>(b, n, u, kind, dt);
}

template void laneKernelAvx512<2>(LaneBlock<2>&, int, const LaneUniform&, LaneKernelKind,
                                  double) noexcept;
template void laneKernelAvx512<3>(LaneBlock<3>&, int, const LaneUniform&, LaneKernelKind,
                                  double) noexcept;

}  // namespace rhizo
