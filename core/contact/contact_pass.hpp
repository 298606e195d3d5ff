#pragma once
/// The contact pass (DESIGN §3, step 3) and the particle–wall contact pass. The contact pass is
/// parallel over first bodies: each pair writes only its own history and j-side slots
/// (forceOnJ, torqueOnJ), and each first body i gets the sum over its pairs, in pair order, as its
/// partial total in ParticleStore::force/torque (the gather adds the rest). The wall pass is
/// parallel over wall pairs, each writing its own slot. The law is chosen once per pass.
/// Bonded pairs are skipped here: the bond pass writes their slots (torqueOnI included).
/// The linear and rolling-resistance laws run on SIMD lanes when the CPU has AVX2 or AVX-512,
/// bit for bit as the scalar kernels (contact_simd.hpp; RHIZO_CONTACT_SIMD=scalar turns it off).

#include "core/exec/exec.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

template <int D>
void computeContactForces(WorldState<D>& w, Exec& exec);

template <int D>
void computeWallForces(WorldState<D>& w, Exec& exec);

}  // namespace rhizo
