// The reference scene's stages (core/scenes/reference_run): growth and pull with the far soil
// dormant, and the pull's set-up. The scene is shrunk to a test's size — a 0.072 m × 0.048 m box,
// a 12 mm root grown and pulled faster than the scene's rates — since the scene itself
// (≈ 60,000 disks, millions of steps) runs in rhizo-demo --reference and the benches.
#include "core/scenes/reference/reference_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/scenes/specimen/dormant_soil.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {
namespace {

ReferenceScene testScene() {
    ReferenceSceneOptions o;
    o.scale = 0.12;        // 0.072 m × 0.048 m
    o.rootLength = 0.012;  // [m]
    o.threads = 2;
    EXPECT_TRUE(validateReferenceScene(o)) << validateReferenceScene(o).toString();
    ReferenceScene s = referenceScene(o);
    s.growth.roots[0].elongationRate = 0.1;  // [m/s]
    s.pullout.velocity = 0.05;               // [m/s]
    s.pullout.maxDisplacement = 0.003;       // [m]
    s.pullLid.maxSpeed = 0.1;                // [m/s]
    return s;
}

/// The test scene's specimen, prepared once for every test of this file.
const std::vector<std::byte>& specimenBytes() {
    static const std::vector<std::byte> bytes = [] {
        auto soil = prepareSpecimen(testScene().specimen);
        EXPECT_TRUE(soil) << soil.status().toString();
        return soil ? soil->world.saveCheckpoint() : std::vector<std::byte>{};
    }();
    return bytes;
}

TEST(ReferenceRun, GrowsAndPullsWithTheFarSoilDormantAndSetsThePullUp) {
    const ReferenceScene scene = testScene();
    auto world = World<2>::loadCheckpoint(specimenBytes(), 2);
    ASSERT_TRUE(world) << world.status().toString();
    const std::size_t soil = world->state().particles.size();
    const double margin = 0.02;  // [m], two root diameters
    auto grown = growReferenceRoot(*world, scene, margin);
    ASSERT_TRUE(grown) << grown.status().toString();
    ASSERT_EQ(grown->roots.size(), 1u);
    const RootTrajectory<2>& root = grown->roots[0];
    EXPECT_NEAR(root.length, 0.012, 0.0025)
        << root.nodes.size() << " nodes, stopped by soil " << root.stoppedBySoil;
    // Active during growth: the grains within 20 mm of the path, a fraction of the box.
    EXPECT_GT(grown->activeBodies, 0u);
    EXPECT_LT(grown->activeBodies, soil * 3 / 4);
    EXPECT_FALSE(grown->grower.empty());
    // Set up for the pull: the lid follows the pull, the root does not touch the walls.
    const auto& lid = world->state().walls.spec[scene.lidWall].servo;
    EXPECT_TRUE(lid.enabled);
    EXPECT_DOUBLE_EQ(lid.maxSpeed, scene.pullLid.maxSpeed);
    const auto& ps = world->state().particles;
    const MaterialId wall = world->state().walls.spec[0].material;
    for (ParticleId id : {root.nodes[1], root.nodes.back()}) {
        EXPECT_TRUE(world->state().materials.pair(ps.material[world->indexOf(id)], wall).inert);
    }
    // The pull's box is the grown root's, raised by the pull. Frozen first by hand, as a bench
    // does before it perturbs the grains, the pull then freezes nothing more.
    const std::size_t frozenByGrowth = frozenCount(world->state());
    auto first = freezeAroundPull(*world, scene, root, margin);
    ASSERT_TRUE(first) << first.status().toString();
    EXPECT_EQ(frozenCount(world->state()), frozenByGrowth + *first);
    auto pulled = pullReferenceRoot(*world, scene, grown->roots, margin);
    ASSERT_TRUE(pulled) << pulled.status().toString();
    EXPECT_EQ(frozenCount(world->state()), frozenByGrowth + *first);
    EXPECT_EQ(pulled->activeBodies, ps.size() - frozenCount(world->state()));
    const PulloutResult<2>& r = pulled->result;
    EXPECT_GT(r.peakForce, 0.0);
    EXPECT_EQ(r.mode, FailureMode::kSlidingOut);  // σ̄_c = 10 MPa: far above the slip capacity
    EXPECT_EQ(r.brokenBonds, 0);
    EXPECT_GE(r.series.size(), 20u);
    // The study's strength under its two readings (reference_scene.hpp): (A) per width d·t,
    // (B) per circular section π d²/4, t = 1 m, d the clamped node's diameter; B / A = 4t/(π d).
    const double d = r.diameter;
    ASSERT_GT(d, 0.0);
    EXPECT_LE(d, scene.growth.roots[0].diameter * (1.0 + 1e-12));
    EXPECT_NEAR(r.strengthWidth, r.peakForce / (d * 1.0), 1e-12 * r.strengthWidth);
    EXPECT_NEAR(r.strengthSection, r.peakForce * 1.0 / (0.25 * M_PI * d * d),
                1e-12 * r.strengthSection);
    EXPECT_NEAR(r.strengthSection / r.strengthWidth, 4.0 / (M_PI * d), 1e-9 * 4.0 / (M_PI * d));
    EXPECT_EQ(r.strength, r.strengthWidth);
    auto none = freezeAroundPull(*world, scene, root, 0.0);
    ASSERT_TRUE(none);
    EXPECT_EQ(*none, 0u);
}

TEST(ReferenceRun, MarginZeroFreezesNothingTwiceFreezesNothingMoreNoRootIsRefused) {
    const ReferenceScene scene = testScene();
    auto world = World<2>::loadCheckpoint(specimenBytes(), 1);
    ASSERT_TRUE(world) << world.status().toString();
    auto none = freezeAroundGrowth(*world, scene, 0.0);
    ASSERT_TRUE(none) << none.status().toString();
    EXPECT_EQ(*none, 0u);
    EXPECT_EQ(frozenCount(world->state()), 0u);
    auto some = freezeAroundGrowth(*world, scene, 0.02);
    ASSERT_TRUE(some) << some.status().toString();
    EXPECT_GT(*some, 0u);
    EXPECT_EQ(frozenCount(world->state()), *some);
    auto again = freezeAroundGrowth(*world, scene, 0.02);
    ASSERT_TRUE(again);
    EXPECT_EQ(*again, 0u);
    // A start state without a root is refused, naming what is missing.
    auto pulled = pullReferenceRoot(*world, scene, {}, 0.02);
    ASSERT_FALSE(pulled);
    EXPECT_EQ(pulled.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(pulled.status().message().find("no root"), std::string::npos);
}

}  // namespace
}  // namespace rhizo
