#pragma once
/// The growth spec of the soil tests' one vertical root, shared by the growth-in-soil and the
/// compaction tests.

#include <cmath>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/growth/root_growth.hpp"

namespace rhizo::test {

/// One root growing straight down at 0.1 m/s from 0.6 d below the lid of the specimen's box,
/// `offset` [m] right of its centre, with nodes 0.6 d apart; the surface is held at the stress
/// the lid carries now. Callers adjust `roots[0]` further.
inline GrowthSpec<2> rootBelowLid(const WorldState<2>& w, double diameter, double length,
                                  double offset) {
    const AxisBox<2> box = wallBox(w);
    RootSpec<2> r;
    r.seed = {0.5 * (box.lo.x() + box.hi.x()) + offset, box.hi.y() - 0.6 * diameter};
    r.direction = {0.0, -1.0};
    r.diameter = diameter;
    r.segmentLength = 0.6 * diameter;
    r.totalLength = length;
    r.elongationRate = 0.1;  // [m/s]
    GrowthSpec<2> g;
    g.roots = {r};
    g.surcharge = std::fabs(w.walls.force.back().y()) / (box.hi.x() - box.lo.x());
    return g;
}

}  // namespace rhizo::test
