#pragma once
/// The frozen bodies' half of the neighbour build, kept from one build to the next (issue 17 §3:
/// nothing spent on soil that does not move). Frozen bodies (Motion::kFrozen, dormant soil) never
/// move and pair only with live (non-frozen) ones, so their cell grid, their wall pairs and their
/// smallest radius are found once and reused by every build until `valid` is cleared — by a body
/// freezing or waking (World::setMotion), a frozen body's radius changing (World::setRadius), or
/// a frozen body being added. It is derived, never saved: a build finds the same pairs with it or
/// without it, so a world loaded from a checkpoint starts with it invalid and rebuilds it.
///
/// With it, a build bins only the live bodies, and finds the live–frozen pairs by querying the
/// kept grid: findDormantCandidatePairs returns the same set as findCandidatePairs — every pair
/// with |xi − xj| < Ri + Rj + skin but those of two frozen bodies — sorted by (i, j) as that one
/// is, i.e. the same list (the determinism contract), at a cost of O(live bodies) per build.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/exec/exec.hpp"
#include "core/neighbor/cell_grid.hpp"
#include "core/neighbor/neighbor_grid.hpp"
#include "core/particles/particle_store.hpp"
#include "core/walls/wall.hpp"

namespace rhizo {

/// The frozen bodies near one wall, found at the wall's position `point` (normal `normal`): every
/// frozen body whose gap to the plane was below `reach` [m] then. While the wall stays within
/// (reach − skin) / 2 of there with the same normal, its frozen wall pairs are among these.
template <int D>
struct FrozenNearWall {
    Vec<D> point = Vec<D>::Zero();     ///< [m]
    Vec<D> normal = Vec<D>::Zero();    ///< unit
    double reach = -1.0;               ///< [m]; < 0: not found yet
    std::vector<std::int32_t> bodies;  ///< dense indices, ascending
};

template <int D>
struct FrozenGrid {
    bool valid = false;       ///< false: rebuilt from scratch at the next build (the dirty flag)
    double largeAbove = 0.0;  ///< [m] radius above which a body is large (not binned), fixed
    CellGrid<D> grid;         ///< the small frozen bodies
    double maxSmallRadius = 0.0;  ///< [m] largest binned frozen radius
    double minRadius = std::numeric_limits<double>::infinity();  ///< [m] smallest frozen radius
    std::vector<std::int32_t> large;       ///< the large frozen bodies, dense indices, ascending
    std::vector<std::int32_t> live;        ///< every non-frozen body, dense indices, ascending
    std::size_t bodies = 0;                ///< the body count `live` accounts for
    std::vector<FrozenNearWall<D>> walls;  ///< per wall
    /// The frozen bodies in the active set as the last build left it (first bodies of pairs),
    /// dense indices, ascending: the next build zeroes the force of those it leaves out.
    std::vector<std::int32_t> frozenMembers;

    std::size_t frozenCount() const noexcept { return bodies - live.size(); }
};

/// Makes `fg` current for the bodies of `ps`: rebuilt from scratch (O(bodies)) when invalid or
/// when a frozen body was added since; otherwise the bodies added since join `live` (O(added)).
/// Returns true when it kept the grid (the frozen bodies are those of the previous build).
template <int D>
bool refreshFrozenGrid(FrozenGrid<D>& fg, const ParticleStore<D>& ps);

/// Renumbers `fg` after a re-sort that moved old index p to `newIndex[p]`.
template <int D>
void remapFrozenGrid(FrozenGrid<D>& fg, const std::vector<std::int32_t>& newIndex);

/// findCandidatePairs' answer from the kept frozen grid (`fg` current, see refreshFrozenGrid).
template <int D>
void findDormantCandidatePairs(const FrozenGrid<D>& fg, const ParticleStore<D>& ps, double skin,
                               Exec& exec, std::vector<IndexPair>& out);

/// Every (particle, wall) pair with a gap below `skin` [m], sorted — the live bodies searched, the
/// frozen ones from the kept lists (found again for a wall that moved too far or turned).
template <int D>
void findDormantWallPairs(FrozenGrid<D>& fg, const ParticleStore<D>& ps, const WallStore<D>& walls,
                          double skin, std::vector<IndexPair>& out);

}  // namespace rhizo
