// Issue 15, test 3: the reference study's "increasing the effective modulus leads to straighter
// trajectories". Short roots grow down through tiny 2D specimens of eight seeds at four bond
// moduli across 10–300 MPa; the mean tortuosity falls as the modulus rises, and the extremes
// are more than three standard errors apart.
//
// Eight seeds, not the minimum of five: the soft roots' excess tortuosity is skewed (at
// 10 MPa the seeds give 0.009–0.092, at 300 MPa 0.0001–0.002), and with five the extremes' gap
// (0.038) lay just inside three standard errors of their difference (0.044) while every mean
// fell in order, (τ − 1) by 3–5x per modulus step. With eight: 1.0326 ± 0.0097 at 10 MPa,
// 1.0007 ± 0.0003 at 300 MPa.
//
// The specimens (25 mm × 25 mm, diameters 1.5–2.5 mm, porosity 0.22, ≈ 130 disks, E* = 10 MPa
// so that the critical step is long; servo walls at 5 kPa) are prepared once per binary. The roots
// (3 mm, 15 mm long, segments of 0.6 d) grow at 0.1 m/s with a quick expansion: the test is about
// the direction rule, which decides each heading from the soil ahead of the cap.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {
namespace {

constexpr int kSeeds = 8;
constexpr std::array<double, 4> kModuli = {10e6, 30e6, 100e6, 300e6};  // [Pa]

const std::vector<std::byte>& specimen(int seed) {
    static std::array<std::vector<std::byte>, kSeeds> bytes;
    std::vector<std::byte>& b = bytes[static_cast<std::size_t>(seed)];
    if (b.empty()) {
        SpecimenSpec<2> spec = smallSpecimenSpec();
        spec.box = {0.025, 0.025};
        spec.seed = 100 + static_cast<std::uint64_t>(seed);
        spec.soil.effectiveModulus = 10e6;
        spec.wall.effectiveModulus = 10e6;
        spec.confiningStress = 5e3;
        spec.porosity = 0.22;  // a box of 12 grains jams at ≈ 0.21 (its walls loosen it)
        auto result = prepareSpecimen(spec);
        EXPECT_TRUE(result) << result.status().toString();
        if (result) b = result->world.saveCheckpoint();
    }
    return b;
}

/// Tortuosity of a 3 mm root of bond modulus `modulus` [Pa] grown in specimen `seed`.
Result<double> tortuosity(int seed, double modulus) {
    auto world = World<2>::loadCheckpoint(specimen(seed), 1);
    if (!world) return world.status();
    const AxisBox<2> box = wallBox(world->state());
    const double d = 0.003;
    RootSpec<2> r;
    r.seed = Vec2(0.5 * (box.lo.x() + box.hi.x()), box.hi.y() - 0.6 * d);
    r.direction = {0.0, -1.0};
    r.diameter = d;
    r.segmentLength = 0.6 * d;
    r.totalLength = 0.015;
    r.elongationRate = 0.1;  // [m/s]
    r.material.bond.modulus = modulus;
    r.expansion.maxStrainPerStep = 1e-4;
    r.expansion.relaxSteps = 50;
    GrowthSpec<2> g;
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    if (!grower) return grower.status();
    if (Status s = grower->growAll(*world); !s) return s;
    return grower->trajectories(*world)[0].tortuosity;
}

TEST(RootStiffness, TortuosityFallsAsTheRootsModulusRises) {
    std::array<double, kModuli.size()> mean{}, standardError{};
    for (std::size_t m = 0; m < kModuli.size(); ++m) {
        std::vector<double> tau;
        for (int seed = 0; seed < kSeeds; ++seed) {
            auto t = tortuosity(seed, kModuli[m]);
            ASSERT_TRUE(t) << "seed " << seed << ", modulus " << kModuli[m] << ": "
                           << t.status().toString();
            tau.push_back(*t);
        }
        double sum = 0.0;
        for (double v : tau) sum += v;
        mean[m] = sum / kSeeds;
        double var = 0.0;
        for (double v : tau) var += (v - mean[m]) * (v - mean[m]);
        standardError[m] = std::sqrt(var / (kSeeds - 1) / kSeeds);
        RecordProperty("tortuosity" + std::to_string(static_cast<int>(kModuli[m] / 1e6)) + "MPa",
                       std::to_string(mean[m]) + " +- " + std::to_string(standardError[m]));
    }
    for (std::size_t m = 1; m < kModuli.size(); ++m) {
        EXPECT_LT(mean[m], mean[m - 1]) << kModuli[m] << " Pa against " << kModuli[m - 1];
    }
    const double gap = mean.front() - mean.back();
    const double se = std::hypot(standardError.front(), standardError.back());
    EXPECT_GT(gap, 3.0 * se) << "10 MPa: " << mean.front() << ", 300 MPa: " << mean.back();
}

}  // namespace
}  // namespace rhizo
