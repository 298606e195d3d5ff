#pragma once
/// Candidate pairs by a uniform cell grid (linked cells), sized by the ordinary (soil) particles.
///
/// Particles with a radius above `kLargeRatio` × the median are "large" (root nodes among soil
/// grains). They are not binned — one of them would inflate every cell — but query the cells
/// their own sphere + skin covers; large–large pairs are found by brute force (they are few).
/// The grid spans the ordinary particles' bounding box; if that box is huge for the particle
/// count (a particle far away), the cells grow so their count stays O(N): correct, just slower.
///
/// Output: every pair with |xi − xj| < Ri + Rj + skin, as (i, j), i < j, sorted — but for pairs of
/// two frozen bodies (Motion::kFrozen, dormant soil), which are left out. A frozen body is binned
/// but does not search: its pairs come from its free neighbours' searches, so that dormant soil
/// costs its binning alone. Deterministic: fixed chunks of particles fill their own buffers,
/// concatenated in chunk order (and sorted as a whole when bodies are frozen).

#include <cstdint>
#include <utility>
#include <vector>

#include "core/exec/exec.hpp"
#include "core/particles/particle_store.hpp"

namespace rhizo {

using IndexPair = std::pair<std::int32_t, std::int32_t>;

inline constexpr double kLargeRatio = 2.0;

template <int D>
void findCandidatePairs(const ParticleStore<D>& particles, double skin, Exec& exec,
                        std::vector<IndexPair>& out);

/// A permutation that sorts particles by the cell (of size `cellSize`) their centre lies in,
/// stable within a cell: new index k holds old index order[k].
template <int D>
std::vector<std::int32_t> spatialOrder(const ParticleStore<D>& particles, double cellSize);

}  // namespace rhizo
