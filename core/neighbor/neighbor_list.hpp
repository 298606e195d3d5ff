#pragma once
/// The neighbour-list pass (DESIGN §3, step 1): rebuild the pair lists when the largest
/// displacement plus radius growth since the last build could let an unlisted pair touch,
/// re-sorting particles spatially every few builds, and carrying the contact history over by
/// merge join (pairs keyed by (i, j) in the new order; a swapped pair's history is converted).

#include "core/exec/exec.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

/// True when the lists must be rebuilt before the next force pass.
template <int D>
bool neighborsStale(const WorldState<D>& w) noexcept;

/// Rebuilds pairs, wall pairs, the gather tables and the bonds' pair slots.
template <int D>
void rebuildNeighbors(WorldState<D>& w, Exec& exec);

/// The gather tables of the pair list (PairList::iBegin, jBegin, jPairs) over `particles`
/// bodies, from its sorted (i, j) columns: built by every rebuild and after loading a checkpoint.
template <int D>
void buildGatherTables(PairList<D>& pairs, std::size_t particles);

/// The wall-pair table WallPairList::begin over `particles` bodies, from its sorted particle
/// column (as buildGatherTables).
template <int D>
void buildWallGatherTable(WallPairList<D>& wallPairs, std::size_t particles);

/// Recomputes w.active from the motions and the pair lists, and zeroes the force and torque of
/// the bodies it leaves out (called after loading a checkpoint, and by a build that could not
/// keep the frozen grid; it notes the frozen members in w.frozen for the builds that do).
template <int D>
void refreshActiveSet(WorldState<D>& w);

/// The skin in use [m]: the setting, or half the smallest radius when it is 0.
template <int D>
double effectiveSkin(const WorldState<D>& w) noexcept;

}  // namespace rhizo
