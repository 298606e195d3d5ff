// The direction rule's pure core (direction_rule.hpp): the candidate headings, the free-growth
// heading of the sine law in closed form, and the least-cost choice with its fixed tie-break.

#include "core/scenes/growth/direction_rule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rhizo {
namespace {

TEST(DirectionRule, FreeGrowthFollowsTheSineLawInClosedForm) {
    // tan(φ'/2) = tan(φ/2)·exp(−σ_g·s) for a heading φ off gravity, in 2D and 3D.
    const double sigma = 40.0, s = 0.006, phi = 30.0 * M_PI / 180.0;
    const double expected = 2.0 * std::atan(std::tan(0.5 * phi) * std::exp(-sigma * s));
    const Vec2 t2(std::sin(phi), -std::cos(phi));
    const Vec2 f2 = freeGrowthHeading<2>(t2, Vec2(0.0, -1.0), sigma, s, 0.35);
    EXPECT_NEAR(angleBetween<2>(f2, Vec2(0.0, -1.0)), expected, 1e-14);
    EXPECT_GT(f2.x(), 0.0);  // turned towards gravity, not past it
    const Vec3 t3(std::sin(phi), 0.0, -std::cos(phi));
    const Vec3 f3 = freeGrowthHeading<3>(t3, Vec3(0.0, 0.0, -1.0), sigma, s, 0.35);
    EXPECT_NEAR(angleBetween<3>(f3, Vec3(0.0, 0.0, -1.0)), expected, 1e-14);
    EXPECT_NEAR(f3.y(), 0.0, 1e-15);  // in the plane of t̂ and ĝ
    // The turn is capped at θ_max; without gravity there is none.
    const Vec2 level(1.0, 0.0);
    EXPECT_NEAR(
        angleBetween<2>(freeGrowthHeading<2>(level, Vec2(0.0, -1.0), 1000.0, s, 0.1), level), 0.1,
        1e-14);
    EXPECT_EQ(freeGrowthHeading<2>(level, Vec2::Zero(), sigma, s, 0.35), level);
}

TEST(DirectionRule, CandidatesFanOutToTheMaximumTurnInAFixedOrder) {
    DirectionRule rule;
    rule.maxTurn = 0.3;
    rule.candidates = 3;
    const Vec2 t(0.0, -1.0), free(0.1, -1.0);
    const auto c2 = candidateHeadings<2>(t, free, Vec2(0.0, -1.0), rule);
    ASSERT_EQ(c2.size(), 2u + 2u * 3u);
    EXPECT_NEAR(angleBetween<2>(c2[0], free.normalized()), 0.0, 1e-15);  // free growth first
    EXPECT_EQ(c2[1], t);                                                 // then straight on
    for (int k = 1; k <= 3; ++k) {  // then +kΔ (counter-clockwise) before −kΔ
        const Vec2 plus = c2[2 * k], minus = c2[2 * k + 1];
        EXPECT_NEAR(angleBetween<2>(plus, t), 0.1 * k, 1e-14);
        EXPECT_NEAR(angleBetween<2>(minus, t), 0.1 * k, 1e-14);
        EXPECT_GT(t.x() * plus.y() - t.y() * plus.x(), 0.0);
        EXPECT_LT(t.x() * minus.y() - t.y() * minus.x(), 0.0);
    }
    // 3D: rings of 6k azimuths at polar angles kΔ, the first azimuth towards gravity.
    const Vec3 t3 = Vec3(1.0, 0.0, -1.0).normalized();
    const auto c3 = candidateHeadings<3>(t3, t3, Vec3(0.0, 0.0, -1.0), rule);
    ASSERT_EQ(c3.size(), 2u + 6u + 12u + 18u);
    std::size_t at = 2;
    for (int k = 1; k <= 3; ++k) {
        for (int a = 0; a < 6 * k; ++a, ++at) {
            EXPECT_NEAR(angleBetween<3>(c3[at], t3), 0.1 * k, 1e-12) << k << " " << a;
            EXPECT_NEAR(c3[at].norm(), 1.0, 1e-15);
        }
    }
    EXPECT_LT(c3[2].z(), t3.z());  // ring 1, azimuth 0 leans towards gravity
}

TEST(DirectionRule, LeastCostWeighsImpedanceAgainstBendingAndBreaksTiesByOrder) {
    const double fg = 1000.0;  // growth force [N/m]
    // Candidate 0 straight ahead into 600 N/m, 1 and 2 at ±0.1 rad into nothing.
    const std::vector<double> impedance = {600.0, 0.0, 0.0};
    const std::vector<double> off = {0.0, 0.1, 0.1};
    const std::vector<std::uint8_t> none(3, 0);
    // C = 0.6 ahead; 100·0.01 = 1 aside with β_b = 100: keeps its heading.
    HeadingPick stiff = leastCostHeading(impedance, off, none, fg, 100.0);
    EXPECT_EQ(stiff.index, 0);
    EXPECT_DOUBLE_EQ(stiff.cost, 0.6);
    EXPECT_TRUE(stiff.passable);
    // β_b = 10: 0.1 aside beats 0.6 ahead; the two sides tie and the earlier one wins, always.
    for (int repeat = 0; repeat < 3; ++repeat) {
        HeadingPick soft = leastCostHeading(impedance, off, none, fg, 10.0);
        EXPECT_EQ(soft.index, 1);
        EXPECT_NEAR(soft.cost, 0.1, 1e-15);
    }
    // A candidate the cap stalled on is out; an impassable one (I ≥ F_g) only as a last resort.
    const std::vector<std::uint8_t> triedFirstSide = {0, 1, 0};
    EXPECT_EQ(leastCostHeading(impedance, off, triedFirstSide, fg, 10.0).index, 2);
    const std::vector<double> wall = {5000.0, 2000.0, 1000.0};
    const HeadingPick lastResort = leastCostHeading(wall, off, none, fg, 10.0);
    EXPECT_EQ(lastResort.index, 2);  // C = 1.1, the least of the impassable ones
    EXPECT_FALSE(lastResort.passable);
    const std::vector<std::uint8_t> all(3, 1);
    EXPECT_EQ(leastCostHeading(wall, off, all, fg, 10.0).index, -1);  // all tried: none left
}

TEST(DirectionRule, BendingCoefficientIsTheSegmentsBendingEnergyOverItsGrowthWork) {
    // EI·Δθ²/(2s) over F_g·s for EI = 0.5 N·m, F_g = 2000 N/m, s = 5 mm: β_b = 0.5/(2·2000·25e-6).
    EXPECT_DOUBLE_EQ(bendingCoefficient(0.5, 2000.0, 0.005), 0.5 / (2.0 * 2000.0 * 25e-6));
}

TEST(DirectionRule, SharedMeasureOfTwoDisksOrBallsIsTheLensInClosedForm) {
    // Apart, touching and nested: nothing, nothing, the smaller whole.
    EXPECT_EQ(sharedMeasure<2>(1.0, 0.5, 2.0), 0.0);
    EXPECT_EQ(sharedMeasure<3>(1.0, 0.5, 1.5), 0.0);
    EXPECT_DOUBLE_EQ(sharedMeasure<2>(1.0, 0.5, 0.2), M_PI * 0.25);
    EXPECT_DOUBLE_EQ(sharedMeasure<3>(1.0, 0.5, 0.5), 4.0 / 3.0 * M_PI * 0.125);
    // Two unit disks one radius apart: the lens 2π/3 − √3/2; two unit balls: 5π/12.
    EXPECT_NEAR(sharedMeasure<2>(1.0, 1.0, 1.0), 2.0 * M_PI / 3.0 - std::sqrt(3.0) / 2.0, 1e-14);
    EXPECT_NEAR(sharedMeasure<3>(1.0, 1.0, 1.0), 5.0 * M_PI / 12.0, 1e-14);
    // Continuous where a small disk enters a large one (d = R − r): the small one whole.
    EXPECT_NEAR(sharedMeasure<2>(2.0, 0.5, 1.5 + 1e-9), M_PI * 0.25, 1e-8);
    EXPECT_NEAR(sharedMeasure<3>(2.0, 0.5, 1.5 + 1e-9), M_PI / 6.0, 1e-8);
}

TEST(DirectionRule, WindowSolidFractionOfCloseLatticesIsTheirPackingFraction) {
    // Touching disks on a hexagonal lattice fill π/(2√3) of the plane, touching balls on an fcc
    // lattice π/(3√2) of space. A window of radius 10 r reads that within 0.005: the lens areas
    // are exact, so only the lattice's discreteness at the window's rim remains, and 0.005 is an
    // eighth of the loosest-to-densest range (0.04) the density factor has to resolve.
    const double r = 1e-3, window = 10 * r;
    std::vector<Vec2> disks;
    for (int j = -14; j <= 14; ++j) {
        for (int i = -14; i <= 14; ++i)
            disks.emplace_back(2 * r * i + (j % 2 != 0 ? r : 0.0), std::sqrt(3.0) * r * j);
    }
    std::vector<Vec3> balls;
    const double a = 2.0 * std::sqrt(2.0) * r;  // the fcc cube's edge
    const Vec3 basis[] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = -6; i <= 6; ++i) {
        for (int j = -6; j <= 6; ++j) {
            for (int k = -6; k <= 6; ++k) {
                for (const Vec3& b : basis) balls.push_back(a * (Vec3(i, j, k) + b));
            }
        }
    }
    auto all = [](std::size_t n) {
        std::vector<std::int32_t> m(n);
        for (std::size_t k = 0; k < n; ++k) m[k] = static_cast<std::int32_t>(k);
        return m;
    };
    const std::vector<double> radii2(disks.size(), r), radii3(balls.size(), r);
    const auto members2 = all(disks.size()), members3 = all(balls.size());
    for (const Vec2& c : {Vec2(0.0, 0.0), Vec2(0.3 * r, 0.7 * r)}) {
        EXPECT_NEAR(windowSolidFraction<2>(disks, radii2, members2, c, window),
                    M_PI / (2.0 * std::sqrt(3.0)), 0.005);
    }
    for (const Vec3& c : {Vec3(0.0, 0.0, 0.0), Vec3(0.3 * r, 0.7 * r, 0.2 * r)}) {
        EXPECT_NEAR(windowSolidFraction<3>(balls, radii3, members3, c, window),
                    M_PI / (3.0 * std::sqrt(2.0)), 0.005);
    }
    // A window inside one grain is solid; one that no grain reaches is empty.
    EXPECT_EQ(windowSolidFraction<2>(disks, radii2, members2, Vec2(0.0, 0.0), 0.5 * r), 1.0);
    EXPECT_EQ(windowSolidFraction<2>(disks, radii2, members2, Vec2(0.0, 1.0), r), 0.0);
}

