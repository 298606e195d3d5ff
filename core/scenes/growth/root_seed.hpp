#pragma once
/// Where a root without an explicit seed starts: the point of widest clearance (to grain
/// surfaces and walls) on a grid over the middle 40 % of the top band of the specimen, from 0.6
/// to 2 root diameters below its top. A seed inside a grain or against a wall starts the root
/// overlapping it (the core sizes the first node by the gap to soil grains only), which the
/// watchdog then stops; a seed in a pore starts clean. Deterministic: a pure function of the
/// world state. Thread-safety: reads the world only.

#include "core/world/world.hpp"

namespace rhizo {

template <int D>
Vec<D> rootSeedNear(const World<D>& world, double diameter);

}  // namespace rhizo
