// Pullout (core/scenes/pullout, physics.md §7) on a tiny 2D soil (≈ 400 disks of 1.5–2.5 mm,
// E* = 10 MPa, 10 kPa servo lid) with a straight bonded chain of 5 mm nodes built directly
// (tests/core/rooted_soil.hpp), not grown: growth is tested elsewhere, and a built chain makes
// the geometry exact and the scene fast. The clamp holds the top node, at the soil surface.
#include "core/scenes/pullout/pullout.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/observe/body_forces.hpp"
#include "core/scenes/pullout/pullout_analysis.hpp"
#include "tests/core/rooted_soil.hpp"
#include "tests/core/scenes/pullout/same_pull.hpp"

namespace rhizo {
namespace {

using test::ChainSpec;

struct Scene {
    World<2> world;
    std::vector<ParticleId> nodes;
    std::vector<RootTrajectory<2>> roots() const { return {chainTrajectory(world, nodes)}; }
};

/// The chain of the tests: 8 nodes of 5 mm at 3 mm spacing (0.6 d); the top node's centre
/// 0.2 mm below the lid, so that it sticks out of the soil and no grain rests on it.
ChainSpec testChain(int nodes = 8) {
    ChainSpec c;
    c.topY = -0.0002;  // relative to the lid, see rootedScene
    c.nodes = nodes;
    return c;
}

/// Soil from the shared checkpoint with `chain` embedded (topY ≤ 0: relative to the lid) and
/// settled.
Scene rootedScene(ChainSpec chain, int threads = 1) {
    auto soil = World<2>::loadCheckpoint(test::tinySoilCheckpoint(), threads);
    EXPECT_TRUE(soil) << soil.status().toString();
    if (chain.topY <= 0.0) chain.topY += soil->state().walls.spec[3].point.y();
    std::vector<ParticleId> nodes;
    auto world = test::embedChain(*soil, chain, nodes, threads);
    EXPECT_TRUE(world) << world.status().toString();
    const Status settled = test::settleAroundChain(*world, nodes, 10000);
    EXPECT_TRUE(settled) << settled.toString();
    return {std::move(*world), nodes};
}

PulloutSpec<2> pullSpec(double velocity, double maxDisplacement) {
    PulloutSpec<2> spec;
    spec.velocity = velocity;  // [m/s]
    spec.maxDisplacement = maxDisplacement;
    spec.sampleInterval = 1e-4;
    return spec;
}

TEST(Pullout, ClampForceBalancesTheSoilForcesOnTheRootInASlowPull) {
    // Free body of the whole root: P = −(Σ soil and wall forces on every node + Σ weight of the
    // free nodes)·ê + Σ m·a·ê. In a slow pull the inertia term averages out: compare means over
    // windows of 250 steps (one sample per step) and allow 3 % of the peak.
    Scene s = rootedScene(testChain());
    const BodySet rootSet = BodySet::of(s.nodes);
    double weight = 0.0;  // Σ_free m·g·ê with ê = +y
    const auto& ps = s.world.state().particles;
    for (std::size_t k = 1; k < s.nodes.size(); ++k) {
        weight += ps.mass[s.world.indexOf(s.nodes[k])] * s.world.state().settings.gravity.y();
    }
    PulloutSpec<2> spec = pullSpec(0.02, 0.002);
    spec.sampleInterval = 0.999 * spec.velocity * s.world.state().timeStep;  // every step
    spec.quasiStaticLimit = 0.01;
    double clampSum = 0.0, soilSum = 0.0, worst = 0.0;
    int n = 0;
    std::vector<double> windows;
    const World<2>& world = s.world;
    auto hook = [&](const PulloutSample& sample, double) {
        clampSum += sample.force;
        soilSum += -forceOnSet(world.state(), rootSet).y() - weight;
        if (++n == 250) {
            worst = std::max(worst, std::fabs(clampSum - soilSum) / n);
            windows.push_back(clampSum / n);
            clampSum = soilSum = 0.0;
            n = 0;
        }
    };
    const auto r = runPullout(s.world, s.roots(), spec, hook);
    ASSERT_TRUE(r) << r.status().toString();
    ASSERT_GT(windows.size(), 20u);
    EXPECT_GT(r->peakForce, 20.0);  // [N/m]: the soil resists
    EXPECT_LT(worst, 0.03 * r->peakForce) << "peak " << r->peakForce;
    EXPECT_EQ(r->mode, FailureMode::kSlidingOut);
    EXPECT_TRUE(r->warning.empty()) << r->warning;
    // The curve's numbers from the series (one sample per step): the peak is its maximum, the
    // energy its integral Σ F·Δu (the pull sums every step's F·Δu: the same within the rounding
    // of the sample boundaries, 1e-3), the initial stiffness the least-squares slope of the
    // line through the origin and the samples up to the first at half the peak.
    double peak = 0.0, energy = 0.0, previous = 0.0;
    for (const PulloutSample& p : r->series) {
        peak = std::max(peak, p.force);
        energy += p.force * (p.displacement - previous);
        previous = p.displacement;
    }
    double m = 1.0, su = 0.0, sf = 0.0, suu = 0.0, suf = 0.0;  // the origin is the first point
    for (const PulloutSample& p : r->series) {
        m += 1.0;
        su += p.displacement;
        sf += p.force;
        suu += p.displacement * p.displacement;
        suf += p.displacement * p.force;
        if (p.force >= 0.5 * r->peakForce) break;
    }
    const double slope = (m * suf - su * sf) / (m * suu - su * su);
    EXPECT_EQ(r->peakForce, peak);
    EXPECT_NEAR(r->energy, energy, 1e-3 * energy);
    EXPECT_NEAR(r->initialStiffness, slope, 1e-9 * slope);
    EXPECT_GT(slope, 0.0);
    // The sliding peak against the closed form 2Lτ_i, τ_i = μσ_n, with σ_n the normal stress
    // measured on the root (physics.md §7). Measured at the start it gives 164 N/m against a
    // peak of 282: the dense soil dilates as the root slides, raising σ_n on the root 1.5× by
    // the peak (9.8 → 15.0 kPa). With σ_n at the peak the closed form is within ±50 % (the rest:
    // the soil's rolling resistance and grains locked between the nodes, not modelled by μσ_n).
    const PulloutEstimates& e = r->estimates;
    ASSERT_GT(e.rootNormalStress, 0.0);
    EXPECT_NEAR(e.rootSlipCapacity, 2.0 * e.embeddedLength * e.friction * e.rootNormalStress,
                1e-12 * e.rootSlipCapacity);
    EXPECT_GT(r->rootNormalStressAtPeak, e.rootNormalStress);  // dilation loads the root
    const double atPeak = 2.0 * e.embeddedLength * e.friction * r->rootNormalStressAtPeak;
    EXPECT_GT(r->peakForce, 0.5 * atPeak) << "2Lμσ_n at the peak " << atPeak;
    EXPECT_LT(r->peakForce, 1.5 * atPeak) << "2Lμσ_n at the peak " << atPeak;
    EXPECT_GT(r->peakForce, e.rootSlipCapacity);  // the start's σ_n: a lower bound
    // The shaft's share weights each contact by the sine of its normal's angle to the axis, so
    // it lies in (0, σ_n]; the peak's value is the peak sample's, and each sample's is the
    // state's at that sample (the last: the end state).
    EXPECT_GT(e.rootShaftNormalStress, 0.0);
    EXPECT_LE(e.rootShaftNormalStress, e.rootNormalStress);
    const auto atPeakSample = std::find_if(r->series.begin(), r->series.end(), [&](const auto& p) {
        return p.displacement == r->displacementAtPeak;
    });
    ASSERT_NE(atPeakSample, r->series.end());
    EXPECT_EQ(atPeakSample->shaftStress, r->rootShaftNormalStressAtPeak);
    EXPECT_LE(r->rootShaftNormalStressAtPeak, r->rootNormalStressAtPeak);
    const double endShaft =
        lateralNormalForceOnChain<2>(world.state(), s.nodes) / (2.0 * e.embeddedLength);
    EXPECT_EQ(r->series.back().shaftStress, endShaft);
    // The inertial number at the root: p replaced by the shaft's stress at the peak, I ∝ 1/√σ.
    EXPECT_NEAR(r->inertialNumberAtPeak,
                r->inertialNumber * std::sqrt(e.normalStress / r->rootShaftNormalStressAtPeak),
                1e-12 * r->inertialNumber);
    EXPECT_LE(r->inertialNumberAtPeak, spec.quasiStaticLimit);
    std::printf(
        "slow pull: peak %.4g N/m; 2Lμσ_n %.4g N/m from σ_n on the root at the start "
        "(%.4g Pa), %.4g N/m at the peak (%.4g Pa); box p %.4g Pa, L %.4g m, μ %.3g\n",
        r->peakForce, e.rootSlipCapacity, e.rootNormalStress, atPeak, r->rootNormalStressAtPeak,
        e.normalStress, e.embeddedLength, e.friction);
    std::printf("slow pull: shaft stress %.4g Pa at the start, %.4g Pa at the peak\n",
                e.rootShaftNormalStress, r->rootShaftNormalStressAtPeak);
    std::printf("slow pull: energy %.6g J/m, series integral %.6g; stiffness %.6g, slope %.6g\n",
                r->energy, energy, r->initialStiffness, slope);
}

TEST(Pullout, QuasiStaticVerdictNamesTheInertialNumberOverTheLimit) {
    using V = QuasiStaticVerdict;
    EXPECT_EQ(quasiStaticVerdict(5e-4, 9e-4, 1800.0, 1e-3), V::kQuasiStatic);
    EXPECT_EQ(quasiStaticVerdict(5e-4, 2e-3, 1800.0, 1e-3), V::kNotAtTheRoot);
    EXPECT_EQ(quasiStaticVerdict(2e-3, 4e-3, 1800.0, 1e-3), V::kNotInTheBox);  // the box's first
    // No stress on the shaft at the peak (+inf number): the peak is not the shaft's; not checked.
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(quasiStaticVerdict(5e-4, inf, 0.0, 1e-3), V::kQuasiStatic);
    EXPECT_EQ(quasiStaticVerdict(inf, inf, 0.0, 1e-3), V::kNotInTheBox);  // no confining stress
    EXPECT_EQ(quasiStaticVerdict(1e-3, 1e-3, 1800.0, 1e-3), V::kQuasiStatic);  // the limit holds
}

TEST(Pullout, WeakRootBreaksNearSigmaCTimesArea) {
    // σ̄_c = 20 kPa: break capacity σ̄_c·Ā = 2e4 Pa × 5 mm = 100 N/m (2D, λ = 1), well below the
    // ≈ 250 N/m the interface carries, so a segment breaks before the root slips.
    // The rim-stress moment term is off (β̄ = 0): with σ̄_c this low, the bending the grains
    // impose would otherwise break segments in compression; the claim is the axial capacity.
    ChainSpec chain = testChain();
    chain.bond.tensileStrength = 20e3;
    chain.bond.momentFactor = 0.0;
    Scene s = rootedScene(chain);
    PulloutSpec<2> spec = pullSpec(0.05, 0.004);
    spec.sampleInterval = 1e-5;  // the force rises to the break within ≈ 0.2 mm
    const auto r = runPullout(s.world, s.roots(), spec);
    ASSERT_TRUE(r) << r.status().toString();
    const double capacity = 20e3 * 0.005;
    EXPECT_EQ(r->mode, FailureMode::kBreakage);
    ASSERT_TRUE(r->firstBreak.happened);
    EXPECT_NEAR(r->firstBreak.force, capacity, 0.2 * capacity);
    // β̄ = 0: the bond breaks when F̄_n reaches σ̄_c·Ā, so the tension of the step before is
    // within one load increment of it (±1 %).
    EXPECT_NEAR(r->firstBreak.tension, capacity, 0.01 * capacity);
    EXPECT_NEAR(r->peakForce, capacity, 0.2 * capacity);
    EXPECT_NEAR(r->estimates.breakCapacity, capacity, 1e-9 * capacity);
    EXPECT_EQ(r->estimates.predicted, FailureMode::kBreakage);  // L > L_c
    EXPECT_LT(r->firstBreak.slip, r->segmentLength);
    EXPECT_GE(r->firstBreak.segment, 0);
}

TEST(Pullout, AtTheBreakTheClampForceIsTheTensionPlusTheDragAboveIt) {
    // Free body of the nodes between the clamp and the bond that breaks: the clamp's pull P
    // balances the bond's tension T, the soil's drag on those nodes and the weight of their
    // free nodes (the clamped node's motion is prescribed), up to their inertia, small in a
    // pull at constant speed. Checked at the step before the break, one sample per step.
    ChainSpec chain = testChain();
    chain.bond.tensileStrength = 20e3;  // as WeakRootBreaksNearSigmaCTimesArea
    chain.bond.momentFactor = 0.0;
    chain.topY = -0.004;  // the clamped node buried too: soil above the top bond, which breaks
    Scene s = rootedScene(chain);
    const auto& ps = s.world.state().particles;
    std::vector<ParticleId> soil;
    const BodySet rootSet = BodySet::of(s.nodes);
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!rootSet.contains(ps.id[p])) soil.push_back(ps.id[p]);
    }
    const BodySet soilSet = BodySet::of(soil);
    PulloutSpec<2> spec = pullSpec(0.05, 0.004);
    spec.sampleInterval = 0.999 * spec.velocity * s.world.state().timeStep;
    spec.quasiStaticLimit = 0.05;
    // The drag (−soil force along ê = +y) on each prefix 0..k of the nodes, at the last step
    // without a break.
    std::vector<double> drag(s.nodes.size(), 0.0);
    const World<2>& world = s.world;
    auto hook = [&](const PulloutSample& sample, double) {
        if (sample.brokenBonds > 0) return;
        for (std::size_t k = 0; k < s.nodes.size(); ++k) {
            const std::vector<ParticleId> above(s.nodes.begin(), s.nodes.begin() + k + 1);
            drag[k] = -forceOnSet(world.state(), BodySet::of(above), false, &soilSet).y();
        }
    };
    const auto r = runPullout(s.world, s.roots(), spec, hook);
    ASSERT_TRUE(r) << r.status().toString();
    ASSERT_TRUE(r->firstBreak.happened);
    const auto k = static_cast<std::size_t>(r->firstBreak.segment);  // bond (k, k+1) broke
    ASSERT_LT(k + 1, s.nodes.size());
    double weight = 0.0;
    for (std::size_t n = 1; n <= k; ++n) {
        weight -= ps.mass[s.world.indexOf(s.nodes[n])] * s.world.state().settings.gravity.y();
    }
    const double balance = r->firstBreak.tension + drag[k] + weight;
    EXPECT_NEAR(r->firstBreak.force, balance, 0.03 * r->firstBreak.force)
        << "tension " << r->firstBreak.tension << " drag " << drag[k] << " weight " << weight;
    EXPECT_GT(drag[k], 0.0);  // the soil above the break resists the pull
    std::printf("break at bond %zu: clamp %.4g N/m = tension %.4g + drag %.4g + weight %.4g\n", k,
                r->firstBreak.force, r->firstBreak.tension, drag[k], weight);
}

