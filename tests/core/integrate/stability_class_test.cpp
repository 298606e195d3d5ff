// The stability map's classification (tests/bench/stability_class.hpp) and two points of the map
// itself (tests/bench/stability_run.hpp, the 2D bed of 300 disks with a bonded chain): a step 3×
// the critical estimate is unstable by the ground truth and the watchdog stops it, naming the
// time step as the likely cause; a step 0.5× the estimate is stable and raises no alarm. The
// 3D bed (294 spheres) at 3× is stopped the same way.
#include <gtest/gtest.h>

#include "tests/bench/stability_run.hpp"

namespace rhizo::bench {
namespace {

/// A record that breaks none of the ground truth's criteria.
RunRecord quiet() {
    RunRecord r;
    r.stepsAsked = r.stepsRun = 1000;
    r.energyStart = -2.0;
    r.energyMax = -1.5;  // within 1 × the scale
    r.energyScale = 1.0;
    r.maxSpeed = 0.5;
    r.speedBound = 1.0;
    return r;
}

TEST(StabilityClass, EachGroundTruthCriterionAloneMakesARunUnstable) {
    EXPECT_EQ(groundTruthBreach(quiet()), "");
    EXPECT_EQ(classify(quiet()), RunClass::kStable);
    RunRecord nan = quiet();
    nan.finite = false;
    EXPECT_EQ(groundTruthBreach(nan), "non-finite");
    RunRecord energy = quiet();
    energy.energyMax = energy.energyStart + 1.01 * kEnergyGrowth * energy.energyScale;
    EXPECT_EQ(groundTruthBreach(energy), "energy");
    RunRecord fast = quiet();
    fast.maxSpeed = 1.01 * kSpeedMargin * fast.speedBound;
    EXPECT_EQ(groundTruthBreach(fast), "speed");
    RunRecord out = quiet();
    out.outOfBox = 1;
    EXPECT_EQ(groundTruthBreach(out), "out of box");
    for (const RunRecord& r : {nan, energy, fast, out}) {
        EXPECT_EQ(classify(r), RunClass::kUndetected);
    }
}

TEST(StabilityClass, TheWatchdogIsJudgedByTheGroundTruth) {
    RunRecord stopped = quiet();
    stopped.maxSpeed = 100.0;
    stopped.watchdogStopped = true;
    stopped.watchdogMessage = "energy grew without work: 3 J above its minimum";
    EXPECT_EQ(classify(stopped), RunClass::kStoppedByWatchdog);
    EXPECT_EQ(watchdogCause(stopped), "energy");
    RunRecord alarm = quiet();
    alarm.watchdogStopped = true;
    alarm.watchdogMessage = "overlap 1e-4 m = 0.6 x the smaller radius";
    EXPECT_EQ(classify(alarm), RunClass::kFalseAlarm);
    EXPECT_EQ(watchdogCause(alarm), "overlap");
    RunRecord periodTwo = stopped;
    periodTwo.watchdogMessage =
        "period-2 oscillation: the energy rose 2 J above its minimum without work, 1.2 x the "
        "largest kinetic + elastic energy";
    EXPECT_EQ(watchdogCause(periodTwo), "period-2");
    EXPECT_EQ(watchdogCause(quiet()), "");
    EXPECT_STREQ(runClassName(RunClass::kUndetected), "undetected");
}

TEST(StabilityClass, AStepThreeTimesTheBoundIsStoppedAndHalfOfItRaisesNoAlarm) {
    const SettledBed bed = settleBed<2>(Knob::kDamping, 0.2);
    ASSERT_EQ(bed.error, "");
    ASSERT_GT(bed.bound, 0.0);

    const RunRecord unstable = runPoint<2>(bed, 3.0, 1000);
    EXPECT_TRUE(groundTruthUnstable(unstable)) << unstable.maxSpeed << " m/s";
    EXPECT_EQ(classify(unstable), RunClass::kStoppedByWatchdog) << unstable.watchdogMessage;
    EXPECT_NE(watchdogCause(unstable), "other") << unstable.watchdogMessage;
    EXPECT_TRUE(watchdogBlamesTimeStep(unstable)) << unstable.watchdogMessage;
    EXPECT_NE(unstable.watchdogMessage.find("x the critical estimate"), std::string::npos);

    const RunRecord stable = runPoint<2>(bed, 0.5, 1000);
    EXPECT_EQ(stable.stepsRun, 1000);
    EXPECT_EQ(groundTruthBreach(stable), "");
    EXPECT_FALSE(stable.watchdogStopped) << stable.watchdogMessage;
    EXPECT_EQ(classify(stable), RunClass::kStable);
}

TEST(StabilityClass, InThreeDimensionsAStepThreeTimesTheBoundIsStoppedToo) {
    const SettledBed bed = settleBed<3>(Knob::kDamping, 0.2);
    ASSERT_EQ(bed.error, "");
    const RunRecord unstable = runPoint<3>(bed, 3.0, 1000);
    EXPECT_EQ(classify(unstable), RunClass::kStoppedByWatchdog) << unstable.watchdogMessage;
    EXPECT_TRUE(watchdogBlamesTimeStep(unstable)) << unstable.watchdogMessage;
}

}  // namespace
}  // namespace rhizo::bench
