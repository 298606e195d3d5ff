// physics.md §8 V9: angle of repose. A heap's angle grows with the friction μ and with the
// rolling friction μ_r (qualitative, monotone).
//
// Set-up (2D, disks of unit thickness): 300 grains, radii uniform in [0.8, 1] mm, ρ = 2500
// kg/m³, poured from a jittered lattice into a column 20 grains wide and 15 high on a rough
// floor (a row of frozen grains of radius 1 mm touching each other, and a wall beneath) between
// side walls (stacks of frozen grains of their own material), under gravity, at fixed μ = 0.3,
// μ_r = 0 and local damping 0.7, until it rests. That settled column is the start of every
// heap (a checkpoint). A heap: the side walls become inert (the column is released), the
// contacts take the heap's μ and μ_r, and the grains collapse into a heap on the rough floor
// with contact damping only (β_n = 0.3, no local damping), for 0.5 s.
// Linear rolling-resistance law with explicit springs k_n = 3e5 N/m, k_s = k_n/2.5.
//
// The angle: the heap's surface height h(x) = max(y + R) over the grains whose centre lies in
// each bin of width 2 mm; a least-squares line h = a − s·|x − x₀| (x₀ the column's axis) through
// the bins of both flanks whose height is between 20% and 80% of the heap's; θ = atan(s).
// Asserted, on the mean angle of two columns (two seeds): θ grows strictly with μ (0.05, 0.15,
// 0.4 at μ_r = 0; without rolling resistance disks' angle saturates above μ ≈ 0.3–0.5) and with
// μ_r (0, 0.1, 0.3 at μ = 0.5), each step by more than 1° (the profile's graininess), and every
// heap is a heap (0° < θ < 60°: the column collapsed). Measured: 10.6°, 13.6°, 16.0° over μ;
// 18.9°, 22.2°, 29.5° over μ_r.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "core/base/rng.hpp"
#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 1e-3;     // R_max [m]
constexpr double kMinRadius = 8e-4;  // R_min [m]
constexpr double kDensity = 2500;    // [kg/m³]
constexpr double kNormalK = 3e5;     // k_n [N/m per m]
constexpr int kColumnWidth = 20;     // grains across
constexpr int kColumnHeight = 15;    // grains up
constexpr int kFloorGrains = 120;    // frozen grains of the rough floor
constexpr double kTimeStep = 2e-5;   // [s]
constexpr int kSettleSteps = 10000;  // 0.2 s
constexpr int kHeapSteps = 25000;    // 0.5 s
constexpr MaterialId kGrain = 0;
constexpr MaterialId kSideWall = 1;

ContactParams grainContact(double mu, double muR) {
    ContactParams c = test::springContact(kNormalK, kNormalK / 2.5, mu);
    c.rollingFriction = muR;
    c.normalDampingRatio = 0.3;
    return c;
}

/// The column between its side walls on the rough floor, grains just apart on a jittered
/// lattice, at rest.
WorldSpec<2> columnSpec(std::uint64_t seed) {
    WorldSpec<2> spec;
    spec.settings.timeStep = kTimeStep;
    spec.settings.gravity = Vec2(0.0, -test::kGravity);
    spec.settings.contactModel = ContactModel::kRollingResistance;
    spec.settings.localDamping = 0.7;
    spec.materials.density = {kDensity, kDensity};
    const ContactParams settle = grainContact(0.3, 0.0);
    ContactParams smooth = grainContact(0.0, 0.0);
    spec.materials.contact = {settle, smooth, smooth, smooth};
    // The rough floor: frozen grains centred on y = 0, touching, symmetric about x = 0.
    for (int k = 0; k < kFloorGrains; ++k) {
        ParticleSpec<2> p;
        p.radius = kRadius;
        p.position = Vec2((k - 0.5 * (kFloorGrains - 1)) * 2.0 * kRadius, 0.0);
        p.motion = Motion::kFrozen;
        spec.particles.push_back(p);
    }
    const double spacing = 2.1 * kRadius;
    const double halfWidth = 0.5 * kColumnWidth * spacing;
    Rng rng(seed);
    for (int row = 0; row < kColumnHeight; ++row) {
        for (int col = 0; col < kColumnWidth; ++col) {
            ParticleSpec<2> p;
            p.radius = kMinRadius + (kRadius - kMinRadius) * rng.uniform();
            const double jitter = 0.02 * kRadius * (2.0 * rng.uniform() - 1.0);
            p.position = Vec2(-halfWidth + (col + 0.5) * spacing + jitter,
                              2.0 * kRadius + (row + 0.5) * spacing);
            spec.particles.push_back(p);
        }
    }
    // The side walls: stacks of frozen grains of their own material, touching the column's
    // outer grains' lattice cells.
    for (double side : {-1.0, 1.0}) {
        for (int k = 0; k < kColumnHeight + 3; ++k) {
            ParticleSpec<2> p;
            p.radius = kRadius;
            p.position = Vec2(side * (halfWidth + kRadius), (2 * k + 1) * kRadius);
            p.material = kSideWall;
            p.motion = Motion::kFrozen;
            spec.particles.push_back(p);
        }
    }
    WallSpec<2> floor;
    floor.point = Vec2(0.0, -kRadius);  // beneath the floor grains: catches what runs off
    floor.normal = Vec2(0.0, 1.0);
    floor.material = kGrain;
    spec.walls = {floor};
    return spec;
}

