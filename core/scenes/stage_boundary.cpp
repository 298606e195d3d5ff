// The walls of a stage (stage_boundary.hpp).

#include "core/scenes/stage_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "core/contact/contact_params.hpp"

namespace rhizo {

ServoSettings stressServo(double stress, double area, double maxSpeed) noexcept {
    ServoSettings s;
    s.enabled = true;
    s.targetStress = stress;
    s.targetForce = 0.0;
    s.area = area;
    s.maxSpeed = maxSpeed;
    return s;
}

ServoSettings rigidWall(double area) noexcept {
    ServoSettings s;
    s.enabled = false;
    s.area = area;
    return s;
}

double pullLidSpeed(double lidSpeed, double pullVelocity) noexcept {
    return std::fmax(lidSpeed, 2.0 * pullVelocity);
}

template <int D>
Status applyStageBoundary(World<D>& world, const StageBoundary& boundary) {
    if (boundary.lid) {
        const std::optional<std::size_t> lid = lidWall(world.state().walls);
        if (!lid) {
            return invalidArgument("boundary.lid: the world has no top wall (normal -e_" +
                                   std::to_string(D - 1) + ")");
        }
        RHIZO_RETURN_IF_ERROR(world.setWallServo(*lid, *boundary.lid));
    }
    if (boundary.side) {
        const std::optional<std::size_t> side = sideWall(world.state().walls);
        if (!side) return invalidArgument("boundary.side: the world has no wall with normal -e_0");
        RHIZO_RETURN_IF_ERROR(world.setWallServo(*side, *boundary.side));
    }
    return Status::ok();
}

template <int D>
Status setUpPullThroughLid(World<D>& world, const RootTrajectory<D>& root,
                           const std::optional<ServoSettings>& lid) {
    if (root.nodes.size() < 2) {
        return failedPrecondition("pull through the lid: the root has " +
                                  std::to_string(root.nodes.size()) +
                                  " node(s); a pull needs at least two bonded nodes");
    }
    const auto& ps = world.state().particles;
    std::set<MaterialId> wallMaterials;
    for (const auto& w : world.state().walls.spec) wallMaterials.insert(w.material);
    // The first node below the base and the tip carry the root's two materials.
    for (ParticleId id : {root.nodes[1], root.nodes.back()}) {
        const MaterialId rootMaterial = ps.material[world.indexOf(id)];
        for (MaterialId wall : wallMaterials) {
            RHIZO_RETURN_IF_ERROR(world.setContactParams(rootMaterial, wall, inertContact()));
        }
    }
    if (lid) {
        StageBoundary b;
        b.lid = lid;
        RHIZO_RETURN_IF_ERROR(applyStageBoundary(world, b));
    }
    return Status::ok();
}

template Status applyStageBoundary<2>(World<2>&, const StageBoundary&);
template Status applyStageBoundary<3>(World<3>&, const StageBoundary&);
template Status setUpPullThroughLid<2>(World<2>&, const RootTrajectory<2>&,
                                       const std::optional<ServoSettings>&);
template Status setUpPullThroughLid<3>(World<3>&, const RootTrajectory<3>&,
                                       const std::optional<ServoSettings>&);

}  // namespace rhizo
