// The reference scene's spec files (tests/studies/reference/) through the service's own
// converters, against the core's scene definition (core/scenes/reference/reference_scene.hpp):
// every core field the files turn into equals referenceScene()'s, so the two cannot drift
// apart. The full-size files are converted, never run (hours on 2 cores); the reduced growth is
// the same scene at scale 0.25.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/scenes/reference/reference_scene.hpp"
#include "core/scenes/stage_boundary.hpp"
#include "server/convert/fidelity_convert.hpp"
#include "server/convert/growth_convert.hpp"
#include "server/convert/pullout_convert.hpp"
#include "server/convert/spec_json.hpp"
#include "server/convert/specimen_convert.hpp"
#include "server/convert/trial_convert.hpp"
#include "tests/service/study_file.hpp"

namespace rhizo::server {
namespace {

void expectSameContact(const ContactParams& a, const ContactParams& b, const char* what) {
    SCOPED_TRACE(what);
    EXPECT_EQ(a.effectiveModulus, b.effectiveModulus);
    EXPECT_EQ(a.stiffnessRatio, b.stiffnessRatio);
    EXPECT_EQ(a.normalStiffness, b.normalStiffness);
    EXPECT_EQ(a.shearStiffness, b.shearStiffness);
    EXPECT_EQ(a.friction, b.friction);
    EXPECT_EQ(a.rollingFriction, b.rollingFriction);
    EXPECT_EQ(a.normalDampingRatio, b.normalDampingRatio);
    EXPECT_EQ(a.shearDampingRatio, b.shearDampingRatio);
    EXPECT_EQ(a.normalDampingCoeff, b.normalDampingCoeff);
    EXPECT_EQ(a.shearDampingCoeff, b.shearDampingCoeff);
    EXPECT_EQ(a.noTension, b.noTension);
    EXPECT_EQ(a.shearDashpotWhileSliding, b.shearDashpotWhileSliding);
    EXPECT_EQ(a.inert, b.inert);
}

void expectSameSpecimen(const SpecimenSpec<2>& a, const SpecimenSpec<2>& b) {
    EXPECT_EQ(a.box, b.box);
    EXPECT_EQ(a.sizes.minDiameter, b.sizes.minDiameter);
    EXPECT_EQ(a.sizes.maxDiameter, b.sizes.maxDiameter);
    EXPECT_EQ(a.sizes.fractions.size(), b.sizes.fractions.size());
    EXPECT_EQ(a.density, b.density);
    EXPECT_EQ(a.porosity, b.porosity);
    expectSameContact(a.soil, b.soil, "specimen.soil");
    expectSameContact(a.wall, b.wall, "specimen.wall");
    EXPECT_EQ(a.method, b.method);
    EXPECT_EQ(a.contactModel, b.contactModel);
    EXPECT_EQ(a.equilibriumRatio, b.equilibriumRatio);
    EXPECT_EQ(a.preparationStress, b.preparationStress);
    EXPECT_EQ(a.localDamping, b.localDamping);
    EXPECT_EQ(a.lowerFriction, b.lowerFriction);
    EXPECT_EQ(a.gravity, b.gravity);
    EXPECT_EQ(a.gravityAcceleration, b.gravityAcceleration);
    EXPECT_EQ(a.confiningStress, b.confiningStress);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.threads, b.threads);
    EXPECT_EQ(a.maxSteps, b.maxSteps);
    EXPECT_EQ(a.timeStepFraction, b.timeStepFraction);
}

void expectSameRoot(const RootSpec<2>& a, const RootSpec<2>& b) {
    ASSERT_TRUE(a.seed && b.seed);
    EXPECT_EQ(*a.seed, *b.seed);
    EXPECT_EQ(a.direction, b.direction);
    EXPECT_EQ(a.diameter, b.diameter);
    EXPECT_EQ(a.taper, b.taper);
    EXPECT_EQ(a.segmentLength, b.segmentLength);
    EXPECT_EQ(a.totalLength, b.totalLength);
    EXPECT_EQ(a.elongationRate, b.elongationRate);
    EXPECT_EQ(a.anchorBase, b.anchorBase);
    const auto &m = a.material, &n = b.material;
    EXPECT_EQ(m.density, n.density);
    EXPECT_EQ(m.soilFriction, n.soilFriction);
    EXPECT_EQ(m.soilRollingFriction, n.soilRollingFriction);
    EXPECT_EQ(m.bond.modulus, n.bond.modulus);
    EXPECT_EQ(m.bond.stiffnessRatio, n.bond.stiffnessRatio);
    EXPECT_EQ(m.bond.tensileStrength, n.bond.tensileStrength);
    EXPECT_EQ(m.bond.cohesion, n.bond.cohesion);
    EXPECT_EQ(m.bond.frictionAngle, n.bond.frictionAngle);
    EXPECT_EQ(m.bond.radiusMultiplier, n.bond.radiusMultiplier);
    EXPECT_EQ(m.bond.momentFactor, n.bond.momentFactor);
    const auto &r = a.rule, &u = b.rule;
    EXPECT_EQ(r.gravitropism, u.gravitropism);
    EXPECT_EQ(r.growthPressure, u.growthPressure);
    EXPECT_EQ(r.maxTurn, u.maxTurn);
    EXPECT_EQ(r.candidates, u.candidates);
    EXPECT_EQ(r.deflectLimit, u.deflectLimit);
    EXPECT_EQ(r.growingZoneStiffness, u.growingZoneStiffness);
    const auto &e = a.expansion, &f = b.expansion;
    EXPECT_EQ(e.initialFraction, f.initialFraction);
    EXPECT_EQ(e.increment, f.increment);
    EXPECT_EQ(e.relaxSteps, f.relaxSteps);
    EXPECT_EQ(e.maxStrainPerStep, f.maxStrainPerStep);
    EXPECT_EQ(a.branching.enabled, b.branching.enabled);
}

void expectSameServo(const ServoSettings& a, const ServoSettings& b, const char* what) {
    SCOPED_TRACE(what);
    EXPECT_EQ(a.enabled, b.enabled);
    EXPECT_EQ(a.targetForce, b.targetForce);
    EXPECT_EQ(a.targetStress, b.targetStress);
    EXPECT_EQ(a.area, b.area);
    EXPECT_EQ(a.relaxation, b.relaxation);
    EXPECT_EQ(a.maxSpeed, b.maxSpeed);
}

/// The growth file resolved as a submission resolves it (the embedded specimen first), and its
/// core specs, checked against the scene at `options`.
void expectGrowthIsTheScene(const std::string& file, const ReferenceSceneOptions& options) {
    SCOPED_TRACE(file);
    v1::JobSpec job = testing::loadStudy("reference", file);
    ASSERT_TRUE(job.has_growth());
    v1::GrowthSpec& g = *job.mutable_growth();
    v1::SpecimenSpec& sp = *g.mutable_specimen()->mutable_spec();
    const Status specimen = resolveSpecimen(sp, "growth.specimen.spec", Limits{});
    ASSERT_TRUE(specimen.isOk()) << specimen.toString();
    const Status growth = resolveGrowth(g, specimenBox(sp), "growth", Limits{});
    ASSERT_TRUE(growth.isOk()) << growth.toString();
    auto core = growthToCore<2>(g, specimenBox(sp), "growth", Limits{});
    ASSERT_TRUE(core) << core.status().toString();

    const ReferenceScene scene = referenceScene(options);
    expectSameSpecimen(toCoreSpecimen<2>(sp, options.threads), scene.specimen);
    ASSERT_EQ(core->spec.roots.size(), 1u);
    expectSameRoot(core->spec.roots[0], scene.growth.roots[0]);
    EXPECT_EQ(core->spec.maxTimeStep, scene.growth.maxTimeStep);
    EXPECT_EQ(core->spec.maxSteps, scene.growth.maxSteps);
    EXPECT_EQ(core->spec.gravitropismDirection, scene.growth.gravitropismDirection);
    EXPECT_EQ(core->spec.surcharge, scene.growth.surcharge);
    // The lid a servo at the scene's surcharge (0: the free surface), the side rigid (the
    // study's rigid box), both set before the growth starts as the scene's run sets them
    // (stage_boundary.hpp).
    EXPECT_FALSE(core->surchargeFromLid);
    ASSERT_TRUE(core->boundary.lid && core->boundary.side);
    expectSameServo(*core->boundary.lid, scene.lid, "lid");
    EXPECT_EQ(core->boundary.lid->targetStress, options.surcharge);  // [Pa]
    expectSameServo(*core->boundary.side, scene.side, "side");
    EXPECT_FALSE(core->boundary.side->enabled);
    EXPECT_EQ(core->fidelity.dormantMargin, kReferenceDormantMargin);
    // The scene's walls are the ones the stages find by normal.
    WallStore<2> walls;
    walls.spec = boxWalls<2>(Vec2::Zero(), scene.specimen.box, 0);
    EXPECT_EQ(lidWall(walls).value_or(99), scene.lidWall);
    EXPECT_EQ(sideWall(walls).value_or(99), scene.sideWall);
}

TEST(ReferenceSpecs, TheGrowthFilesAreTheReferenceScene) {
    expectGrowthIsTheScene("growth.json", ReferenceSceneOptions{});
    ReferenceSceneOptions reduced;
    reduced.scale = 0.25;  // 0.15 m × 0.1 m, the same 40 mm root
    ASSERT_TRUE(validateReferenceScene(reduced)) << validateReferenceScene(reduced).toString();
    expectGrowthIsTheScene("growth_reduced.json", reduced);
}

/// The study-scale scene of tests/studies/README.md: the root grown to 0.2 m at 0.1 m/s and
/// p_g 3 MPa under a 1 kPa lid, pulled 6 mm under the same lid (rhizo-demo --reference
/// --root-length 0.2 --growth-pressure 3e6 --elongation-rate 0.1 --surcharge 1000
/// --pull-distance 0.006).
ReferenceSceneOptions studyScale() {
    ReferenceSceneOptions o;
    o.rootLength = 0.2;
    o.growthPressure = 3e6;
    o.elongationRate = 0.1;
    o.surcharge = 1000.0;
    o.pullDistance = 0.006;
    return o;
}

TEST(ReferenceSpecs, TheStudyScaleGrowthFileIsTheSceneAtTheStudysScale) {
    ASSERT_TRUE(validateReferenceScene(studyScale()))
        << validateReferenceScene(studyScale()).toString();
    expectGrowthIsTheScene("growth_0.2m.json", studyScale());
}

/// The pullout file at `file` against the scene at `options`.
void expectPulloutIsTheScene(const std::string& file, const ReferenceSceneOptions& options) {
    SCOPED_TRACE(file);
    v1::JobSpec job = testing::loadStudy("reference", file);
    ASSERT_TRUE(job.has_pullout());
    v1::PulloutSpec& p = *job.mutable_pullout();
    // It names its growth by id, the README's pipeline: j-2 is growth.json's growth on a fresh
    // database (j-1 its specimen).
    EXPECT_EQ(p.growth().job_id(), "j-2");
    const Status resolved = resolvePullout(p, 1, "pullout", Limits{});
    ASSERT_TRUE(resolved.isOk()) << resolved.toString();
    auto core = pulloutToCore<2>(p, "pullout", Limits{});
    ASSERT_TRUE(core) << core.status().toString();
    const ReferenceScene scene = referenceScene(options);
    const PulloutSpec<2>& s = scene.pullout;
    EXPECT_EQ(core->clamp.root, s.clamp.root);
    EXPECT_EQ(core->clamp.nodes, s.clamp.nodes);
    // The scene pulls along +y (kVertical); the file gives that direction (kGiven, [0, 1]):
    // the pull's direction vector is +e_y either way (pullout.cpp).
    EXPECT_EQ(s.directionMode, PullDirection::kVertical);
    EXPECT_EQ(core->directionMode, PullDirection::kGiven);
    EXPECT_EQ(core->direction, Vec2::Unit(1));
    EXPECT_EQ(core->velocity, s.velocity);
    EXPECT_EQ(core->maxDisplacement, s.maxDisplacement);
    EXPECT_EQ(core->stopWhenOut, s.stopWhenOut);
    EXPECT_EQ(core->stopForceFraction, s.stopForceFraction);
    EXPECT_EQ(core->sampleInterval, s.sampleInterval);
    EXPECT_EQ(core->maxSteps, s.maxSteps);
    EXPECT_EQ(core->quasiStaticLimit, s.quasiStaticLimit);
    // The pull's lid: the scene's (a free surface or the surcharge) with the pull's speed cap,
    // on the box's width (the area the runner reads off the grown world's walls).
    const auto lid = pullLidToCore(p, scene.specimen.box.x());
    ASSERT_TRUE(lid);
    expectSameServo(*lid, scene.pullLid, "pullLid");
    auto fidelity = fidelityToCore(p.fidelity(), p.fidelity_knobs(), "pullout");
    ASSERT_TRUE(fidelity) << fidelity.status().toString();
    EXPECT_EQ(fidelity->dormantMargin, kReferenceDormantMargin);
}

TEST(ReferenceSpecs, ThePulloutFileIsTheReferencePull) {
    expectPulloutIsTheScene("pullout.json", ReferenceSceneOptions{});
}

TEST(ReferenceSpecs, TheStudyScalePulloutFileIsTheStudyScalePull) {
    expectPulloutIsTheScene("pullout_0.2m.json", studyScale());
}

TEST(ReferenceSpecs, AGrowthWithoutLidOrSideResolvesAsBefore) {
    // Unset lid and side keep surcharge_pa's meaning and leave the stored spec (and so its hash)
    // as it was: nothing is filled in, no boundary is set.
    v1::GrowthSpec g;
    auto& r = *g.add_roots();
    r.set_diameter_m(0.003);
    r.set_total_length_m(0.006);
    const std::vector<double> box = {0.025, 0.025};
    ASSERT_TRUE(resolveGrowth(g, box, "growth", Limits{}).isOk());
    EXPECT_FALSE(g.has_lid());
    EXPECT_FALSE(g.has_side());
    EXPECT_EQ(toJson(g).find("\"lid\""), std::string::npos);
    EXPECT_EQ(toJson(g).find("\"side\""), std::string::npos);
    auto core = growthToCore<2>(g, box, "growth", Limits{});
    ASSERT_TRUE(core);
    EXPECT_TRUE(core->surchargeFromLid);
    EXPECT_FALSE(core->boundary.lid || core->boundary.side);
    g.set_surcharge_pa(0.0);  // 0: walls left rigid
    core = growthToCore<2>(g, box, "growth", Limits{});
    ASSERT_TRUE(core);
    EXPECT_FALSE(core->surchargeFromLid);
    EXPECT_EQ(core->spec.surcharge, 0.0);
    EXPECT_FALSE(core->boundary.lid || core->boundary.side);
}

}  // namespace
}  // namespace rhizo::server