TEST(Pullout, ShortStrongRootSlidesOutIntact) {
    // 4 nodes (≈ 11 mm embedded), σ̄_c = 10 MPa: break capacity 50 kN/m ≫ the interface's.
    Scene s = rootedScene(testChain(4));
    PulloutSpec<2> spec = pullSpec(0.1, 0.03);
    spec.stopForceFraction = 0.0;  // run until the root is out
    const auto r = runPullout(s.world, s.roots(), spec);
    ASSERT_TRUE(r) << r.status().toString();
    EXPECT_EQ(r->stop, PulloutStop::kRootOut);
    EXPECT_TRUE(r->rootOut);
    EXPECT_EQ(r->mode, FailureMode::kSlidingOut);
    EXPECT_EQ(r->brokenBonds, 0);
    EXPECT_FALSE(r->firstBreak.happened);
    EXPECT_EQ(r->estimates.predicted, FailureMode::kSlidingOut);
    EXPECT_GT(r->peakForce, 0.0);
    EXPECT_LT(r->residualForce, 0.2 * r->peakForce);  // out of the soil: nothing holds it
    EXPECT_GT(r->energy, 0.0);
    EXPECT_GT(r->initialStiffness, 0.0);
    // Tension along the root at the peak falls from the clamp towards the tip.
    ASSERT_EQ(r->tensionAtPeak.size(), 3u);
    EXPECT_GT(r->tensionAtPeak.front().tension, r->tensionAtPeak.back().tension);
}