TEST(DirectionRule, DensityFactorIsTheConeResistanceOfTheRelativeDensity) {
    // D_r from void ratios: φ_min 0.8 (e_max 0.25), φ_max 0.84 (e_min 0.190476...).
    EXPECT_NEAR(relativeDensity(0.8, 0.8, 0.84), 0.0, 1e-15);
    EXPECT_NEAR(relativeDensity(0.84, 0.8, 0.84), 1.0, 1e-14);
    const double e = (1.0 - 0.82) / 0.82, eMax = 0.25, eMin = 0.16 / 0.84;
    EXPECT_NEAR(relativeDensity(0.82, 0.8, 0.84), (eMax - e) / (eMax - eMin), 1e-14);
    EXPECT_LT(relativeDensity(0.6, 0.8, 0.84), -6.0);  // a loose fill: far below the loosest
    EXPECT_EQ(relativeDensity(0.0, 0.8, 0.84), -INFINITY);
    // exp(C2·D_r): 1 at the loosest packing, e^C2 at the densest and above, 0 when empty.
    EXPECT_DOUBLE_EQ(densityFactor(0.0, 2.41), 1.0);
    EXPECT_DOUBLE_EQ(densityFactor(1.0, 2.41), std::exp(2.41));
    EXPECT_DOUBLE_EQ(densityFactor(1.7, 2.41), std::exp(2.41));
    EXPECT_DOUBLE_EQ(densityFactor(0.5, 2.41), std::exp(1.205));
    EXPECT_EQ(densityFactor(-INFINITY, 2.41), 0.0);
    EXPECT_EQ(densityFactor(-INFINITY, 0.0), 1.0);  // C2 = 0: off
}

}  // namespace
}  // namespace rhizo
