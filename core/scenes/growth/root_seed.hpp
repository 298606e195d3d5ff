#pragma once
/// Where a root without an explicit seed starts: the point of widest clearance (to grain
/// surfaces and walls) on a grid over the middle 40 % of the top band of the specimen, from 0.6
/// to 2 root diameters below its top. A seed inside a grain or against a wall starts the root
/// overlapping it (the core sizes the first node by the gap to soil grains only), which the
/// watchdog then stops; a seed in a pore starts clean. Deterministic: a pure function of the
/// world state. Thread-safety: reads the world only.

#include "core/world/world.hpp"

namespace rhizo {

/// The region the seed is chosen in, as fractions: laterally [kSeedLateralStart,
/// kSeedLateralStart + kSeedLateralSpan] of the box on each horizontal axis; vertically from
/// kSeedDepthTop to kSeedDepthTop + kSeedDepthSpan root diameters below the box's top. What
/// validates a root before its specimen exists bounds the seed by this region.
inline constexpr double kSeedLateralStart = 0.3;  ///< [-] of the box width
inline constexpr double kSeedLateralSpan = 0.4;   ///< [-] of the box width
inline constexpr double kSeedDepthTop = 0.6;      ///< [root diameters] below the top
inline constexpr double kSeedDepthSpan = 1.4;     ///< [root diameters]

/// The seed of a root of `diameter` [m] without one, in the world's box (see above) [m].
template <int D>
Vec<D> rootSeedNear(const World<D>& world, double diameter);

}  // namespace rhizo
