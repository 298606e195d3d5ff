// A stage's walls (core/scenes/stage_boundary.hpp): the lid and the side found by their normals,
// a servo at zero stress as a free surface (the wall follows a grain that pushes it, at most at
// its speed cap), a rigid wall stays, and the pull through the lid makes the root's materials
// inert with the walls.
#include "core/scenes/stage_boundary.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rhizo {
namespace {

/// One grain of radius 1 mm resting against the lid of a 10 mm box, pressed into it by 10 µm,
/// no gravity: the lid carries the grain's spring force k_n·δ = 1 N/m.
World<2> boxWithGrainUnderLid() {
    WorldSpec<2> spec;
    spec.settings.timeStep = 1e-6;
    spec.settings.gravity = Vec2::Zero();
    spec.materials.density = {2500};
    ContactParams c;
    c.normalStiffness = 1e5;
    c.shearStiffness = 4e4;
    spec.materials.contact = {c};
    spec.walls = boxWalls<2>(Vec2::Zero(), Vec2::Constant(0.01), 0);
    ParticleSpec<2> p;
    p.position = Vec2(0.005, 0.01 - 1e-3 + 1e-5);
    p.radius = 1e-3;
    p.motion = Motion::kPrescribed;  // held: it pushes, the lid alone may move
    spec.particles = {p};
    auto world = World<2>::create(spec, 1);
    EXPECT_TRUE(world) << world.status().toString();
    return std::move(world).value();
}

TEST(StageBoundary, FindsTheLidAndTheSideByTheirNormals) {
    WallStore<2> walls;
    walls.spec = boxWalls<2>(Vec2::Zero(), Vec2(0.6, 0.4), 0);
    EXPECT_EQ(lidWall(walls).value_or(99), 3u);   // −e_y
    EXPECT_EQ(sideWall(walls).value_or(99), 1u);  // −e_x
    EXPECT_EQ(sideArea<2>(Vec2::Zero(), Vec2(0.6, 0.4)), 0.4);
    EXPECT_EQ(sideArea<3>(Vec3::Zero(), Vec3(0.6, 0.4, 0.5)), 0.4 * 0.5);
    walls.spec.erase(walls.spec.begin() + 1);
    EXPECT_FALSE(sideWall(walls));
}

TEST(StageBoundary, AFreeSurfaceFollowsTheSoilARigidLidStays) {
    // Free surface: target 0, so the grain's 1 N/m is all error; the lid moves away from it at
    // most at the cap, 1 mm/s here, and stops once it has lost the contact (the 10 µm overlap).
    World<2> free = boxWithGrainUnderLid();
    StageBoundary b;
    b.lid = stressServo(0.0, 0.01, 1e-3);
    ASSERT_TRUE(applyStageBoundary(free, b));
    EXPECT_EQ(free.state().walls.spec[3].servo.target(), 0.0);
    ASSERT_TRUE(free.run(200));
    const double rise = free.state().walls.spec[3].point.y() - 0.01;
    EXPECT_GT(rise, 0.0);
    EXPECT_LE(rise, 200 * 1e-6 * 1e-3 * (1.0 + 1e-9));  // steps × Δt × cap
    ASSERT_TRUE(free.run(20000));
    EXPECT_NEAR(free.state().walls.spec[3].point.y() - 0.01, 1e-5, 2e-6);  // the overlap, undone
    // Rigid: the same push does not move it.
    World<2> rigid = boxWithGrainUnderLid();
    b.lid = rigidWall(0.01);
    b.side = rigidWall(0.01);
    ASSERT_TRUE(applyStageBoundary(rigid, b));
    ASSERT_TRUE(rigid.run(200));
    EXPECT_EQ(rigid.state().walls.spec[3].point.y(), 0.01);
}

TEST(StageBoundary, AMissingWallAndAShortRootAreRefusedByName) {
    WorldSpec<2> spec;
    spec.settings.timeStep = 1e-6;
    spec.materials.density = {2500};
    ContactParams c;
    c.normalStiffness = 1e5;
    c.shearStiffness = 4e4;
    spec.materials.contact = {c};
    auto open = World<2>::create(spec, 1);  // no walls
    ASSERT_TRUE(open) << open.status().toString();
    StageBoundary b;
    b.side = stressServo(5e3, 0.01, 0.1);
    const Status side = applyStageBoundary(*open, b);
    EXPECT_EQ(side.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(side.message(), "boundary.side: the world has no wall with normal -e_0");
    b = {};
    b.lid = stressServo(0.0, 0.01, 0.1);
    EXPECT_NE(applyStageBoundary(*open, b).message().find("boundary.lid"), std::string::npos);
    RootTrajectory<2> root{};
    const Status pull = setUpPullThroughLid(*open, root, std::nullopt);
    EXPECT_EQ(pull.code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(pull.message().find("0 node(s)"), std::string::npos) << pull.message();
}

TEST(StageBoundary, APullsLidFollowsTwiceThePullVelocity) {
    EXPECT_EQ(pullLidSpeed(0.1, 0.005), 0.1);  // the reference pull: the growth's cap
    EXPECT_EQ(pullLidSpeed(0.1, 0.2), 0.4);
}

}  // namespace
}  // namespace rhizo
