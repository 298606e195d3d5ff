// A root without a seed (issue 14, defect 3): one rule, in the core. GrowthRun::start places an
// unset seed at rootSeedNear in the world it starts in and checks it like a given one; the
// validation checks a seed only where one is given; the resolved seed travels in the run's
// checkpoint, and a checkpoint of the old layout (version 3) is refused by name.

#include "core/scenes/growth/root_seed.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "core/base/rng.hpp"
#include "core/scenes/growth/root_growth.hpp"

namespace rhizo {
namespace {

/// A 0.2 m × 0.3 m box with a loose cloud of 1.5–2.5 mm grains in its upper half, no gravity.
WorldSpec<2> boxWithGrains() {
    WorldSpec<2> spec;
    spec.settings.timeStep = 1e-6;
    spec.materials.density = {1800.0};
    ContactParams soil;
    soil.effectiveModulus = 50e6;
    soil.friction = 0.5;
    soil.normalDampingRatio = 0.2;
    spec.materials.contact = {soil};
    spec.walls = boxWalls<2>(Vec2(0.0, 0.0), Vec2(0.2, 0.3), 0);
    Rng rng(5);
    for (int i = 0; i < 200; ++i) {
        ParticleSpec<2> p;
        p.position = {rng.uniform(0.01, 0.19), rng.uniform(0.15, 0.29)};
        p.radius = rng.uniform(0.75e-3, 1.25e-3);
        spec.particles.push_back(p);
    }
    return spec;
}

GrowthSpec<2> unseededGrowth() {
    RootSpec<2> r;
    r.diameter = 0.01;
    r.segmentLength = 0.006;
    r.totalLength = 0.03;
    GrowthSpec<2> g;
    g.roots = {r};
    return g;
}

TEST(RootSeed, AnUnsetSeedStartsTheRootAtTheWidestPoreOfTheWorldItStartsIn) {
    auto world = World<2>::create(boxWithGrains(), 1);
    ASSERT_TRUE(world) << world.status().toString();
    const Vec2 expected = rootSeedNear(*world, 0.01);
    const GrowthSpec<2> g = unseededGrowth();
    ASSERT_FALSE(g.roots[0].seed.has_value());
    auto run = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(run) << run.status().toString();
    const auto t = run->trajectories(*world);
    ASSERT_EQ(t.size(), 1u);
    ASSERT_FALSE(t[0].positions.empty());
    EXPECT_EQ(t[0].positions[0].x(), expected.x());  // the base node, bit for bit
    EXPECT_EQ(t[0].positions[0].y(), expected.y());
    // In the box's middle 40 % across and 0.6–2 diameters below its top.
    EXPECT_GE(expected.x(), 0.3 * 0.2);
    EXPECT_LE(expected.x(), 0.7 * 0.2);
    EXPECT_LE(expected.y(), 0.3 - 0.6 * 0.01);
    EXPECT_GE(expected.y(), 0.3 - 2.0 * 0.01);
}

TEST(RootSeed, ValidationChecksASeedOnlyWhereOneIsGiven) {
    const Vec2 lo(0.0, 0.0), hi(0.2, 0.3);
    GrowthSpec<2> g = unseededGrowth();
    EXPECT_TRUE(validateGrowthSpec(g, lo, hi));
    g.roots[0].seed = Vec2(0.5, 0.1);
    const Status bad = validateGrowthSpec(g, lo, hi);
    ASSERT_EQ(bad.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(bad.message().find("growth.roots[0].seed[0]"), std::string::npos) << bad.message();
    g.roots[0].seed = Vec2(0.1, 0.25);
    EXPECT_TRUE(validateGrowthSpec(g, lo, hi));
}

TEST(RootSeed, TheResolvedSeedTravelsInTheCheckpointAndTheOldLayoutIsRefused) {
    auto world = World<2>::create(boxWithGrains(), 1);
    ASSERT_TRUE(world) << world.status().toString();
    const Vec2 expected = rootSeedNear(*world, 0.01);
    auto run = GrowthRun<2>::start(*world, unseededGrowth());
    ASSERT_TRUE(run) << run.status().toString();
    ASSERT_TRUE(run->advance(*world, 50));
    const auto bytes = run->save();
    auto loaded = GrowthRun<2>::load(bytes);
    ASSERT_TRUE(loaded) << loaded.status().toString();
    EXPECT_EQ(loaded->save(), bytes);
    const auto t = loaded->trajectories(*world);
    EXPECT_EQ(t[0].positions[0].x(), expected.x());  // the anchored base did not move
    EXPECT_EQ(t[0].positions[0].y(), expected.y());
    // The envelope's format version (bytes 8–11) of a version-3 buffer.
    auto old = bytes;
    const std::uint32_t three = 3;
    std::memcpy(old.data() + 8, &three, sizeof three);
    const auto refused = GrowthRun<2>::load(old);
    ASSERT_EQ(refused.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(refused.status().message().find("version 3"), std::string::npos)
        << refused.status().message();
}

}  // namespace
}  // namespace rhizo
