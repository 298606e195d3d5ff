// Root growth (physics.md §6) in free space and against an obstacle: the direction rule's
// predictions segment by segment, a chain that creates no force by itself, branching geometry,
// determinism across thread counts, and refusal of bad specs.

#include "core/scenes/growth/root_growth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace rhizo {
namespace {

/// An empty 2D box 0.2 m × 0.3 m with walls, soil material 0 (no soil particles), no gravity.
WorldSpec<2> emptyBox() {
    WorldSpec<2> spec;
    spec.settings.timeStep = 1e-5;
    spec.materials.density = {1800.0};
    ContactParams soil;
    soil.effectiveModulus = 50e6;
    soil.stiffnessRatio = 2.0;
    soil.friction = 0.5;
    soil.rollingFriction = 0.1;
    soil.normalDampingRatio = 0.2;
    spec.materials.contact = {soil};
    spec.walls = boxWalls<2>(Vec2(0.0, 0.0), Vec2(0.2, 0.3), 0);
    return spec;
}

/// A quickly expanding root: few relaxation steps, large strain per step (free space only).
RootSpec<2> quickRoot(Vec2 seed, Vec2 direction, double length) {
    RootSpec<2> r;
    r.seed = seed;
    r.direction = direction;
    r.diameter = 0.01;
    r.segmentLength = 0.006;
    r.totalLength = length;
    r.expansion.relaxSteps = 5;
    r.expansion.increment = 0.25;
    r.expansion.maxStrainPerStep = 0.02;
    r.elongationRate = 0.5;  // [m/s]; nothing to push aside
    return r;
}

double maxBondForce(const World<2>& world) {
    double f = 0.0;
    for (const auto& h : world.state().bonds.history) {
        f = std::max(
            {f, std::fabs(h.normalForce), std::fabs(h.shearForce), std::fabs(h.bendMoment)});
    }
    return f;
}

TEST(RootGrowth, FreeSpaceWithoutGravitropismGrowsStraightAndForceFree) {
    auto world = World<2>::create(emptyBox(), 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    RootSpec<2> r = quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.12);
    r.rule.gravitropism = 0.0;
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    ASSERT_TRUE(grower->growAll(*world));
    const auto t = grower->trajectories(*world);
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(t[0].nodes.size(), 21u);  // 0.12 m / 6 mm + the seed node
    for (const Vec2& x : t[0].positions) EXPECT_DOUBLE_EQ(x.x(), 0.1);
    for (double radius : t[0].radii) EXPECT_DOUBLE_EQ(radius, 0.005);
    EXPECT_NEAR(t[0].tortuosity, 1.0, 1e-12);
    EXPECT_FALSE(t[0].stoppedBySoil);
    // Bonds installed force-free, neighbours not springs: forces at round-off of ~1 N scales.
    EXPECT_LT(maxBondForce(*world), 1e-9);
}

TEST(RootGrowth, GravitropismInFreeSpaceFollowsTheSineLawsClosedForm) {
    // Issue 15, test 4. Started 30° off vertical with the default σ_g, the angle φ to gravity
    // after a length x of free growth obeys tan(φ/2) = tan(15°)·exp(−σ_g·x) (the sine law,
    // dφ/dx = −σ_g sin φ); it is back within 10° after ln(tan 15°/tan 5°)/σ_g = 28 mm.
    auto world = World<2>::create(emptyBox(), 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    const double phi0 = 30.0 * M_PI / 180.0;
    RootSpec<2> r = quickRoot({0.1, 0.28}, {std::sin(phi0), -std::cos(phi0)}, 0.06);
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    ASSERT_TRUE(grower->growAll(*world));
    const auto t = grower->trajectories(*world);
    const auto& x = t[0].positions;
    ASSERT_EQ(x.size(), 11u);
    const double sigma = r.rule.gravitropism;
    double worst = 0.0;  // largest relative error of tan(φ/2)
    for (std::size_t k = 1; k < x.size(); ++k) {
        // The rule sets segment k's heading at its start as free growth over one segment gives
        // it: the closed form at x = k·s.
        const Vec2 d = (x[k] - x[k - 1]).normalized();
        const double phi = std::atan2(std::fabs(d.x()), -d.y());
        const double expected = std::tan(0.5 * phi0) * std::exp(-sigma * 0.006 * k);
        worst = std::max(worst, std::fabs(std::tan(0.5 * phi) / expected - 1.0));
        EXPECT_NEAR((x[k] - x[k - 1]).norm(), 0.006, 1e-12);
        EXPECT_GT(d.x(), 0.0) << "segment " << k;  // never past vertical
    }
    RecordProperty("worstRelativeError", std::to_string(worst));
    EXPECT_LT(worst, 0.05);
    const double recovery = std::log(std::tan(0.5 * phi0) / std::tan(5.0 * M_PI / 180.0)) / sigma;
    EXPECT_GT(recovery, 0.02);  // "a few centimetres"
    EXPECT_LT(recovery, 0.04);
    // The segment that ends beyond the recovery length heads within 10° of gravity.
    const std::size_t after = static_cast<std::size_t>(std::ceil(recovery / 0.006));
    const Vec2 d = (x[after] - x[after - 1]).normalized();
    EXPECT_LT(std::atan2(std::fabs(d.x()), -d.y()), 10.0 * M_PI / 180.0);
    EXPECT_LT(maxBondForce(*world), 1e-9);
}

TEST(RootGrowth, GravitropicTurnsAreCappedAtTheMaximumTurn) {
    auto world = World<2>::create(emptyBox(), 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    RootSpec<2> r = quickRoot({0.02, 0.25}, {1.0, 0.0}, 0.054);
    r.rule.gravitropism = 100.0;  // σ_g·s = 0.6 rad: the first turns hit the cap
    r.rule.maxTurn = 0.25;
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    ASSERT_TRUE(grower->growAll(*world));
    const auto t = grower->trajectories(*world);
    const auto& x = t[0].positions;
    ASSERT_EQ(x.size(), 10u);
    double phi = 0.5 * M_PI;  // angle to gravity; each segment's heading is decided at its start
    for (std::size_t k = 1; k < x.size(); ++k) {
        const double free = 2.0 * std::atan(std::tan(0.5 * phi) * std::exp(-100.0 * 0.006));
        phi -= std::min(0.25, phi - free);
        const Vec2 d = (x[k] - x[k - 1]).normalized();
        EXPECT_NEAR(std::atan2(std::fabs(d.x()), -d.y()), phi, 1e-12) << "segment " << k;
    }
    EXPECT_NEAR(std::atan2(std::fabs((x[1] - x[0]).x()), -(x[1] - x[0]).y()), 0.5 * M_PI - 0.25,
                1e-12);  // the first turn is capped
}

TEST(RootGrowth, LateralsAppearAtTheSpacingAndInsertionAngle) {
    auto world = World<2>::create(emptyBox(), 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    RootSpec<2> r = quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.12);
    r.rule.gravitropism = 0.0;
    r.branching.enabled = true;
    r.branching.basalZone = 0.02;
    r.branching.spacing = 0.024;  // 4 segments
    r.branching.apicalZone = 0.02;
    r.branching.insertionAngle = 1.4;  // [rad]; wide enough not to touch the parent's nodes
    r.branching.lateralLength = 0.012;
    r.branching.diameterRatio = 0.5;
    r.branching.lateralGravitropism = 0.0;
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    const Status grown = grower->growAll(*world);
    ASSERT_TRUE(grown) << grown.toString();
    const auto t = grower->trajectories(*world);
    // Branch points at 0.02 + k·0.024 ≤ 0.12 − 0.02: 0.020, 0.044, 0.068, 0.092 → 4 laterals.
    ASSERT_EQ(t.size(), 5u);
    int previousAttach = -1;
    for (std::size_t k = 1; k < t.size(); ++k) {
        EXPECT_EQ(t[k].parent, 0);
        EXPECT_EQ(t[k].order, 1);
        EXPECT_NEAR(2.0 * t[k].radii[0], 0.005, 1e-12);  // diameter ratio 0.5
        const Vec2 base = t[0].positions[t[k].attachNode];
        const Vec2 axis = (t[0].positions[t[k].attachNode + 1] - base).normalized();
        const Vec2 first = (t[k].positions[0] - base).normalized();
        EXPECT_NEAR(std::acos(axis.dot(first)), 1.4, 1e-9) << "lateral " << k;
        if (previousAttach >= 0) {
            EXPECT_EQ(t[k].attachNode - previousAttach, 4);  // 0.024 m / 6 mm
        }
        previousAttach = t[k].attachNode;
        // Alternating sides.
        const double side = axis.x() * first.y() - axis.y() * first.x();
        EXPECT_EQ(side > 0.0, k % 2 == 1) << "lateral " << k;
    }
}

TEST(RootGrowth, ObstacleBelowTheTipDeflectsTheRootWhichThenResumesDownward) {
    // Issue 15, test 2: a fixed 30 mm stone centred under a 10 mm root. The tip passes it on one
    // side (the tie of the two sides goes to the first candidate, counter-clockwise), the turns
    // change sign at most twice while it goes round — away, then back towards gravity along the
    // stone — and gravity brings it back within 10° of vertical once past.
    WorldSpec<2> spec = emptyBox();
    spec.settings.localDamping = 0.5;
    ParticleSpec<2> stone;
    stone.position = {0.1, 0.2};
    stone.radius = 0.015;
    stone.motion = Motion::kPrescribed;
    spec.particles = {stone};
    auto world = World<2>::create(spec, 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    RootSpec<2> r = quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.15);
    r.expansion.relaxSteps = 200;
    r.expansion.maxStrainPerStep = 2e-3;
    r.elongationRate = 0.05;  // [m/s]: the push along the stone stays quasi-static
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    const Status grown = grower->growAll(*world);
    ASSERT_TRUE(grown) << grown.toString();
    const auto t = grower->trajectories(*world);
    const auto& x = t[0].positions;
    EXPECT_FALSE(t[0].stoppedBySoil);
    double maxSide = 0.0, minClearance = 1.0;
    int leftOf = 0, rightOf = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        maxSide = std::max(maxSide, std::fabs(x[k].x() - 0.1));
        leftOf += x[k].x() < 0.1 - 1e-9;
        rightOf += x[k].x() > 0.1 + 1e-9;
        minClearance =
            std::min(minClearance, (x[k] - stone.position).norm() - stone.radius - t[0].radii[k]);
    }
    EXPECT_GT(maxSide, stone.radius);                                   // went round it,
    EXPECT_EQ(std::min(leftOf, rightOf), 0);                            // on one side,
    EXPECT_GT(minClearance, -0.2 * 0.005);                              // never pushed deep into it
    EXPECT_LT(x.back().y(), stone.position.y() - stone.radius - 0.03);  // and got well below it
    int signChanges = 0, lastSign = 0;
    // The rule's turns, decision by decision (the final polyline also shows how the chain
    // bends where the stone pushes it back).
    for (const TipSample& s : t[0].tipHistory) {
        if (s.stalled) continue;
        const int sign = s.turn > 1e-12 ? 1 : (s.turn < -1e-12 ? -1 : 0);
        if (sign == 0) continue;
        signChanges += lastSign != 0 && sign != lastSign;
        lastSign = sign;
    }
    RecordProperty("signChanges", std::to_string(signChanges));
    // Away from the stone, then back towards gravity: one change is what the rule gives (the
    // issue allows two); more would be an oscillation.
    EXPECT_EQ(signChanges, 1);
    // Once the root is half a diameter clear of the stone it grows free, and gravity brings it
    // back along the sine law's closed form: tan(φ/2) falls by exp(−σ_g·s) per segment (within
    // 5 %), which is within 10° of vertical ln(tan(φ_c/2)/tan 5°)/σ_g after it cleared at φ_c.
    auto clear = [&](std::size_t k) {
        return (x[k] - stone.position).norm() - stone.radius - t[0].radii[k] > 0.005;
    };
    auto offVertical = [&](std::size_t k) {  // segment k (from node k−1 to k) [rad]
        const Vec2 d = (x[k] - x[k - 1]).normalized();
        return std::atan2(std::fabs(d.x()), -d.y());
    };
    std::size_t cleared = x.size();  // the first segment after which every node is clear
    for (std::size_t k = x.size() - 1; k >= 1 && clear(k) && clear(k - 1); --k) cleared = k;
    ASSERT_LT(cleared + 3, x.size()) << "too few free segments after the stone";
    ASSERT_GT(x[cleared].y(), stone.position.y() - stone.radius - 0.03);  // cleared beside it
    const double decay = std::exp(-r.rule.gravitropism * r.segmentLength);
    double worst = 0.0;  // largest relative error of the per-segment decay of tan(φ/2)
    for (std::size_t k = cleared + 1; k < x.size(); ++k) {
        const double ratio = std::tan(0.5 * offVertical(k)) / std::tan(0.5 * offVertical(k - 1));
        worst = std::max(worst, std::fabs(ratio / decay - 1.0));
    }
    RecordProperty("clearedAtDegrees", std::to_string(offVertical(cleared) * 180.0 / M_PI));
    RecordProperty("worstDecayError", std::to_string(worst));
    EXPECT_LT(worst, 0.05);
    const double phiC = offVertical(cleared);
    const double recovery =
        std::log(std::tan(0.5 * phiC) / std::tan(5.0 * M_PI / 180.0)) / r.rule.gravitropism;
    const auto back = cleared + static_cast<std::size_t>(std::ceil(recovery / r.segmentLength));
    ASSERT_LT(back, x.size());
    EXPECT_LT(offVertical(back), 10.0 * M_PI / 180.0);
    EXPECT_LT(offVertical(x.size() - 1), 10.0 * M_PI / 180.0);
}

TEST(RootGrowth, ARingOfStonesTheTipCannotPassEndsTheRootThereInsteadOfWaitingForever) {
    // Issue 15, test 5 (the first half). Fifteen fixed 8 mm stones on a ring of 2 cm radius
    // around the seed, 0.4 mm apart (the 5 mm cap cannot pass): every heading the tip can take
    // ends on a stone. The cap stalls, re-chooses at once among the headings it has not stalled
    // on, and the root ends there — after at most `deflectLimit` re-choices — instead of
    // running to its step budget.
    WorldSpec<2> spec = emptyBox();
    spec.settings.localDamping = 0.5;
    const Vec2 centre(0.1, 0.25);
    for (int k = 0; k < 15; ++k) {
        const double angle = k * 2.0 * M_PI / 15.0;
        ParticleSpec<2> stone;
        stone.position = centre + 0.02 * Vec2(std::cos(angle), std::sin(angle));
        stone.radius = 0.004;
        stone.motion = Motion::kPrescribed;
        spec.particles.push_back(stone);
    }
    auto world = World<2>::create(spec, 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    RootSpec<2> r = quickRoot(centre, {0.0, -1.0}, 0.2);
    r.elongationRate = 0.05;  // [m/s]
    r.rule.deflectLimit = 6;
    g.roots = {r};
    g.maxSteps = 2'000'000;
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    const Status grown = grower->growAll(*world);
    ASSERT_TRUE(grown) << grown.toString();  // it ends, within the step budget
    const auto t = grower->trajectories(*world);
    EXPECT_TRUE(t[0].stoppedBySoil);
    EXPECT_LT(t[0].length, 0.1);  // of 0.2 m
    EXPECT_GT(t[0].length, 0.01);
    for (const Vec2& x : t[0].positions) {
        EXPECT_LT((x - centre).norm(), 0.016) << "node at " << x.transpose() << " m";
    }
    std::size_t stalls = 0;
    for (const TipSample& s : t[0].tipHistory) stalls += s.stalled;
    RecordProperty("stalls", std::to_string(stalls));
    EXPECT_GE(stalls, 1u);  // it ended on a stall,
    EXPECT_LE(stalls, 7u);  // one more at most than the re-choices it is allowed
}

TEST(RootGrowth, ATipInLooseSoilNeverStalls) {
    // Issue 15, test 5 (the second half): a root grows through 400 free grains that touch
    // nothing (the loosest soil there is: a grain resists only with its inertia) and reaches
    // its full length without one stall.
    WorldSpec<2> spec = emptyBox();
    for (int i = 0; i < 20; ++i) {
        for (int j = 0; j < 20; ++j) {
            ParticleSpec<2> p;
            p.position = {0.07 + 0.003 * i + 0.0015 * (j % 2), 0.25 - 0.003 * j};
            p.radius = 0.001;
            spec.particles.push_back(p);
        }
    }
    spec.settings.timeStep = 2e-6;
    auto world = World<2>::create(spec, 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    // At 0.5 m/s a grain's impact on the cap is ≈ v·√(m·k_n) ≈ 0.4 kN/m, a tenth of F_g.
    g.roots = {quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.06)};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    const Status grown = grower->growAll(*world);
    ASSERT_TRUE(grown) << grown.toString();
    const auto t = grower->trajectories(*world);
    EXPECT_FALSE(t[0].stoppedBySoil);
    EXPECT_NEAR(t[0].length, 0.06, 0.5 * 0.006);
    std::size_t stalls = 0;
    for (const TipSample& s : t[0].tipHistory) stalls += s.stalled;
    EXPECT_EQ(stalls, 0u);
    EXPECT_GE(t[0].tipHistory.size(), 9u);  // one decision per node
}

TEST(RootGrowth, AGrainCaughtBetweenANodeAndAWallStopsTheExpansionUncrushed) {
    // A 1 mm grain sits on the lid right above the base node, which expands from 2.5 mm to
    // 5 mm radius under default settings: at full size the node would reach 0.1 mm from the lid.
    // The mean pressure on the node stays far below p_g, but the grain's own contact reaches
    // p_g over its cross-section (F_n = p_g·2r) at an overlap of ~0.1 r: the expansion holds
    // there (before the local term the watchdog fired at an overlap of half the grain's radius).
    WorldSpec<2> spec = emptyBox();
    ParticleSpec<2> grain;
    grain.position = {0.1, 0.3 - 0.001};
    grain.radius = 0.001;
    spec.particles = {grain};
    spec.settings.timeStep = 2e-6;  // below the grain's wall contact limit (growth adapts it)
    auto world = World<2>::create(spec, 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    RootSpec<2> r;
    r.seed = {0.1, 0.3 - 0.005 - 1e-4};
    r.direction = {0.0, -1.0};
    r.diameter = 0.01;
    r.segmentLength = 0.006;
    r.totalLength = 0.012;
    r.elongationRate = 0.5;  // [m/s]: nothing below the node
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    const Status grown = grower->growAll(*world);  // the default watchdog
    ASSERT_TRUE(grown) << grown.toString();
    const auto t = grower->trajectories(*world);
    const auto& ps = world->state().particles;
    const std::int32_t k = world->indexOf(0);
    const double overlap =
        ps.radius[k] + t[0].radii[0] - (ps.position[k] - t[0].positions[0]).norm();
    EXPECT_LT(overlap, 0.2 * grain.radius);                // not crushed
    EXPECT_LT(t[0].radii[0], 0.005 - 0.5 * grain.radius);  // held short of its full size
    EXPECT_GT(t[0].radii[0], 0.0025);                      // after expanding into the gap
    EXPECT_NEAR(t[0].radii.back(), 0.005, 1e-3 * 0.005);   // the others grow to full size
}

TEST(RootGrowth, ASeedInsideAGrainPushesItAsideWithoutABlast) {
    // The seed point lies 0.5 mm below the centre of a free 1 mm grain (the root grows away from
    // it, downwards): the base node starts at 5 % of its radius, deep in the grain. Its contact
    // starts from that overlap (World inserts bodies force-free), so the grain is pushed only
    // as fast as the node grows (measured 0.005 m/s); with the spring loaded at insertion the
    // grain was fired off at 0.054 m/s, and in a settled specimen such a start tripped the
    // default watchdog (energy created without work).
    WorldSpec<2> spec = emptyBox();
    ParticleSpec<2> grain;
    grain.position = {0.1, 0.2};
    grain.radius = 0.001;
    spec.particles = {grain};
    spec.settings.timeStep = 2e-6;
    auto world = World<2>::create(spec, 1);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    RootSpec<2> r;
    r.seed = {0.1, 0.1995};
    r.direction = {0.0, -1.0};
    r.diameter = 0.01;
    r.segmentLength = 0.006;
    r.totalLength = 0.012;
    r.elongationRate = 0.5;
    g.roots = {r};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    const Status grown = grower->growAll(*world);  // the default watchdog
    ASSERT_TRUE(grown) << grown.toString();
    const auto& ps = world->state().particles;
    const std::int32_t k = world->indexOf(0);
    EXPECT_LT(ps.velocity[k].norm(), 0.02);
    EXPECT_GT(ps.velocity[k].norm(), 0.0);  // but pushed
}

TEST(RootGrowth, SameStateHashAtOneAndTwoThreads) {
    std::uint64_t hashes[2];
    for (int k = 0; k < 2; ++k) {
        WorldSpec<2> spec = emptyBox();
        Rng rng(3);
        for (int i = 0; i < 300; ++i) {  // a loose cloud of grains around the path
            ParticleSpec<2> p;
            p.position = {rng.uniform(0.06, 0.14), rng.uniform(0.12, 0.26)};
            p.radius = rng.uniform(0.75e-3, 1.25e-3);
            spec.particles.push_back(p);
        }
        spec.settings.gravity = {0.0, -9.81};
        spec.settings.timeStep = 2e-6;
        auto world = World<2>::create(spec, k + 1);
        ASSERT_TRUE(world) << world.status().toString();
        GrowthSpec<2> g;
        g.roots = {quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.05)};
        auto grower = GrowthRun<2>::start(*world, g);
        ASSERT_TRUE(grower) << grower.status().toString();
        const Status advanced = grower->advance(*world, 3000);
        ASSERT_TRUE(advanced) << advanced.toString();
        hashes[k] = world->stateHash();
    }
    EXPECT_EQ(hashes[0], hashes[1]);
}

TEST(RootGrowth, BadSpecsAreRefusedNamingTheField) {
    struct Case {
        const char* field;
        void (*mutate)(RootSpec<2>&);
    };
    const Case cases[] = {
        {"seed",
         [](RootSpec<2>& r) {
             r.seed = {0.5, 0.1};
         }},
        {"segmentLength", [](RootSpec<2>& r) { r.segmentLength = 0.0; }},
        {"diameter", [](RootSpec<2>& r) { r.diameter = -0.01; }},
        {"diameter", [](RootSpec<2>& r) { r.diameter = 0.5; }},
        {"taper", [](RootSpec<2>& r) { r.taper = 0.2; }},  // 0.01 − 0.2·0.12 < 0
        {"insertionAngle",
         [](RootSpec<2>& r) {
             r.branching.enabled = true;
             r.branching.insertionAngle = 3.5;
         }},
        {"maxStrainPerStep", [](RootSpec<2>& r) { r.expansion.maxStrainPerStep = 0.0; }},
        {"elongationRate", [](RootSpec<2>& r) { r.elongationRate = 0.0; }},
        {"rule.candidates", [](RootSpec<2>& r) { r.rule.candidates = 0; }},
        {"rule.candidates", [](RootSpec<2>& r) { r.rule.candidates = 33; }},
        {"rule.growingZoneStiffness", [](RootSpec<2>& r) { r.rule.growingZoneStiffness = 0.0; }},
        {"rule.deflectLimit", [](RootSpec<2>& r) { r.rule.deflectLimit = 0; }},
        {"rule.densityExponent", [](RootSpec<2>& r) { r.rule.densityExponent = -1.0; }},
        {"rule.loosestSolidFraction",  // one limit without the other
         [](RootSpec<2>& r) { r.rule.loosestSolidFraction = 0.7; }},
        {"rule.loosestSolidFraction",  // the loosest packing denser than the densest
         [](RootSpec<2>& r) {
             r.rule.loosestSolidFraction = 0.85;
             r.rule.densestSolidFraction = 0.8;
         }},
        {"elongationRate", [](RootSpec<2>& r) { r.elongationRate = -0.1; }},
    };
    for (const Case& c : cases) {
        auto world = World<2>::create(emptyBox(), 1);
        ASSERT_TRUE(world);
        GrowthSpec<2> g;
        RootSpec<2> r = quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.12);
        c.mutate(r);
        g.roots = {r};
        auto grower = GrowthRun<2>::start(*world, g);
        ASSERT_FALSE(grower) << c.field;
        EXPECT_EQ(grower.status().code(), StatusCode::kInvalidArgument);
        EXPECT_NE(grower.status().message().find(c.field), std::string::npos)
            << grower.status().message();
    }
}

}  // namespace
}  // namespace rhizo

