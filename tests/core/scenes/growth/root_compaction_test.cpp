// A thicker root compacts the soil near it more, and the soil far from it hardly at all
// (physics.md §6; the porosity reduction ratio PRR of core/observe/growth_response.hpp).
//
// The specimen is loose (porosity 0.23) so that the soil next to a growing root contracts; a
// dense one (0.20) dilates next to the root, as cavity expansion in a dense granular soil
// should (tests/bench/README.md, "Soil response to root growth"). The lid does not rise as the
// root grows: the root's volume comes out of the pore space, and what the near field does not
// take spreads over the specimen as a PRR of about V_root / V_pores. The box is therefore wide
// — 0.3 m, 37 diameters of the thick root — and the roots short (12 mm, 2–3 segments), which
// keeps that share near 0.02. Servo walls hold 3 kPa on the lid and the far side. Both roots
// grow from the same seed in the same specimen; the measurement follows 20,000 steps of
// relaxation. Measured (bitwise the same at any thread count): PRR 6–30 mm from the axis
// +0.125 (8 mm root) and +0.104 (4 mm); beyond 0.08 m +0.022 and +0.009; volume share ≈ 0.023.
// Between 6 and 16 mm the thin root compacts more (+0.18 against +0.10), beyond 16 mm the
// thick one does (+0.14 against +0.07): the thicker root's zone reaches farther.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/observe/growth_response.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "tests/core/scenes/growth/root_below_lid.hpp"

namespace rhizo {
namespace {

constexpr double kWidth = 0.3;     // [m]
constexpr double kHeight = 0.08;   // [m]
constexpr double kLength = 0.012;  // [m]
/// The radial strain cap per step: 10x the default, so that the cap opens its first pore in
/// 30,000 steps rather than 300,000 (tests/bench/README.md, session 6). It makes the far field
/// compact more (about +0.02 against +0.01 beyond 0.08 m): faster expansion sends more
/// disturbance through a loose specimen.
constexpr double kStrain = 1e-4;

const std::vector<std::byte>& looseSpecimen() {
    static const std::vector<std::byte> bytes = [] {
        SpecimenSpec<2> spec = smallSpecimenSpec();
        spec.box = {kWidth, kHeight};
        spec.porosity = 0.23;
        spec.confiningStress = 3000.0;
        spec.threads = 2;
        auto result = prepareSpecimen(spec);
        EXPECT_TRUE(result) << result.status().toString();
        return result ? result->world.saveCheckpoint() : std::vector<std::byte>{};
    }();
    return bytes;
}

/// "Near the root": 6–30 mm from the axis, the same soil for both roots (from 2 mm off the thin
/// root's surface to 3.75 diameters of the thick one). The thick root's own band [r, 2r) would
/// read the first grain layer's wall effect (tests/bench/README.md).
constexpr ResponseBand kNear{0.006, 0.03};

struct Compaction {
    Status status;
    double near = 0.0;         ///< PRR 6–30 mm from the axis [-]
    double far = 0.0;          ///< PRR beyond 0.08 m (10 thick-root diameters) [-]
    double volumeShare = 0.0;  ///< the root's volume / the specimen's pore volume [-]
    double nearShare = 0.0;    ///< the root's volume / the near band's pore volume [-]
};

Compaction grow(double diameter) {
    auto world = World<2>::loadCheckpoint(looseSpecimen(), 2);
    if (!world) return {world.status()};
    if (Status s = world->step(); !s) return {s};
    const AxisBox<2> box = wallBox(world->state());
    const SoilSnapshot<2> before =
        takeSoilSnapshot(world->state(), std::vector<std::uint8_t>(1, 1));
    GrowthSpec<2> g = test::rootBelowLid(world->state(), diameter, kLength, 0.002);
    g.roots[0].expansion.maxStrainPerStep = kStrain;
    auto grower = GrowthRun<2>::start(*world, g);
    if (!grower) return {grower.status()};
    if (Status s = grower->growAll(*world); !s) return {s};
    if (Status s = world->run(20'000); !s) return {s};
    std::vector<std::uint8_t> soil(world->state().materials.count(), 0);
    soil[0] = 1;
    const SoilSnapshot<2> after = takeSoilSnapshot(world->state(), soil);
    AxisBox<2> inner = box;
    inner.lo += Vec2::Constant(0.006);
    inner.hi -= Vec2::Constant(0.006);
    const auto bands =
        measureGrowthResponse<2>(before, after, {grower->trajectories(*world)[0].positions}, inner,
                                 {{kNear.inner, kNear.outer}, {0.08, 1.0}}, 2e-4);
    Compaction out;
    out.near = bands[0].porosityReductionRatio;
    out.far = bands[1].porosityReductionRatio;
    // The root's volume (a 2D strip with round ends) as a share of the specimen's pore space.
    const double length = grower->trajectories(*world)[0].length;
    const double rootArea = length * diameter + M_PI * 0.25 * diameter * diameter;  // [m²/m]
    out.volumeShare = rootArea / (bands[1].porosityBefore * (box.hi - box.lo).prod());
    out.nearShare = rootArea / (bands[0].porosityBefore * bands[0].volume);
    return out;
}

TEST(RootCompaction, AThickerRootCompactsTheSoilNearItMoreAndTheFarFieldHardlyMoves) {
    const Compaction thick = grow(0.008);
    const Compaction thin = grow(0.004);
    ASSERT_TRUE(thick.status) << thick.status.toString();
    ASSERT_TRUE(thin.status) << thin.status.toString();
    RecordProperty("thickNear", std::to_string(thick.near));
    RecordProperty("thickFar", std::to_string(thick.far));
    RecordProperty("thickVolumeShare", std::to_string(thick.volumeShare));
    RecordProperty("thickNearShare", std::to_string(thick.nearShare));
    RecordProperty("thinNear", std::to_string(thin.near));
    // The thresholds are the root's volume as a share of pore space. If the root's volume came
    // out of the pores evenly, every region's PRR would be the volume share; if it all came out
    // of the near band, the near band's would be nearShare.
    EXPECT_GT(thick.near, 2.0 * thick.volumeShare);  // the compaction is local,
    EXPECT_LT(thick.near, thick.nearShare);          // and no more than the root displaced;
    EXPECT_GT(thin.near, 0.0);                       // the thin root compacts too,
    EXPECT_GT(thick.near, thin.near);                // less;
    EXPECT_LT(std::fabs(thick.far), 1.5 * thick.volumeShare);  // "≈ 0" far away: nothing
    EXPECT_LT(thick.far, 0.25 * thick.near);                   // collapsed there.
}

}  // namespace
}  // namespace rhizo
