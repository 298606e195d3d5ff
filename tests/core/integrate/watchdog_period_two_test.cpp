// The watchdog's check 4 (core/integrate/watchdog.hpp): the reversal energy R against its closed
// form on one body whose velocity a known force reverses in one step (undamped and with Cundall
// damping), and on the stability map's 2D bed (tests/bench/stability_run.hpp) a slow period-2
// instability that checks 1–3 let through — bonds 4× stiffer at Δt = 3.98e-5 s, 2.1× this
// build's Δt_bound, where the ground truth breaks by energy — is stopped with the named cause
// "period-2 oscillation", while the same bed at 1.5× Δt_bound raises no alarm.
#include <gtest/gtest.h>

#include <cmath>

#include "core/integrate/watchdog.hpp"
#include "tests/bench/stability_run.hpp"
#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 1e-3;   // [m]
constexpr double kDensity = 2500;  // [kg/m³]
constexpr double kStep = 1e-5;     // Δt [s]
constexpr double kSpeed = 0.2;     // v(−½) along x [m/s]

/// One free body moving at kSpeed along x, no gravity, loaded by `force` [N] (2D: N/m).
World<2> oneBody(double force, double alpha) {
    WorldSpec<2> spec =
        test::oneMaterialSpec<2>(kDensity, test::springContact(1e4, 4e3, 0.5), kStep);
    ParticleSpec<2> p;
    p.radius = kRadius;
    p.velocity = test::vec<2>(kSpeed, 0.0);
    spec.particles = {p};
    auto world = World<2>::create(spec);
    EXPECT_TRUE(world) << world.status().toString();
    EXPECT_TRUE(world->setExternalForce(world->state().particles.id[0], test::vec<2>(force, 0.0)));
    EXPECT_TRUE(world->setLocalDamping(alpha));
    return std::move(*world);
}

/// v(½) along x [m/s].
double reversedVelocity(const World<2>& w) { return w.state().particles.velocity[0].x(); }

TEST(WatchdogPeriodTwo, ReversalEnergyOfOneBodyIsHalfMinusItsKineticProduct) {
    const double m = test::bodyMass<2>(kDensity, kRadius);  // [kg/m]
    // F = −2·m·v/Δt turns v into −v: m·v(−½)·v(½) = −m·v², R = ½·m·v².
    World<2> reversed = oneBody(-2.0 * m * kSpeed / kStep, 0.0);
    ASSERT_TRUE(reversed.step());
    EXPECT_NEAR(reversedVelocity(reversed), -kSpeed, 1e-12);
    EXPECT_NEAR(reversalEnergy(reversed.state()), 0.5 * m * kSpeed * kSpeed,
                1e-9 * m * kSpeed * kSpeed);
    // F = −m·v/(2Δt) halves v without reversing it: R = 0.
    World<2> slowed = oneBody(-0.5 * m * kSpeed / kStep, 0.0);
    ASSERT_TRUE(slowed.step());
    EXPECT_EQ(reversalEnergy(slowed.state()), 0.0);
}

TEST(WatchdogPeriodTwo, ReversalEnergyRecoversTheVelocityBeforeCundallDamping) {
    const double m = test::bodyMass<2>(kDensity, kRadius);
    const double alpha = 0.3;
    // The force opposes v(−½), so damping adds α·|F|: v(½) = v + Δt·F·(1 + α)/m = −0.3·v,
    // m·v(−½)·v(½) = −0.3·m·v², R = 0.15·m·v² (v(−½) taken as v(½) − Δt·F/m, without the
    // damping, would give 0.105).
    const double force = -1.3 / (1.0 + alpha) * m * kSpeed / kStep;
    World<2> world = oneBody(force, alpha);
    ASSERT_TRUE(world.step());
    EXPECT_NEAR(reversedVelocity(world), -0.3 * kSpeed, 1e-12);
    EXPECT_NEAR(reversalEnergy(world.state()), 0.15 * m * kSpeed * kSpeed,
                1e-9 * m * kSpeed * kSpeed);
}

using bench::classify;
using bench::Knob;
using bench::RunClass;
using bench::watchdogCause;

TEST(WatchdogPeriodTwo, ASlowPeriodTwoInstabilityIsStoppedAndAStableRunIsNot) {
    const bench::SettledBed bed = bench::settleBed<2>(Knob::kBondStiffness, 4.0);
    ASSERT_EQ(bed.error, "");
    // 3.98e-5 s: 2 × the Δt_bound of the build that found this run undetected.
    const bench::RunRecord slow = bench::runPoint<2>(bed, 3.98e-5 / bed.bound, 2000);
    EXPECT_TRUE(bench::groundTruthUnstable(slow))
        << (slow.energyMax - slow.energyStart) / slow.energyScale << " S";
    EXPECT_EQ(classify(slow), RunClass::kStoppedByWatchdog) << slow.watchdogMessage;
    EXPECT_EQ(watchdogCause(slow), "period-2") << slow.watchdogMessage;
    EXPECT_TRUE(bench::watchdogBlamesTimeStep(slow)) << slow.watchdogMessage;

    const bench::RunRecord stable = bench::runPoint<2>(bed, 1.5, 2000);
    EXPECT_EQ(bench::groundTruthBreach(stable), "");
    EXPECT_FALSE(stable.watchdogStopped) << stable.watchdogMessage;
    EXPECT_EQ(classify(stable), RunClass::kStable);
}

}  // namespace
}  // namespace rhizo
