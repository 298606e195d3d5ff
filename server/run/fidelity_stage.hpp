#pragma once
/// The runners' side of a stage's fidelity knobs (core/scenes/fidelity/stage_fidelity.hpp,
/// server/convert/fidelity_convert.hpp): the active region a growth or a pull freezes around,
/// and the metrics that report the knobs a stage ran with.

#include <algorithm>
#include <vector>

#include "core/scenes/fidelity/stage_fidelity.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/specimen/dormant_soil.hpp"
#include "server/jobs/job_record.hpp"

namespace rhizo::server {

/// A growth's active region: the bounding box of every primary root's straight path, from its
/// first node along its initial heading to its total length (laterals: give a margin that
/// covers them).
template <int D>
AxisBox<D> growthRegion(const World<D>& world, const GrowthSpec<D>& spec,
                        const std::vector<RootTrajectory<D>>& roots) {
    AxisBox<D> box{Vec<D>::Constant(1e300), Vec<D>::Constant(-1e300)};
    for (std::size_t k = 0; k < spec.roots.size() && k < roots.size(); ++k) {
        if (roots[k].nodes.empty()) continue;
        const Vec<D> seed = world.state().particles.position[world.indexOf(roots[k].nodes[0])];
        const Vec<D> end = seed + spec.roots[k].totalLength * spec.roots[k].direction.normalized();
        box.lo = box.lo.cwiseMin(seed.cwiseMin(end));
        box.hi = box.hi.cwiseMax(seed.cwiseMax(end));
    }
    return box;
}

/// The knobs a stage ran with and the bodies it kept active, as metrics.
template <int D>
std::vector<Metric> fidelityMetrics(const StageFidelity& k, const World<D>& world) {
    const auto& w = world.state();
    return {{"fidelity_time_step_fraction", k.timeStepFraction, "1"},
            {"fidelity_mass_scale", k.massScale, "1"},
            {"fidelity_stiffness_scale", k.stiffnessScale, "1"},
            {"fidelity_dormant_margin_m", k.dormantMargin, "m"},
            {"fidelity_skin_m", k.skin, "m"},
            {"active_bodies", static_cast<double>(w.particles.size() - frozenCount(w)), "1"},
            {"bodies_total", static_cast<double>(w.particles.size()), "1"}};
}

}  // namespace rhizo::server
