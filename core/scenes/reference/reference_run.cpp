// The reference scene's growth and pull stages (reference_run.hpp).

#include "core/scenes/reference/reference_run.hpp"

#include <string>

#include "core/scenes/specimen/dormant_soil.hpp"
#include "core/scenes/stage_boundary.hpp"

namespace rhizo {

Result<std::size_t> freezeAroundGrowth(World<2>& world, const ReferenceScene& scene,
                                       double margin) {
    if (margin <= 0.0) return std::size_t{0};
    if (scene.growth.roots.empty())
        return invalidArgument("reference growth: the scene has no root");
    const RootSpec<2>& spec = scene.growth.roots[0];
    if (!spec.seed)
        return invalidArgument("reference growth: the root has no seed to freeze around");
    const Vec2 end = *spec.seed + spec.totalLength * spec.direction.normalized();
    return freezeOutside(world, boxAround<2>(*spec.seed, end, margin));
}

Result<ReferenceGrowth> growReferenceRoot(World<2>& world, const ReferenceScene& scene,
                                          double margin, const GrowthProgress& progress) {
    StageBoundary boundary;
    if (scene.lid.enabled) boundary.lid = scene.lid;
    boundary.side = scene.side;
    RHIZO_RETURN_IF_ERROR(applyStageBoundary(world, boundary));
    auto frozen = freezeAroundGrowth(world, scene, margin);
    if (!frozen) return frozen.status();
    ReferenceGrowth g;
    g.activeBodies = world.state().particles.size() - frozenCount(world.state());
    const std::int64_t step0 = world.state().step;
    auto grower = GrowthRun<2>::start(world, scene.growth);
    if (!grower) return grower.status();
    RHIZO_RETURN_IF_ERROR(grower->growAll(world, progress));
    g.steps = world.state().step - step0;
    g.roots = grower->trajectories(world);
    g.grower = grower->save();
    // The root leaves through the lid: its materials stop touching the walls, and the lid
    // follows the pull (stage_boundary.hpp).
    std::optional<ServoSettings> pullLid;
    if (scene.pullLid.enabled) pullLid = scene.pullLid;
    RHIZO_RETURN_IF_ERROR(setUpPullThroughLid(world, g.roots[0], pullLid));
    return g;
}

Result<std::size_t> freezeAroundPull(World<2>& world, const ReferenceScene& scene,
                                     const RootTrajectory<2>& root, double margin) {
    if (margin <= 0.0) return std::size_t{0};
    if (root.nodes.empty()) return invalidArgument("reference pull: the root has no node");
    const auto& ps = world.state().particles;
    const Vec2 top = ps.position[world.indexOf(root.nodes.front())];
    const Vec2 tip = ps.position[world.indexOf(root.nodes.back())];
    AxisBox<2> box = boxAround<2>(top, tip, margin);
    box.hi.y() += scene.pullout.maxDisplacement;  // the root rises by up to this much
    return freezeOutside(world, box);
}

Result<ReferencePull> pullReferenceRoot(World<2>& world, const ReferenceScene& scene,
                                        const std::vector<RootTrajectory<2>>& roots, double margin,
                                        const PulloutProgress& progress) {
    if (roots.empty()) return invalidArgument("reference pull: the start state has no root");
    auto frozen = freezeAroundPull(world, scene, roots[0], margin);
    if (!frozen) return frozen.status();
    ReferencePull p;
    p.activeBodies = world.state().particles.size() - frozenCount(world.state());
    auto r = runPullout(world, roots, scene.pullout, progress);
    if (!r) return r.status();
    p.result = std::move(*r);
    return p;
}

}  // namespace rhizo
