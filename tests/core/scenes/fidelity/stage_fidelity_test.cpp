// The fidelity knobs' closed forms (core/scenes/fidelity/stage_fidelity.hpp): density scaling s_m
// multiplies the stable bound by √s_m and keeps the weights, contact stiffness scaling s_k
// multiplies it by 1/√s_k, the time-step fraction f sets Δt = f × the bound, the margin freezes
// exactly the soil outside the widened region, neutral knobs change nothing, undo restores.

#include "core/scenes/fidelity/stage_fidelity.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/scenes/growth/root_geometry.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/specimen/dormant_soil.hpp"
#include "tests/core/dense_box.hpp"

namespace rhizo {
namespace {

/// A settled 16 × 12 box of disks (touching, so that contact springs bind the bound), no chain.
World<2> settledBox(bool adaptive) {
    testing::DenseBoxOptions<2> o;
    o.perAxis = {16, 12};
    o.chainLength = 0;
    auto w = World<2>::create(testing::denseBox<2>(o), 1);
    EXPECT_TRUE(w.isOk()) << w.status().toString();
    EXPECT_TRUE(w->run(1500).isOk());
    if (adaptive) {
        EXPECT_TRUE(w->setAdaptiveTimeStep(1.0).isOk());  // the cap never binds
    }
    return std::move(*w);
}

AxisBox<2> everywhere() { return {Vec2(-1.0, -1.0), Vec2(1.0, 1.0)}; }

double totalWeight(const World<2>& w) {
    double m = 0.0;
    for (double x : w.state().particles.mass) m += x;
    return m * w.state().settings.gravity.norm();
}

TEST(StageFidelity, MassScaleMultipliesTheStableBoundBySqrtSAndKeepsTheWeights) {
    World<2> w = settledBox(true);
    const double crit = w.criticalStep().timeStep;
    const double dt = w.state().timeStep;
    const double weight = totalWeight(w);
    ASSERT_TRUE(std::isfinite(crit));
    StageFidelity k;
    k.massScale = 9.0;
    auto r = applyStageFidelity(w, k, everywhere());
    ASSERT_TRUE(r.isOk()) << r.status().toString();
    EXPECT_NEAR(w.criticalStep().timeStep / crit, 3.0, 1e-12);
    EXPECT_NEAR(w.state().timeStep / dt, 3.0, 1e-12);
    EXPECT_NEAR(r->timeStepAfter / r->timeStepBefore, 3.0, 1e-12);
    EXPECT_NEAR(totalWeight(w) / weight, 1.0, 1e-12);
    EXPECT_NEAR(w.state().materials.density[0], 9.0 * 2650.0, 1e-9);
    ASSERT_TRUE(undoStageFidelity(w, k).isOk());
    EXPECT_NEAR(w.criticalStep().timeStep / crit, 1.0, 1e-12);
    EXPECT_NEAR(w.state().timeStep / dt, 1.0, 1e-12);
    EXPECT_NEAR(w.state().settings.gravity.y(), -9.81, 1e-12);
}

TEST(StageFidelity, StiffnessScaleMultipliesAContactBoundByOneOverSqrtS) {
    World<2> w = settledBox(true);
    const double crit = w.criticalStep().timeStep;
    const double kn = w.state().materials.pair(0, 0).normalStiffness;
    StageFidelity k;
    k.stiffnessScale = 0.25;
    ASSERT_TRUE(applyStageFidelity(w, k, everywhere()).isOk());
    EXPECT_NEAR(w.criticalStep().timeStep / crit, 2.0, 1e-12);
    EXPECT_DOUBLE_EQ(w.state().materials.pair(0, 0).normalStiffness, 0.25 * kn);
    ASSERT_TRUE(undoStageFidelity(w, k).isOk());
    EXPECT_DOUBLE_EQ(w.state().materials.pair(0, 0).normalStiffness, kn);
}

TEST(StageFidelity, TimeStepFractionSetsTheStepToThatFractionOfTheBound) {
    World<2> w = settledBox(true);
    const double bound = w.state().settings.safetyFactor * w.criticalStep().timeStep;
    EXPECT_NEAR(w.state().timeStep / bound, 1.0, 1e-12);
    StageFidelity k;
    k.timeStepFraction = 0.4;
    ASSERT_TRUE(applyStageFidelity(w, k, everywhere()).isOk());
    EXPECT_NEAR(w.state().timeStep / bound, 0.4, 1e-12);
    // Combined: f·√(s_m/s_k) on a fixed-step world too.
    World<2> fixed = settledBox(false);
    const double dt = fixed.state().timeStep;
    StageFidelity c;
    c.timeStepFraction = 0.5;
    c.massScale = 4.0;
    c.stiffnessScale = 0.25;
    ASSERT_TRUE(applyStageFidelity(fixed, c, everywhere()).isOk());
    EXPECT_NEAR(fixed.state().timeStep / dt, 0.5 * std::sqrt(4.0 / 0.25), 1e-12);
    ASSERT_TRUE(fixed.run(200).isOk());  // the scaled world runs stably
}

TEST(StageFidelity, MarginFreezesExactlyTheSoilOutsideTheWidenedRegion) {
    World<2> w = settledBox(true);
    const AxisBox<2> region{Vec2(0.01, 0.005), Vec2(0.012, 0.015)};
    const double margin = 0.004;
    std::size_t outside = 0;
    for (const Vec2& x : w.state().particles.position) {
        const bool in = x.x() >= region.lo.x() - margin && x.x() < region.hi.x() + margin &&
                        x.y() >= region.lo.y() - margin && x.y() < region.hi.y() + margin;
        outside += in ? 0 : 1;
    }
    ASSERT_GT(outside, 0u);
    StageFidelity k;
    k.dormantMargin = margin;
    auto r = applyStageFidelity(w, k, region);
    ASSERT_TRUE(r.isOk()) << r.status().toString();
    EXPECT_EQ(r->frozen, outside);
    EXPECT_EQ(frozenCount(w.state()), outside);
    EXPECT_EQ(r->activeBodies, w.state().particles.size() - outside);
    ASSERT_TRUE(undoStageFidelity(w, k).isOk());
    EXPECT_EQ(frozenCount(w.state()), 0u);
}

TEST(StageFidelity, NeutralKnobsChangeNothing) {
    World<2> a = settledBox(true);
    World<2> b = settledBox(true);
    ASSERT_TRUE(isNeutral(StageFidelity{}));
    ASSERT_TRUE(applyStageFidelity(b, StageFidelity{}, everywhere()).isOk());
    ASSERT_TRUE(a.run(300).isOk());
    ASSERT_TRUE(b.run(300).isOk());
    EXPECT_EQ(a.stateHash(), b.stateHash());
}

TEST(StageFidelity, SkinIsTheWorldsAndRebuildsTheLists) {
    World<2> w = settledBox(true);
    StageFidelity k;
    k.skin = 2e-4;
    ASSERT_FALSE(isNeutral(k));
    ASSERT_TRUE(applyStageFidelity(w, k, everywhere()).isOk());
    EXPECT_EQ(w.state().settings.skin, 2e-4);
    EXPECT_TRUE(w.state().needRebuild);
    ASSERT_TRUE(w.run(200).isOk());
}

/// A root grown under a mass scale (applied after GrowthRun::start, as the growth runner does)
/// carries it in the nodes it grows: the chain weighs s_m × ρ × its capsule's volume (the root's
/// own mass, root_growth.hpp "Mass"), not ρ × that for the nodes added after the scaling.
TEST(StageFidelity, NodesGrownUnderAMassScaleCarryIt) {
    constexpr double kScale = 4.0, kDensity = 1000.0, kDiameter = 0.01;  // [-], kg/m³, m
    WorldSpec<2> spec;
    spec.settings.timeStep = 1e-5;
    spec.materials.density = {1800.0};
    ContactParams soil;
    soil.effectiveModulus = 50e6;
    soil.normalDampingRatio = 0.2;
    spec.materials.contact = {soil};
    spec.walls = boxWalls<2>(Vec2::Zero(), Vec2(0.2, 0.3), 0);
    auto w = World<2>::create(spec, 1);
    ASSERT_TRUE(w.isOk()) << w.status().toString();
    RootSpec<2> r;
    r.seed = Vec2(0.1, 0.28);
    r.direction = Vec2(0.0, -1.0);
    r.diameter = kDiameter;
    r.segmentLength = 0.006;
    r.totalLength = 0.03;
    r.material.density = kDensity;
    r.rule.gravitropism = 0.0;
    r.expansion.relaxSteps = 5;
    r.expansion.increment = 0.25;
    r.expansion.maxStrainPerStep = 0.02;
    r.elongationRate = 0.5;  // [m/s]; nothing to push aside
    GrowthSpec<2> g;
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*w, g);
    ASSERT_TRUE(grower.isOk()) << grower.status().toString();
    ASSERT_TRUE(w->scaleMasses(kScale).isOk());
    ASSERT_TRUE(grower->growAll(*w).isOk());
    const RootTrajectory<2> root = grower->trajectories(*w)[0];
    ASSERT_EQ(root.nodes.size(), 6u);  // 0.03 m / 6 mm + the seed node
    const auto& ps = w->state().particles;
    double mass = 0.0, length = 0.0;
    for (std::size_t k = 0; k < root.nodes.size(); ++k) {
        mass += ps.mass[w->indexOf(root.nodes[k])];
        if (k > 0)
            length += (ps.position[w->indexOf(root.nodes[k])] -
                       ps.position[w->indexOf(root.nodes[k - 1])])
                          .norm();
    }
    const double volume = root_geometry::crossSection<2>(0.5 * kDiameter) * length +
                          bodyVolume<2>(0.5 * kDiameter);  // [m² per metre]
    EXPECT_NEAR(mass / (kScale * kDensity * volume), 1.0, 0.01);
}

TEST(StageFidelity, ValidationNamesTheField) {
    StageFidelity k;
    k.massScale = 0.5;
    const Status s = validateStageFidelity(k, "pullout.fidelity");
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("pullout.fidelity.massScale = 0.5"), std::string::npos)
        << s.message();
    k = {};
    k.timeStepFraction = 0.0;
    EXPECT_NE(validateStageFidelity(k, "g").message().find("g.timeStepFraction"),
              std::string::npos);
    k = {};
    k.stiffnessScale = 2.0;
    EXPECT_NE(validateStageFidelity(k, "g").message().find("stiffnessScale"), std::string::npos);
    k = {};
    k.dormantMargin = -1.0;
    EXPECT_NE(validateStageFidelity(k, "g").message().find("dormantMargin"), std::string::npos);
}

}  // namespace
}  // namespace rhizo
