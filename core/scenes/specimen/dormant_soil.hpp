#pragma once
/// Dormant soil: "nothing spent on soil that does not move". A root grows, is pulled or shears
/// the soil within a few root diameters of itself; far from it the soil stays where it was
/// prepared (tests/bench/README.md measures PRR ≈ 0.01–0.02 beyond 10 d). Freezing that soil
/// (Motion::kFrozen) keeps it in the scene as a fixed, rough boundary that carries the stress it
/// had: the contacts between active and frozen grains keep their state and their force, and the
/// contacts among frozen grains are not listed, so their cost vanishes.
///
/// Measurements: stresses summed over contacts (stressTensor, meanStress) see no frozen–frozen
/// contact, so they are meaningful only where the grains are active (the pullout's soil state
/// measures over the free grains' box); porosity and positions are unaffected.
///
/// At the moment of freezing nothing changes for the active grains: they feel the same contact
/// forces as before (their frozen neighbours are where they were). What the approximation
/// leaves out is the frozen soil's own response, i.e. it is a domain-size question, checked the
/// same way: run with two active regions and compare (the region is the simulated domain).

#include <cstddef>

#include "core/base/status.hpp"
#include "core/observe/soil_metrics.hpp"
#include "core/world/world.hpp"

namespace rhizo {

/// Freezes every free body of material `soil` whose centre lies outside `active` (its velocity
/// and spin set to 0), and returns how many it froze. Other bodies (roots, prescribed bodies,
/// other materials) keep their motion. kInvalidArgument names the field when `active` is not
/// finite or has `lo` ≥ `hi` on an axis, or when `soil` is not a material of the world.
template <int D>
Result<std::size_t> freezeOutside(World<D>& world, const AxisBox<D>& active, MaterialId soil = 0);

/// Wakes every frozen body of material `soil` whose centre lies inside `box` (it resumes at
/// rest: a frozen body has no velocity) and returns how many it woke. Together with
/// freezeOutside it lets the active region follow a growing tip: the soil ahead of it sleeps
/// until the tip comes within a margin. Errors as for freezeOutside.
template <int D>
Result<std::size_t> wakeInside(World<D>& world, const AxisBox<D>& box, MaterialId soil = 0);

/// The axis-aligned box around the segment from `a` to `b` [m], widened by `margin` [m] on
/// every side: the active region around a straight root (seed to tip) or a pull path.
template <int D>
AxisBox<D> boxAround(const Vec<D>& a, const Vec<D>& b, double margin) noexcept {
    const Vec<D> m = Vec<D>::Constant(margin);
    return {a.cwiseMin(b) - m, a.cwiseMax(b) + m};
}

/// The number of frozen bodies.
template <int D>
std::size_t frozenCount(const WorldState<D>& w) noexcept;

}  // namespace rhizo
