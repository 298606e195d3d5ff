// The soil-response measurement (core/observe/growth_response.hpp) against closed forms: a
// square lattice of disks of radius R at spacing 2R has porosity 1 − π/4; emptying a band
// empties its porosity; a uniform stress share gives σ_m = Σ s_p/(D·V); overlapping bands each
// see all of their own points.

#include "core/observe/growth_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rhizo {
namespace {

constexpr double kRadius = 1e-3;  // [m]
constexpr int kCells = 60;        // lattice of 60 × 60 disks over a 0.12 m square

SoilSnapshot<2> lattice() {
    SoilSnapshot<2> s;
    for (int iy = 0; iy < kCells; ++iy) {
        for (int ix = 0; ix < kCells; ++ix) {
            s.position.emplace_back((2 * ix + 1) * kRadius, (2 * iy + 1) * kRadius);
            s.radius.push_back(kRadius);
            s.volume.push_back(bodyVolume<2>(kRadius));
            s.stressShare.push_back(1.0);  // [N·m]
        }
    }
    return s;
}

const std::vector<std::vector<Vec2>> kAxis = {{{0.06, 0.12}, {0.06, 0.0}}};  // vertical, mid-box

AxisBox<2> wholeBox() {
    AxisBox<2> box;
    box.lo = Vec2::Zero();
    box.hi = Vec2::Constant(2 * kCells * kRadius);
    return box;
}

TEST(GrowthResponse, UnchangedLatticeHasItsClosedFormPorosityAndNoChange) {
    const SoilSnapshot<2> s = lattice();
    // Bands whose edges fall on lattice lines (cell centres at odd multiples of R from x = 0.06);
    // a sample spacing incommensurate with the lattice (a commensurate one aliases: 40 samples
    // per diameter count a disk 0.6 % large).
    const auto r = measureGrowthResponse<2>(s, s, kAxis, wholeBox(),
                                            {{0.0, 0.01}, {0.01, 0.03}, {0.03, 1.0}}, 2.9e-5);
    const double exact = 1.0 - std::numbers::pi / 4.0;
    for (const RegionResponse& b : r) {
        EXPECT_NEAR(b.porosityBefore, exact, 2e-3) << "band from " << b.inner;
        EXPECT_EQ(b.porosityAfter, b.porosityBefore);
        EXPECT_EQ(b.porosityReductionRatio, 0.0);
        EXPECT_DOUBLE_EQ(b.stressIncreaseRatio, 1.0);
    }
    // [0.01, 0.03) on both sides of the axis: 2 × 0.02 m × 0.12 m, 10 columns × 60 rows each side.
    // The band's volume to within a sample column at each of its four edges.
    EXPECT_NEAR(r[1].volume, 2 * 0.02 * 0.12, 4 * 2.9e-5 * 0.12);
    EXPECT_EQ(r[1].grains, 2 * 10 * kCells);
    EXPECT_NEAR(r[1].meanStressAfter, 2.0 * 10 * kCells / (2.0 * r[1].volume), 1e-6);
}

TEST(GrowthResponse, EmptiedBandHasPorosityOneAndTheOthersAreUntouched) {
    const SoilSnapshot<2> before = lattice();
    SoilSnapshot<2> after = before;
    for (std::size_t id = 0; id < after.position.size(); ++id) {
        if (std::fabs(after.position[id].x() - 0.06) < 0.01) {  // the grains of [0, 0.01)
            after.radius[id] = 0.0;
            after.volume[id] = 0.0;
        }
    }
    const auto r = measureGrowthResponse<2>(before, after, kAxis, wholeBox(),
                                            {{0.0, 0.01}, {0.01, 0.03}}, 5e-5);
    EXPECT_DOUBLE_EQ(r[0].porosityAfter, 1.0);
    EXPECT_NEAR(r[0].porosityReductionRatio, (r[0].porosityBefore - 1.0) / r[0].porosityBefore,
                1e-12);
    EXPECT_EQ(r[0].grains, 0);
    EXPECT_EQ(r[1].porosityAfter, r[1].porosityBefore);
}

TEST(GrowthResponse, OverlappingBandsEachSeeAllTheirPoints) {
    const SoilSnapshot<2> s = lattice();
    const auto alone = measureGrowthResponse<2>(s, s, kAxis, wholeBox(), {{0.01, 0.03}}, 5e-5);
    const auto overlapped =
        measureGrowthResponse<2>(s, s, kAxis, wholeBox(), {{0.0, 0.02}, {0.01, 0.03}}, 5e-5);
    EXPECT_EQ(overlapped[1].volume, alone[0].volume);
    EXPECT_EQ(overlapped[1].grains, alone[0].grains);
    EXPECT_EQ(overlapped[1].porosityBefore, alone[0].porosityBefore);
    EXPECT_EQ(overlapped[1].meanStressBefore, alone[0].meanStressBefore);
}

}  // namespace
}  // namespace rhizo
