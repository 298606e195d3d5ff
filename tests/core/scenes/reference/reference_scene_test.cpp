// The reference scene definition (core/scenes/reference_scene): the study's numbers
// (physics.md's table), the reduced box, and validation. Nothing is simulated here; the scene
// itself runs in rhizo-pullout-reference (tests/bench).
#include "core/scenes/reference/reference_scene.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rhizo {
namespace {

TEST(ReferenceScene, FullScaleSpecsCarryTheStudysNumbersAndValidate) {
    const ReferenceSceneOptions options;  // scale 1
    ASSERT_TRUE(validateReferenceScene(options)) << validateReferenceScene(options).toString();
    const ReferenceScene s = referenceScene(options);
    // Soil: 2D, 0.6 m × 0.4 m, 1.5–2.5 mm, 1800 kg/m³, porosity 0.20 (physics.md's table).
    EXPECT_EQ(s.specimen.box, Vec2(0.6, 0.4));
    EXPECT_EQ(s.specimen.sizes.minDiameter, 1.5e-3);
    EXPECT_EQ(s.specimen.sizes.maxDiameter, 2.5e-3);
    EXPECT_TRUE(s.specimen.sizes.fractions.empty());
    EXPECT_EQ(s.specimen.density, 1800.0);
    EXPECT_EQ(s.specimen.porosity, 0.20);
    EXPECT_EQ(s.specimen.confiningStress, 0.0);  // a rigid box
    // Root: 10 mm, σ̄_c = 10 MPa, one root seeded at mid-width inside the box, growing down.
    ASSERT_EQ(s.growth.roots.size(), 1u);
    const RootSpec<2>& root = s.growth.roots[0];
    EXPECT_EQ(root.diameter, 0.01);
    EXPECT_EQ(root.material.bond.tensileStrength, 10e6);
    EXPECT_EQ(root.direction, Vec2(0.0, -1.0));
    EXPECT_DOUBLE_EQ(root.seed->x(), 0.3);
    EXPECT_LT(root.seed->y() + 0.5 * root.diameter, 0.4);
    EXPECT_GT(root.seed->y() - root.totalLength, 0.0);
    EXPECT_EQ(root.rule.growthPressure, RootSpec<2>{}.rule.growthPressure);  // p_g: the default
    ReferenceSceneOptions pushed;
    pushed.growthPressure = 3e6;  // [Pa]
    EXPECT_EQ(referenceScene(pushed).growth.roots[0].rule.growthPressure, 3e6);
    // The growth's step budget: the default's for the 40 mm root, 5× it for 0.2 m.
    const std::int64_t budget = GrowthSpec<2>{}.maxSteps;
    EXPECT_EQ(s.growth.maxSteps, budget);
    ReferenceSceneOptions deep;
    deep.rootLength = 0.2;  // [m]
    EXPECT_EQ(referenceScene(deep).growth.maxSteps, 5 * budget);
    // ... and with the simulated time: 5× the rate is 5× fewer steps, never below the default.
    deep.elongationRate = 0.1;  // [m/s]
    EXPECT_EQ(referenceScene(deep).growth.roots[0].elongationRate, 0.1);
    EXPECT_EQ(referenceScene(deep).growth.maxSteps, budget);
    deep.elongationRate = 0.01;  // [m/s]
    EXPECT_EQ(referenceScene(deep).growth.maxSteps, 10 * budget);
    ReferenceSceneOptions pulled;
    pulled.pullVelocity = 0.002;  // [m/s]
    pulled.pullDistance = 0.004;  // [m]
    EXPECT_EQ(referenceScene(pulled).pullout.velocity, 0.002);
    EXPECT_EQ(referenceScene(pulled).pullout.maxDisplacement, 0.004);
    // Its 2D break capacity at λ = 1 (physics.md §7): σ̄_c·d = 100 kN/m per metre.
    const BondSection<2> section = bondSection<2>(root.material.bond, 0.005, 0.005);
    EXPECT_DOUBLE_EQ(root.material.bond.tensileStrength * section.area, 1e5);
    // The pull: vertical, positive velocity and displacement; the lid a free surface.
    EXPECT_EQ(s.pullout.directionMode, PullDirection::kVertical);
    EXPECT_TRUE(validatePulloutNumbers(s.pullout));
    EXPECT_TRUE(s.lid.enabled);
    EXPECT_EQ(s.lid.target(), 0.0);
    EXPECT_EQ(s.lidWall, 3u);  // boxWalls: the high-y wall
    // During the pull the lid can follow the soil the root drags up.
    EXPECT_TRUE(s.pullLid.enabled);
    EXPECT_EQ(s.pullLid.target(), 0.0);
    EXPECT_GE(s.pullLid.maxSpeed, s.pullout.velocity);
}

TEST(ReferenceScene, ReducedBoxScalesTheBoxAndKeepsTheRoot) {
    ReferenceSceneOptions small;
    small.scale = 0.2;
    ASSERT_TRUE(validateReferenceScene(small)) << validateReferenceScene(small).toString();
    const ReferenceScene a = referenceScene(small);
    const ReferenceScene full = referenceScene({});
    EXPECT_NEAR(a.specimen.box.x(), 0.12, 1e-15);
    EXPECT_NEAR(a.specimen.box.y(), 0.08, 1e-15);
    EXPECT_DOUBLE_EQ(a.growth.roots[0].seed->x(), 0.06);
    EXPECT_EQ(a.growth.roots[0].diameter, full.growth.roots[0].diameter);
    EXPECT_EQ(a.growth.roots[0].totalLength, full.growth.roots[0].totalLength);
    EXPECT_EQ(a.pullout.velocity, full.pullout.velocity);
    EXPECT_EQ(a.lid.area, a.specimen.box.x());  // the lid servo acts on the box width
    // The domain-size check's wider box: width alone changes, the root stays centred.
    ReferenceSceneOptions wide = small;
    wide.width = 0.18;
    ASSERT_TRUE(validateReferenceScene(wide));
    const ReferenceScene b = referenceScene(wide);
    EXPECT_EQ(b.specimen.box, Vec2(0.18, a.specimen.box.y()));
    EXPECT_DOUBLE_EQ(b.growth.roots[0].seed->x(), 0.09);
    EXPECT_EQ(b.growth.roots[0].seed->y(), a.growth.roots[0].seed->y());
}

TEST(ReferenceScene, ConfinedPreparationAndSurchargeFixTheStressState) {
    ReferenceSceneOptions o;
    o.scale = 0.2;
    o.surcharge = 5e3;
    o.confiningStress = 4e3;
    ASSERT_TRUE(validateReferenceScene(o)) << validateReferenceScene(o).toString();
    const ReferenceScene s = referenceScene(o);
    EXPECT_EQ(s.specimen.confiningStress, 4e3);  // servo walls in the final preparation cycles
    EXPECT_EQ(s.lid.target(), 5e3 * s.specimen.box.x());  // the overburden per metre [N/m]
    EXPECT_EQ(s.pullLid.target(), s.lid.target());
    EXPECT_TRUE(s.side.enabled);  // a constant-stress side wall for growth and pull
    EXPECT_EQ(s.side.target(), 4e3 * s.specimen.box.y());
    EXPECT_EQ(s.sideWall, 1u);                      // boxWalls: the high-x wall
    EXPECT_FALSE(referenceScene({}).side.enabled);  // the study's rigid box
}

TEST(ReferenceScene, BadOptionsAreRefusedNamingTheField) {
    struct Case {
        const char* field;
        ReferenceSceneOptions options;
    };
    auto with = [](auto mutate) {
        ReferenceSceneOptions o;
        mutate(o);
        return o;
    };
    const Case cases[] = {
        {"reference.scale", with([](auto& o) { o.scale = 0.0; })},
        {"reference.scale", with([](auto& o) { o.scale = 1.5; })},
        {"reference.scale", with([](auto& o) { o.scale = 0.1; })},  // 40 mm deep: no room below
        {"reference.width", with([](auto& o) { o.width = -0.1; })},
        {"reference.width", with([](auto& o) {
             o.scale = 0.2;
             o.width = 0.03;  // narrower than the root and 10 grains each side
         })},
        {"reference.rootLength", with([](auto& o) { o.rootLength = 0.0; })},
        {"reference.growthPressure", with([](auto& o) { o.growthPressure = 0.0; })},
        {"reference.growthPressure", with([](auto& o) { o.growthPressure = NAN; })},
        {"reference.elongationRate", with([](auto& o) { o.elongationRate = 0.0; })},
        {"reference.pullVelocity", with([](auto& o) { o.pullVelocity = -0.005; })},
        {"reference.pullDistance", with([](auto& o) { o.pullDistance = INFINITY; })},
        {"reference.threads", with([](auto& o) { o.threads = 0; })},
        {"reference.surcharge", with([](auto& o) { o.surcharge = -1.0; })},
        {"reference.confiningStress", with([](auto& o) { o.confiningStress = -5e3; })},
    };
    for (const Case& c : cases) {
        const Status s = validateReferenceScene(c.options);
        ASSERT_FALSE(s) << c.field;
        EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << c.field;
        EXPECT_NE(s.message().find(c.field), std::string::npos) << s.message();
    }
}

}  // namespace
}  // namespace rhizo