/// The settled column of grains drawn with `seed`, as a checkpoint.
std::vector<std::byte> settledColumn(std::uint64_t seed) {
    auto world = World<2>::create(columnSpec(seed));
    EXPECT_TRUE(world) << world.status().toString();
    if (!world) return {};
    const Status s = world->run(kSettleSteps);
    EXPECT_TRUE(s) << s.toString();
    return world->saveCheckpoint();
}

/// Angle of the heap [deg] (see the file comment).
double heapAngle(const World<2>& w) {
    const auto& ps = w.state().particles;
    constexpr double kBin = 2.0 * kRadius;  // [m]
    std::map<long, double> top;             // bin → surface height [m]
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.motion[p] == Motion::kFrozen) continue;
        const long bin = std::lround(std::floor(ps.position[p].x() / kBin));
        const double h = ps.position[p].y() + ps.radius[p];
        auto [it, fresh] = top.emplace(bin, h);
        if (!fresh) it->second = std::max(it->second, h);
    }
    double peak = 0.0;
    for (const auto& [bin, h] : top) peak = std::max(peak, h);
    const double floorTop = kRadius;  // top of the floor grains [m]
    const double height = peak - floorTop;
    // Least squares h = a − s·u over the flank bins, u = |x − x₀| at the bin centres.
    double n = 0.0, su = 0.0, sh = 0.0, suu = 0.0, suh = 0.0;
    for (const auto& [bin, h] : top) {
        const double rel = (h - floorTop) / height;
        if (rel < 0.2 || rel > 0.8) continue;
        const double u = std::fabs((bin + 0.5) * kBin);
        n += 1.0;
        su += u;
        sh += h;
        suu += u * u;
        suh += u * h;
    }
    EXPECT_GE(n, 4.0) << "too few flank bins for a slope";
    const double slope = -(n * suh - su * sh) / (n * suu - su * su);  // s [-]
    return std::atan(slope) * 180.0 / M_PI;
}

/// The heap of the settled column at μ, μ_r [deg].
double heapAngle(const std::vector<std::byte>& column, double mu, double muR) {
    auto world = World<2>::loadCheckpoint(column);
    EXPECT_TRUE(world) << world.status().toString();
    if (!world) return NAN;
    EXPECT_TRUE(world->setContactParams(kGrain, kGrain, grainContact(mu, muR)));
    EXPECT_TRUE(world->setContactParams(kGrain, kSideWall, inertContact()));
    EXPECT_TRUE(world->setLocalDamping(0.0));
    const Status s = world->run(kHeapSteps);
    EXPECT_TRUE(s) << s.toString();
    return heapAngle(*world);
}

void expectGrowing(const std::vector<double>& angles, const char* what) {
    for (std::size_t k = 0; k < angles.size(); ++k) {
        EXPECT_GT(angles[k], 0.0) << what << " #" << k;
        EXPECT_LT(angles[k], 60.0) << what << " #" << k;
        if (k > 0) {
            EXPECT_GT(angles[k], angles[k - 1] + 1.0) << what << " #" << k;
        }
    }
}

TEST(AngleOfRepose, HeapAngleGrowsWithFrictionAndWithRollingFriction2D) {
    // Two columns (radii and jitter drawn from two seeds); a heap's angle is the mean of the
    // two heaps' (one heap of 300 grains scatters by ~1-2°).
    std::vector<std::vector<std::byte>> columns;
    for (std::uint64_t seed : {11, 23}) {
        columns.push_back(settledColumn(seed));
        ASSERT_FALSE(columns.back().empty()) << "seed " << seed;
    }
    auto meanAngle = [&](double mu, double muR) {
        double sum = 0.0;
        for (const auto& column : columns) sum += heapAngle(column, mu, muR);
        return sum / static_cast<double>(columns.size());
    };
    std::vector<double> byMu, byMuR;
    for (double mu : {0.05, 0.15, 0.4}) byMu.push_back(meanAngle(mu, 0.0));
    for (double muR : {0.0, 0.1, 0.3}) byMuR.push_back(meanAngle(0.5, muR));
    RecordProperty("angles_by_mu", ::testing::PrintToString(byMu));
    RecordProperty("angles_by_mu_r", ::testing::PrintToString(byMuR));
    expectGrowing(byMu, "mu = 0.05, 0.15, 0.4");
    expectGrowing(byMuR, "mu_r = 0, 0.1, 0.3");
}

}  // namespace
}  // namespace rhizo
