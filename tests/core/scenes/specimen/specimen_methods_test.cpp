// Specimen preparation beyond the default 2D radius expansion (physics.md §5): layered deposition
// under gravity, a confining stress held by servo walls, and the shipped 3D preset. Small boxes.
#include <gtest/gtest.h>

#include <cmath>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {
namespace {

TEST(SpecimenMethods, LayeredDepositionGivesThePorosityItsFrictionGivesAndChecksIt) {
    // Disks rained in layers at μ = 0.5 settle near the loosest jammed state (≈ 0.25–0.27 in
    // so small a box; radius expansion jams at 0.245 at this friction). The lid follows the bed
    // down at the preparation stress, then stays where it ends.
    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = Vec2(0.04, 0.04);
    spec.method = PreparationMethod::kLayeredDeposition;
    spec.threads = 2;
    spec.porosity = 0.26;
    const auto r = prepareSpecimen(spec);
    ASSERT_TRUE(r) << r.status().toString();
    EXPECT_NEAR(r->porosity, spec.porosity, 0.01);
    EXPECT_NEAR(porosity(r->world.state(), wallBox(r->world.state())), r->porosity, 1e-12);
    EXPECT_LT(r->unbalancedRatio, spec.equilibriumRatio);
    const WallSpec<2>& lid = r->world.state().walls.spec[3];
    EXPECT_FALSE(lid.servo.enabled);
    EXPECT_EQ(lid.velocity, Vec2::Zero());

    spec.porosity = 0.20;  // denser than deposition at this friction gives: reported
    const auto dense = prepareSpecimen(spec);
    ASSERT_FALSE(dense);
    EXPECT_EQ(dense.status().code(), StatusCode::kFailedPrecondition);
    EXPECT_NE(dense.status().message().find("layered deposition gave porosity"), std::string::npos)
        << dense.status().message();
    EXPECT_NE(dense.status().message().find("spec.porosity"), std::string::npos);
}

TEST(SpecimenMethods, ConfiningServoWallsHoldTheConfiningStress) {
    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = Vec2(0.04, 0.04);
    spec.threads = 2;
    spec.confiningStress = 10e3;  // [Pa]
    const auto r = prepareSpecimen(spec);
    ASSERT_TRUE(r) << r.status().toString();
    EXPECT_NEAR(r->porosity, spec.porosity, 0.01);
    const auto& walls = r->world.state().walls;
    int servos = 0;
    for (std::size_t k = 0; k < walls.size(); ++k) {
        const WallSpec<2>& w = walls.spec[k];
        if (!w.servo.enabled) continue;
        ++servos;
        // The high wall of each axis: force = σ × the face length (2D: N/m), within 5 %.
        const int axis = std::fabs(w.normal.x()) > 0.5 ? 0 : 1;
        const double face = r->box.hi[1 - axis] - r->box.lo[1 - axis];
        EXPECT_NEAR(std::fabs(walls.force[k][axis]), spec.confiningStress * face,
                    0.05 * spec.confiningStress * face)
            << "wall " << k;
    }
    EXPECT_EQ(servos, 2);
    EXPECT_NEAR(r->meanStress, spec.confiningStress, 0.1 * spec.confiningStress);
}

TEST(SpecimenMethods, ThreeDimensionalPresetReachesItsTarget) {
    SpecimenSpec<3> spec = smallSpecimenSpec3();
    spec.threads = 2;
    const auto r = prepareSpecimen(spec);
    ASSERT_TRUE(r) << r.status().toString();
    EXPECT_NEAR(r->porosity, spec.porosity, 0.01);
    EXPECT_GT(r->particles, 1500);
    EXPECT_GT(r->coordination, 3.5);  // a jammed frictional sphere packing: Z ≳ 4
    EXPECT_LT(r->unbalancedRatio, spec.equilibriumRatio);
    EXPECT_EQ(r->world.state().materials.pair(0, 0).friction, spec.soil.friction);
}

}  // namespace
}  // namespace rhizo
