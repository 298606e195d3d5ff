#pragma once
/// The SIMD path of the soil contact pass (issue 17 §4): the linear law and the rolling-resistance
/// law (laws/linear_law.hpp, laws/rolling_resistance_law.hpp) evaluated on several touching pairs
/// at once, AVX2 (4 lanes) or AVX-512 (8 lanes), chosen at run time from the CPU.
///
/// Bitwise identical to the scalar kernels: the lane kernels (contact_simd_kernel.hpp) perform
/// the scalar code's operations in its order (Eigen's 3-sums are (a0 + a1) + a2), its branches as
/// blends, the same correctly rounded division and square root, and their translation units are
/// compiled without FMA contraction. The pass gathers each group of touching pairs into a
/// LaneBlock (struct of arrays, one array per scalar), the kernel overwrites the history in place
/// and writes the forces, and the pass scatters them back in pair order (contact_pass.cpp).
///
/// This header is free of Eigen on purpose: the kernels' translation units are compiled for AVX2
/// or AVX-512, and an inline function they shared with the rest of the library could be emitted
/// with those instructions and picked by the linker for every caller.

#include <cstdint>

namespace rhizo {

/// Instruction sets of the SIMD contact path, in increasing order.
enum class SimdLevel : std::uint8_t { kScalar = 0, kAvx2 = 1, kAvx512 = 2 };

/// The best level this CPU runs (AVX-512 needs F, DQ and VL).
SimdLevel cpuSimdLevel() noexcept;

/// The level the contact pass uses: the CPU's, capped by the environment variable
/// RHIZO_CONTACT_SIMD (`scalar`, `avx2` or `avx512`, read once) and by setContactSimdLimit.
SimdLevel contactSimdLevel() noexcept;

/// Caps the level for the whole process (tests compare the paths bit for bit); `kAvx512`
/// removes the cap. Not meant to change while a world steps.
void setContactSimdLimit(SimdLevel limit) noexcept;

/// Pairs per lane block: a multiple of every lane count; a 3D block is ~22 kB (fits L1).
inline constexpr int kLaneBlock = 64;
static_assert(kLaneBlock % 8 == 0);

/// Spin-like components per dimension: 1 in 2D (a scalar), 3 in 3D.
template <int D>
inline constexpr int kLaneSpin = D == 2 ? 1 : 3;

/// One group of touching pairs, one array per scalar (units as in ContactGeometry, ContactMotion,
/// ContactHistory and ContactSprings). Inputs: offset d = xj − xi, its squared length, radii,
/// velocities, spins, history (referenceOverlap already followed down as the linear law does) and,
/// unless the pass's springs are uniform, each pair's springs and parameters. Outputs: the history
/// (overwritten), the force on j and the torques on i and j.
template <int D>
struct alignas(64) LaneBlock {
    static constexpr int S = kLaneSpin<D>;
    alignas(64) double offset[D][kLaneBlock];
    alignas(64) double dist2[kLaneBlock];
    alignas(64) double radiusI[kLaneBlock];
    alignas(64) double radiusJ[kLaneBlock];
    alignas(64) double velocityI[D][kLaneBlock];
    alignas(64) double velocityJ[D][kLaneBlock];
    alignas(64) double spinI[S][kLaneBlock];
    alignas(64) double spinJ[S][kLaneBlock];
    alignas(64) double shearForce[S][kLaneBlock];     ///< in: stored; out: new (on j) [N]
    alignas(64) double rollingMoment[S][kLaneBlock];  ///< in: stored; out: new (on j) [N·m]
    alignas(64) double referenceOverlap[kLaneBlock];  ///< [m], already updated
    // Per-pair springs and parameters (only when the pass's springs are not uniform).
    alignas(64) double kn[kLaneBlock];
    alignas(64) double ks[kLaneBlock];
    alignas(64) double cn[kLaneBlock];
    alignas(64) double cs[kLaneBlock];
    alignas(64) double friction[kLaneBlock];
    alignas(64) double rollingFriction[kLaneBlock];
    alignas(64) double noTension[kLaneBlock];       ///< 1.0 when the normal force is clipped
    alignas(64) double dashpotSliding[kLaneBlock];  ///< 1.0: c_s stays on while sliding
    // Outputs.
    alignas(64) double forceOnJ[D][kLaneBlock];   ///< [N]
    alignas(64) double torqueOnI[S][kLaneBlock];  ///< [N·m]
    alignas(64) double torqueOnJ[S][kLaneBlock];  ///< [N·m]
};

/// The springs and parameters shared by every pair of a pass (the fixed-spring path).
struct LaneUniform {
    double kn, ks, cn, cs;             ///< [N/m], [N/m], [N·s/m], [N·s/m]
    double friction, rollingFriction;  ///< μ, μ_r [-]
    bool noTension, dashpotSliding;
};

/// Which lane kernel: rolling spring or not, per-pair or uniform springs.
struct LaneKernelKind {
    bool rolling;
    bool uniform;
};

/// Evaluates lanes [0, n) of `b` (n ≤ kLaneBlock; lanes up to the next multiple of the lane count
/// must hold finite copies of a valid lane) at time step dt [s]. `u` is read when kind.uniform.
template <int D>
void laneKernelAvx2(LaneBlock<D>& b, int n, const LaneUniform& u, LaneKernelKind kind,
                    double dt) noexcept;
template <int D>
void laneKernelAvx512(LaneBlock<D>& b, int n, const LaneUniform& u, LaneKernelKind kind,
                      double dt) noexcept;

}  // namespace rhizo
