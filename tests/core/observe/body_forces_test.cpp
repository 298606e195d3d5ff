// lateralNormalForceOnChain (core/observe/body_forces.hpp): the shaft's share of the normal load
// on a chain, against the closed form F_n·|sin angle(normal, axis)| contact by contact.

#include "core/observe/body_forces.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/world/world.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 1e-3;    // [m]
constexpr double kOverlap = 1e-4;   // of every grain on the chain [m]
constexpr double kStiffness = 1e5;  // k_n [N/m per m]

/// A vertical chain of three touching disks (ids 0–2, base at the top) and three grains (ids
/// 3–5) pressing on it with the same overlap: one from the side of the middle node, one under the
/// tip along the axis, one at 45° on the base node.
World<2> chainWithGrains() {
    WorldSpec<2> spec;
    spec.settings.timeStep = 1e-9;  // one step moves nothing measurable
    spec.materials.density = {2500};
    ContactParams c;
    c.normalStiffness = kStiffness;
    c.shearStiffness = kStiffness / 3.5;
    spec.materials.contact = {c};
    auto disk = [](Vec2 x) {
        ParticleSpec<2> p;
        p.radius = kRadius;
        p.position = x;
        return p;
    };
    const double touch = 2.0 * kRadius - kOverlap;  // centre distance of a pressing grain [m]
    spec.particles = {disk({0, 0}),
                      disk({0, -2 * kRadius}),
                      disk({0, -4 * kRadius}),
                      disk({touch, -2 * kRadius}),
                      disk({0, -4 * kRadius - touch}),
                      disk({touch / std::sqrt(2.0), touch / std::sqrt(2.0)})};
    auto world = World<2>::create(spec, 1);
    EXPECT_TRUE(world) << world.status().toString();
    EXPECT_TRUE(world->step());
    return std::move(*world);
}

TEST(BodyForces, TheChainsShaftLoadCountsEachContactByTheSineOfItsAngleToTheAxis) {
    const World<2> world = chainWithGrains();
    const std::vector<ParticleId> chain = {0, 1, 2};
    const double total = normalForceOnSet(world.state(), BodySet::of(chain));
    const double shaft = lateralNormalForceOnChain<2>(world.state(), chain);
    // Each grain pushes with k_n·δ: the side one wholly lateral, the end bearing not at all, the
    // one at 45° with sin 45°.
    const double each = kStiffness * kOverlap;  // [N/m]
    EXPECT_NEAR(total, 3.0 * each, 1e-6 * each);
    EXPECT_NEAR(shaft, (1.0 + std::sqrt(0.5)) * each, 1e-6 * each);
    // Without the chain's own axis there is nothing to measure.
    EXPECT_EQ(lateralNormalForceOnChain<2>(world.state(), std::vector<ParticleId>{1}), 0.0);
}

}  // namespace
}  // namespace rhizo