namespace rhizo {
namespace {

TEST(RootGrowth, ResumesFromAMidGrowthCheckpointBitForBit) {
    WorldSpec<2> spec = emptyBox();
    Rng rng(5);
    for (int i = 0; i < 200; ++i) {
        ParticleSpec<2> p;
        p.position = {rng.uniform(0.07, 0.13), rng.uniform(0.16, 0.26)};
        p.radius = rng.uniform(0.75e-3, 1.25e-3);
        spec.particles.push_back(p);
    }
    spec.settings.gravity = {0.0, -9.81};
    spec.settings.timeStep = 2e-6;
    auto world = World<2>::create(spec, 2);
    ASSERT_TRUE(world) << world.status().toString();
    GrowthSpec<2> g;
    g.roots = {quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.05)};
    auto grower = GrowthRun<2>::start(*world, g);
    ASSERT_TRUE(grower) << grower.status().toString();
    ASSERT_TRUE(grower->advance(*world, 1500));
    const auto worldBytes = world->saveCheckpoint();
    const auto growerBytes = grower->save();
    ASSERT_TRUE(grower->advance(*world, 1500));
    const std::uint64_t uninterrupted = world->stateHash();

    auto resumedWorld = World<2>::loadCheckpoint(worldBytes, 1);
    ASSERT_TRUE(resumedWorld) << resumedWorld.status().toString();
    auto resumedGrower = GrowthRun<2>::load(growerBytes);
    ASSERT_TRUE(resumedGrower) << resumedGrower.status().toString();
    ASSERT_TRUE(resumedGrower->advance(*resumedWorld, 1500));
    EXPECT_EQ(resumedWorld->stateHash(), uninterrupted);
    // The grower's state too, byte for byte: the specs and tip samples are written field by
    // field, so no uninitialised padding makes two equal states write different buffers.
    EXPECT_EQ(resumedGrower->save(), grower->save());