TEST(Pullout, FrictionlessInterfacePullsOutAtAFractionOfTheFrictionalPeak) {
    // Same root and soil; μ = μ_r = 0 between root and soil only. What remains is the normal
    // force of grains lodged between the nodes' bumps (the chain's surface is wavy): < 20 %.
    double peaks[2];
    for (int frictionless = 0; frictionless < 2; ++frictionless) {
        ChainSpec chain = testChain(22);
        chain.spacing = 0.001;  // 0.2 d: a smooth chain, bumps 0.05 mm high
        Scene s = rootedScene(chain);
        if (frictionless) {
            const MaterialId root = s.world.state().particles.material[s.world.indexOf(s.nodes[1])];
            ContactParams c = s.world.state().materials.pair(root, 0);
            c.friction = 0.0;
            c.rollingFriction = 0.0;
            ASSERT_TRUE(s.world.setContactParams(root, 0, c));
        }
        const auto r = runPullout(s.world, s.roots(), pullSpec(0.05, 0.003));
        ASSERT_TRUE(r) << r.status().toString();
        peaks[frictionless] = r->peakForce;
    }
    EXPECT_GT(peaks[0], 0.0);
    EXPECT_LT(peaks[1], 0.2 * peaks[0]);
}

TEST(Pullout, SameResultAtOneAndTwoThreadsAndFromACheckpoint) {
    // The rooted scene at 1 thread is checkpointed; the pull runs on it, on a copy restored at
    // 1 thread and on one restored at 2 threads: series and final states agree bit for bit.
    // A fast pull (I ≈ 0.02) keeps it short and must carry the quasi-static warning.
    Scene s = rootedScene(testChain());
    const std::vector<std::byte> bytes = s.world.saveCheckpoint();
    const auto roots = s.roots();
    const PulloutSpec<2> spec = pullSpec(0.2, 0.002);
    const auto direct = runPullout(s.world, roots, spec);
    ASSERT_TRUE(direct) << direct.status().toString();
    EXPECT_FALSE(direct->quasiStatic());
    EXPECT_NE(direct->warning.find("inertial number"), std::string::npos) << direct->warning;
    for (int threads = 1; threads <= 2; ++threads) {
        auto restored = World<2>::loadCheckpoint(bytes, threads);
        ASSERT_TRUE(restored) << restored.status().toString();
        const auto r = runPullout(*restored, roots, spec);
        ASSERT_TRUE(r) << r.status().toString();
        EXPECT_TRUE(test::samePull(*direct, *r)) << threads << " threads";
        EXPECT_EQ(restored->stateHash(), s.world.stateHash()) << threads << " threads";
    }
}

