// Pullout (core/scenes/pullout, physics.md §7) beyond the tiny scene of pullout_test.cpp: a
// larger 2D scene (a few thousand disks) run at 1 and 2 threads, and a small 3D scene (a
// bonded chain of spheres in a box of spheres). Roots are straight bonded chains built directly
// (tests/core/rooted_soil.hpp), not grown.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "tests/core/rooted_soil.hpp"
#include "tests/core/scenes/pullout/same_pull.hpp"

namespace rhizo {
namespace {

/// The lid: the specimen's high wall of the vertical axis (boxWalls order: lo, hi per axis).
template <int D>
double lidHeight(const World<D>& w) {
    return w.state().walls.spec[2 * D - 1].point[D - 1];
}

/// Holds the nodes and grows their radius to `radius` in `increments` equal steps of
/// `relaxSteps` damped steps each, so that the soil is pushed aside and grips the chain (as a
/// grown root's radial expansion does) instead of leaving the gap of the grains embedChain
/// removed.
template <int D>
Status expandInPlace(World<D>& world, const std::vector<ParticleId>& nodes, double radius,
                     int increments, std::int64_t relaxSteps) {
    const double r0 = world.state().particles.radius[world.indexOf(nodes.front())];
    for (ParticleId id : nodes) {
        RHIZO_RETURN_IF_ERROR(
            world.setMotion(id, Motion::kPrescribed, Vec<D>::Zero(), zeroSpin<D>()));
    }
    RHIZO_RETURN_IF_ERROR(world.setLocalDamping(0.5));
    for (int k = 1; k <= increments; ++k) {
        for (ParticleId id : nodes) {
            RHIZO_RETURN_IF_ERROR(world.setRadius(id, r0 + (radius - r0) * k / increments));
        }
        RHIZO_RETURN_IF_ERROR(world.run(relaxSteps));
    }
    return Status::ok();
}

TEST(PulloutLarger, SameStateHashAndForceSeriesAtOneAndTwoThreads) {
    // ≈ 2,000 disks of 1.5–2.5 mm (0.1 m × 0.07 m, porosity 0.20, E* = 10 MPa, 10 kPa servo
    // walls), a 12-node chain of 5 mm embedded, settled and pulled out by 2 mm — the whole
    // rooted scene built and pulled once per thread count from the same specimen: the results
    // do not depend on the thread count (DESIGN principle 4), bit for bit.
    SpecimenSpec<2> spec = test::tinySoilSpec(10e3);
    spec.box = Vec2(0.1, 0.07);
    spec.threads = 2;
    auto soil = prepareSpecimen(spec);
    ASSERT_TRUE(soil) << soil.status().toString();
    EXPECT_GT(soil->particles, 1500);
    const std::vector<std::byte> bytes = soil->world.saveCheckpoint();
    test::ChainSpec chain;
    chain.nodes = 12;
    chain.x = 0.05;
    chain.topY = lidHeight(soil->world) - 0.0002;
    PulloutSpec<2> pull;
    pull.velocity = 0.05;
    pull.maxDisplacement = 0.002;
    pull.sampleInterval = 1e-4;
    pull.stopForceFraction = 0.0;  // the whole 2 mm
    std::vector<PulloutResult<2>> results;
    std::vector<std::uint64_t> hashes;
    for (int threads = 1; threads <= 2; ++threads) {
        auto specimen = World<2>::loadCheckpoint(bytes, threads);
        ASSERT_TRUE(specimen) << specimen.status().toString();
        std::vector<ParticleId> nodes;
        auto world = test::embedChain(*specimen, chain, nodes, threads);
        ASSERT_TRUE(world) << world.status().toString();
        ASSERT_TRUE(test::settleAroundChain(*world, nodes, 5000));
        const auto r = runPullout(*world, {chainTrajectory(*world, nodes)}, pull);
        ASSERT_TRUE(r) << r.status().toString();
        results.push_back(*r);
        hashes.push_back(world->stateHash());
    }
    EXPECT_EQ(hashes[0], hashes[1]);
    EXPECT_TRUE(test::samePull(results[0], results[1]));
    EXPECT_GE(results[0].series.size(), 20u);
    EXPECT_GT(results[0].peakForce, 0.0);  // the soil resists the pull
    EXPECT_EQ(results[0].brokenBonds, 0);  // σ̄_c·Ā = 50 kN/m ≫ any soil force here
    EXPECT_LT(results[0].peakForce, results[0].estimates.breakCapacity);
}

TEST(Pullout3D, ShortStrongRootOfSpheresSlidesOutWithASensiblePeak) {
    // A 16 × 16 × 20 mm box of ≈ 600 spheres of 1.5–2.5 mm (porosity 0.45, E* = 10 MPa,
    // 10 kPa servo walls) and a chain of 4 spheres of 4 mm at 2.4 mm spacing (embedded ≈ 9 mm)
    // bonded with σ̄_c = 10 MPa, pulled vertically at its top node until it is out.
    // Closed forms (physics.md §7, 3D): break capacity σ̄_c·π r² = 10 MPa × π (2 mm)² = 125.7 N,
    // slip capacity π d L τ_i with τ_i = μ p ≈ 0.4 × 10 kPa: ≈ 0.5 N, so L ≪ L_c and the root
    // must slide out intact. The chain is embedded at half its diameter and expanded in place
    // (expandInPlace), so that the soil grips it.
    SpecimenSpec<3> spec = smallSpecimenSpec3();
    spec.box = Vec3(0.016, 0.016, 0.02);
    spec.porosity = 0.45;
    spec.confiningStress = 10e3;
    spec.soil.effectiveModulus = 10e6;
    spec.wall.effectiveModulus = 10e6;
    spec.seed = 5;
    spec.threads = 2;
    auto soil = prepareSpecimen(spec);
    ASSERT_TRUE(soil) << soil.status().toString();
    const double d = 0.004;
    test::ChainSpec chain;
    chain.nodes = 4;
    chain.spacing = 0.0024;
    chain.x = 0.008;
    chain.x1 = 0.008;
    chain.topY = lidHeight(soil->world) - 0.0002;
    chain.diameter = 0.5 * d;  // embedded thin, then expanded in place to d
    std::vector<ParticleId> nodes;
    auto world = test::embedChain(soil->world, chain, nodes, 2);
    ASSERT_TRUE(world) << world.status().toString();
    ASSERT_TRUE(expandInPlace(*world, nodes, 0.5 * d, 20, 200));
    ASSERT_TRUE(test::settleAroundChain(*world, nodes, 5000));
    PulloutSpec<3> pull;
    pull.directionMode = PullDirection::kVertical;
    pull.velocity = 0.1;
    pull.maxDisplacement = 0.015;
    pull.sampleInterval = 1e-4;
    pull.stopForceFraction = 0.0;  // run until the root is out
    pull.quasiStaticLimit = 0.1;
    const auto r = runPullout(*world, {chainTrajectory(*world, nodes)}, pull);
    ASSERT_TRUE(r) << r.status().toString();
    const double breakCapacity = 10e6 * M_PI * 0.25 * d * d;
    EXPECT_NEAR(r->estimates.breakCapacity, breakCapacity, 1e-9 * breakCapacity);
    EXPECT_EQ(r->estimates.predicted, FailureMode::kSlidingOut);
    EXPECT_EQ(r->stop, PulloutStop::kRootOut);
    EXPECT_TRUE(r->rootOut);
    EXPECT_EQ(r->mode, FailureMode::kSlidingOut);
    EXPECT_EQ(r->brokenBonds, 0);
    EXPECT_EQ(r->direction, Vec3(0.0, 0.0, 1.0));
    EXPECT_NEAR(r->diameter, d, 1e-12 * d);
    // Strength over the circular section (3D).
    EXPECT_NEAR(r->strength, r->peakForce / (0.25 * M_PI * d * d), 1e-12 * r->strength);
    EXPECT_EQ(r->strengthWidth, r->strength);  // the two readings coincide in 3D
    EXPECT_EQ(r->strengthSection, r->strength);
    // A sensible peak: far below the break capacity, and within an order of magnitude of the
    // slip capacity (which takes the soil's mean stress at the start; the expansion raised the
    // radial stress on the root above it, as a grown root's does).
    const double slip = r->estimates.slipCapacity;
    ASSERT_GT(slip, 0.0);
    EXPECT_GT(r->peakForce, slip / 10.0) << "slip capacity " << slip << " N";
    EXPECT_LT(r->peakForce, 10.0 * slip) << "slip capacity " << slip << " N";
    EXPECT_LT(r->peakForce, 0.05 * breakCapacity);
    // Against the closed form from the normal stress measured on the root, π d L μ σ_n,root,
    // within ±50 % (the box-mean one above is an order-of-magnitude check only).
    const double rootSlip = r->estimates.rootSlipCapacity;
    EXPECT_GT(r->peakForce, 0.5 * rootSlip) << "π d L τ_i,root " << rootSlip << " N";
    EXPECT_LT(r->peakForce, 1.5 * rootSlip) << "π d L τ_i,root " << rootSlip << " N";
    std::printf("3D pull: peak %.4g N, from σ_n on the root %.4g N (%.4g Pa), from p %.4g N\n",
                r->peakForce, rootSlip, r->estimates.rootNormalStress, slip);
    // Sliding: the resistance falls with the embedded length left — the mean force over the
    // last third of the embedded length pulled is under half that over the first third — and
    // nothing holds the root once it is out.
    const double L = r->estimates.embeddedLength;
    double first = 0.0, last = 0.0;
    int nFirst = 0, nLast = 0;
    for (const PulloutSample& x : r->series) {
        if (x.slip < L / 3.0) {
            first += x.force;
            ++nFirst;
        } else if (x.slip > 2.0 * L / 3.0 && x.slip < L) {
            last += x.force;
            ++nLast;
        }
    }
    ASSERT_GT(nFirst, 3);
    ASSERT_GT(nLast, 3);
    EXPECT_LT(last / nLast, 0.5 * first / nFirst);
    EXPECT_LT(r->residualForce, 0.3 * r->peakForce);
    EXPECT_GT(r->energy, 0.0);
}

}  // namespace
}  // namespace rhizo
