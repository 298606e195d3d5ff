// Specimen preparation (core/scenes/specimen) and soil metrics (core/observe/soil_metrics).
// physics.md §5 and V10: a generated specimen reaches its target porosity; unreachable targets
// and malformed specs are reported, not silently mismatched; same seed ⇒ same state at any
// thread count. Specimens here are small (a few hundred bodies) and prepared once per binary.
#include "core/scenes/specimen/specimen.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/observe/soil_metrics.hpp"

namespace rhizo {
namespace {

SpecimenSpec<2> tinySpec2(int threads) {
    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = Vec2(0.05, 0.05);  // ≈ 620 disks of 1.5–2.5 mm
    spec.threads = threads;
    spec.seed = 7;
    return spec;
}

/// The 2D specimen at one thread, prepared once for all tests that read it.
const Result<SpecimenResult<2>>& tiny2() {
    static const auto result =
        std::make_unique<Result<SpecimenResult<2>>>(prepareSpecimen(tinySpec2(1)));
    return *result;
}

TEST(Specimen, V10RadiusExpansionReachesTargetPorosity2D) {
    const auto& r = tiny2();
    ASSERT_TRUE(r) << r.status().toString();
    EXPECT_NEAR(r->porosity, 0.20, 0.01);
    // Recomputed from the returned world, not just the reported number.
    EXPECT_NEAR(porosity(r->world.state(), wallBox(r->world.state())), r->porosity, 1e-12);
    EXPECT_GT(r->particles, 500);
    EXPECT_LT(r->unbalancedRatio, tinySpec2(1).equilibriumRatio);
    EXPECT_GT(r->coordination, 2.5);  // a jammed frictional 2D packing: Z ≳ 3
    EXPECT_GT(r->meanStress, 0.0);
    EXPECT_LT(r->maxOverlapRatio, 0.05);
    EXPECT_EQ(r->world.state().settings.localDamping, 0.0);          // damping only for preparation
    EXPECT_EQ(r->world.state().materials.pair(0, 0).friction, 0.5);  // soil friction restored
    EXPECT_GT(r->steps, 0);
    EXPECT_GT(r->wallTime, 0.0);
}

TEST(Specimen, SameSeedGivesSameStateAtOneAndTwoThreads) {
    const auto& one = tiny2();
    ASSERT_TRUE(one) << one.status().toString();
    const auto two = prepareSpecimen(tinySpec2(2));
    ASSERT_TRUE(two) << two.status().toString();
    EXPECT_EQ(one->world.stateHash(), two->world.stateHash());
    EXPECT_EQ(one->steps, two->steps);
}

TEST(Specimen, UnreachablePorosityIsReportedWithTheDensestReached) {
    SpecimenSpec<2> spec = tinySpec2(2);
    spec.box = Vec2(0.03, 0.03);
    spec.porosity = 0.05;  // far denser than any disk packing of this distribution
    const auto r = prepareSpecimen(spec);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(r.status().message().find("spec.porosity"), std::string::npos);
    EXPECT_NE(r.status().message().find("densest"), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find("size distribution"), std::string::npos);
}

TEST(Specimen, BadSpecsAreRefusedNamingTheField) {
    struct Case {
        const char* field;
        void (*mutate)(SpecimenSpec<2>&);
    };
    const Case cases[] = {
        {"spec.porosity", [](SpecimenSpec<2>& s) { s.porosity = 1.2; }},
        {"spec.porosity", [](SpecimenSpec<2>& s) { s.porosity = 0.0; }},
        {"spec.sizes.minDiameter", [](SpecimenSpec<2>& s) { s.sizes.minDiameter = 0.0; }},
        {"spec.sizes.maxDiameter", [](SpecimenSpec<2>& s) { s.sizes.maxDiameter = 1e-3; }},
        {"spec.box[0]", [](SpecimenSpec<2>& s) { s.box.x() = 0.005; }},
        {"spec.density", [](SpecimenSpec<2>& s) { s.density = -1.0; }},
        {"spec.soil.friction", [](SpecimenSpec<2>& s) { s.soil.friction = -0.1; }},
        {"spec.sizes.fractions[1].massFraction",
         [](SpecimenSpec<2>& s) {
             s.sizes.fractions = {{1e-3, 2e-3, 0.5}, {2e-3, 3e-3, 0.0}};
         }},
        {"spec.threads", [](SpecimenSpec<2>& s) { s.threads = 0; }},
    };
    for (const Case& c : cases) {
        SpecimenSpec<2> spec = tinySpec2(1);
        c.mutate(spec);
        const Status st = validateSpecimenSpec(spec);
        EXPECT_EQ(st.code(), StatusCode::kInvalidArgument) << c.field;
        EXPECT_NE(st.message().find(c.field), std::string::npos) << st.message();
        const auto r = prepareSpecimen(spec);
        EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << c.field;
    }
}

TEST(SoilMetrics, PorosityCountsOnlyThePartOfABodyInsideTheBox) {
    // One disk of radius 1 cm centred 0.5 cm from the low x face of a 4 cm × 4 cm box: the
    // circular segment beyond the face, r²·acos(h/r) − h·√(r² − h²), is not solid.
    WorldSpec<2> ws;
    ws.settings.timeStep = 1e-6;
    ws.materials.density = {1000};
    ContactParams c;
    c.normalStiffness = 1e5;
    ws.materials.contact = {c};
    ParticleSpec<2> p;
    p.radius = 0.01;
    p.position = Vec2(0.005, 0.02);
    ws.particles = {p};
    ws.walls = boxWalls<2>(Vec2(0, 0), Vec2(0.04, 0.04), 0);
    auto world = World<2>::create(ws, 1);
    ASSERT_TRUE(world) << world.status().toString();
    const AxisBox<2> box = wallBox(world->state());
    EXPECT_DOUBLE_EQ(box.volume(), 0.04 * 0.04);
    const double r = 0.01, h = 0.005;
    const double inside = M_PI * r * r - (r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h));
    EXPECT_NEAR(solidVolume(world->state(), box), inside, 1e-15);
    EXPECT_NEAR(porosity(world->state(), box), 1.0 - inside / (0.04 * 0.04), 1e-12);
}

TEST(SoilMetrics, MeanStressOfTwoPressedDisksIsFnLOverDV) {
    // Two disks overlapping by δ with k_n explicit: one contact with F_n = k_n·δ and branch
    // length L, so σ_xx = F_n·L/V and p = F_n·L/(2V) (compression positive).
    WorldSpec<2> ws;
    ws.settings.timeStep = 1e-7;
    ws.materials.density = {1000};
    ContactParams c;
    c.normalStiffness = 1e5;
    c.shearStiffness = 5e4;
    ws.materials.contact = {c};
    ParticleSpec<2> a, b;
    a.radius = b.radius = 0.01;
    a.position = Vec2(0.0, 0.0);
    b.position = Vec2(0.0199, 0.0);
    ws.particles = {a, b};
    auto world = World<2>::create(ws, 1);
    ASSERT_TRUE(world) << world.status().toString();
    ASSERT_TRUE(world->step());
    const AxisBox<2> box{Vec2(-0.05, -0.05), Vec2(0.05, 0.05)};
    const auto& ps = world->state().particles;
    const double length = (ps.position[1] - ps.position[0]).norm();
    const double fn = 1e5 * (0.02 - 0.0199);  // overlap before the step moved them
    const auto sigma = stressTensor(world->state(), box);
    EXPECT_NEAR(sigma(0, 0), fn * length / box.volume(), 1e-6 * fn * length / box.volume());
    EXPECT_NEAR(sigma(1, 1), 0.0, 1e-9);
    EXPECT_NEAR(meanStress(world->state(), box), 0.5 * sigma(0, 0), 1e-12);
    EXPECT_NEAR(coordinationNumber(world->state()), 1.0, 1e-12);
}

}  // namespace
}  // namespace rhizo