TEST(Pullout, ResumesFromAMidPullCheckpointBitForBit) {
    // Uninterrupted pull vs one stopped after 3000 steps, saved (world + pull), restored at 2
    // threads and finished: the same curve, result and final state.
    Scene s = rootedScene(testChain());
    const std::vector<std::byte> start = s.world.saveCheckpoint();
    const auto roots = s.roots();
    const PulloutSpec<2> spec = pullSpec(0.2, 0.002);
    const auto whole = runPullout(s.world, roots, spec);
    ASSERT_TRUE(whole) << whole.status().toString();

    auto first = World<2>::loadCheckpoint(start, 1);
    ASSERT_TRUE(first) << first.status().toString();
    auto pull = PulloutRun<2>::start(*first, roots, spec);
    ASSERT_TRUE(pull) << pull.status().toString();
    ASSERT_TRUE(pull->advance(*first, 3000));
    ASSERT_FALSE(pull->finished());
    const std::vector<std::byte> worldBytes = first->saveCheckpoint();
    const std::vector<std::byte> pullBytes = pull->save();

    auto world = World<2>::loadCheckpoint(worldBytes, 2);
    ASSERT_TRUE(world) << world.status().toString();
    auto resumed = PulloutRun<2>::load(pullBytes);
    ASSERT_TRUE(resumed) << resumed.status().toString();
    while (!resumed->finished()) ASSERT_TRUE(resumed->advance(*world, 100000));
    const PulloutResult<2> r = resumed->result();
    EXPECT_TRUE(test::samePull(*whole, r));
    EXPECT_EQ(r.firstBreak.happened, whole->firstBreak.happened);
    EXPECT_EQ(r.stop, whole->stop);
    EXPECT_EQ(world->stateHash(), s.world.stateHash());

    // A damaged buffer is refused, not half-loaded.
    std::vector<std::byte> bad = pullBytes;
    bad[bad.size() / 2] ^= std::byte{0x5a};
    const auto refused = PulloutRun<2>::load(bad);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.status().code(), StatusCode::kDataLoss);

    // A buffer of another format version (bytes 8–11, envelope.hpp) is refused by name.
    std::vector<std::byte> older = pullBytes;
    older[8] = std::byte{2};
    const auto old = PulloutRun<2>::load(older);
    ASSERT_FALSE(old);
    EXPECT_EQ(old.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(old.status().message().find("pullout checkpoint format version 2"), std::string::npos)
        << old.status().toString();
}