    auto corrupt = growerBytes;
    corrupt[corrupt.size() / 2] ^= std::byte{1};
    auto refused = GrowthRun<2>::load(corrupt);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.status().code(), StatusCode::kDataLoss);

    // A version-7 buffer (a direction rule without the density factor; the envelope's version
    // is bytes 8–11) is refused, naming both versions.
    auto old = growerBytes;
    const std::uint32_t seven = 7;
    std::memcpy(old.data() + 8, &seven, sizeof seven);
    auto oldRefused = GrowthRun<2>::load(old);
    ASSERT_FALSE(oldRefused);
    EXPECT_EQ(oldRefused.status().code(), StatusCode::kDataLoss);
    EXPECT_EQ(oldRefused.status().message(),
              "growth checkpoint format version 7 is not supported (this build reads version 8)");
}

}  // namespace
}  // namespace rhizo

namespace rhizo {
namespace {

TEST(RootGrowth, SurchargeIsRefusedWhenNegativeOrWithoutATopWall) {
    GrowthSpec<2> g;
    g.roots = {quickRoot({0.1, 0.28}, {0.0, -1.0}, 0.05)};
    {
        auto world = World<2>::create(emptyBox(), 1);
        ASSERT_TRUE(world);
        g.surcharge = -1.0;
        auto grower = GrowthRun<2>::start(*world, g);
        ASSERT_FALSE(grower);
        EXPECT_EQ(grower.status().code(), StatusCode::kInvalidArgument);
        EXPECT_NE(grower.status().message().find("surcharge"), std::string::npos);
    }
    {
        WorldSpec<2> open = emptyBox();
        open.walls.pop_back();  // boxWalls: the last wall is the top (normal −y)
        auto world = World<2>::create(open, 1);
        ASSERT_TRUE(world);
        g.surcharge = 1e3;
        auto grower = GrowthRun<2>::start(*world, g);
        ASSERT_FALSE(grower);
        EXPECT_NE(grower.status().message().find("top wall"), std::string::npos)
            << grower.status().message();
    }
    {
        auto world = World<2>::create(emptyBox(), 1);
        ASSERT_TRUE(world);
        g.surcharge = 1e3;
        auto grower = GrowthRun<2>::start(*world, g);
        ASSERT_TRUE(grower) << grower.status().toString();
        const auto& top = world->state().walls.spec.back();
        EXPECT_TRUE(top.servo.enabled);
        EXPECT_DOUBLE_EQ(top.servo.target(), 1e3 * 0.2);  // σ·width [N/m]
    }
}

}  // namespace
}  // namespace rhizo