TEST(Pullout, BadSpecsAreRefusedNamingTheField) {
    auto soil = World<2>::loadCheckpoint(test::tinySoilCheckpoint(), 1);
    ASSERT_TRUE(soil) << soil.status().toString();
    std::vector<ParticleId> nodes;
    ChainSpec chain = testChain(4);
    chain.topY += soil->state().walls.spec[3].point.y();
    auto world = test::embedChain(*soil, chain, nodes);
    ASSERT_TRUE(world) << world.status().toString();
    const std::vector<RootTrajectory<2>> roots{chainTrajectory(*world, nodes)};
    struct Case {
        const char* field;
        void (*mutate)(PulloutSpec<2>&);
    };
    const Case cases[] = {
        {"pullout.velocity", [](PulloutSpec<2>& p) { p.velocity = 0.0; }},
        {"pullout.velocity", [](PulloutSpec<2>& p) { p.velocity = -0.01; }},
        {"pullout.maxDisplacement", [](PulloutSpec<2>& p) { p.maxDisplacement = 0.0; }},
        {"pullout.sampleInterval", [](PulloutSpec<2>& p) { p.sampleInterval = 0.0; }},
        {"pullout.stopForceFraction", [](PulloutSpec<2>& p) { p.stopForceFraction = 1.0; }},
        {"pullout.clamp.nodes", [](PulloutSpec<2>& p) { p.clamp.nodes = 4; }},  // the whole root
        {"pullout.clamp.nodes", [](PulloutSpec<2>& p) { p.clamp.nodes = 0; }},
        {"pullout.clamp.root", [](PulloutSpec<2>& p) { p.clamp.root = 1; }},
        {"pullout.clamp.particles[0]", [](PulloutSpec<2>& p) { p.clamp.particles = {12345}; }},
        {"pullout.direction",
         [](PulloutSpec<2>& p) {
             p.directionMode = PullDirection::kGiven;
             p.direction = Vec2::Zero();
         }},
    };
    for (const Case& c : cases) {
        PulloutSpec<2> spec = pullSpec(0.05, 0.01);
        c.mutate(spec);
        const auto r = runPullout(*world, roots, spec);
        ASSERT_FALSE(r) << c.field;
        EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << c.field;
        EXPECT_NE(r.status().message().find(c.field), std::string::npos) << r.status().message();
    }
    // A start state without a root, and a root whose node is not in the world.
    const auto none = runPullout(*world, {}, pullSpec(0.05, 0.01));
    ASSERT_FALSE(none);
    EXPECT_EQ(none.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(none.status().message().find("pullout.clamp.root"), std::string::npos);
    EXPECT_NE(none.status().message().find("no root"), std::string::npos);
    std::vector<RootTrajectory<2>> ghost = roots;
    ghost[0].nodes.push_back(99999);
    const auto missing = runPullout(*world, ghost, pullSpec(0.05, 0.01));
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.status().message().find("not in the world"), std::string::npos);
    EXPECT_EQ(world->state().step, 0);  // nothing ran
}

}  // namespace
}  // namespace rhizo
