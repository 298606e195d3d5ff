// SpecimenControl (core/scenes/specimen/specimen.hpp): the progress and stop hooks of a preparation.
// The hooks only observe: a preparation with them is bitwise the one without; a stop ends it
// with kCancelled between steps, polled every kStopPollSteps steps.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {
namespace {

/// ≈ 150 disks of 1.5–2.5 mm at porosity 0.22 (the service tests' soil specimen).
SpecimenSpec<2> smallSpec() {
    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = Vec2(0.025, 0.025);
    spec.porosity = 0.22;
    spec.seed = 3;
    return spec;
}

TEST(SpecimenControl, HooksThatNeverStopLeaveTheResultBitwiseUnchanged) {
    const auto plain = prepareSpecimen(smallSpec());
    ASSERT_TRUE(plain) << plain.status().toString();
    std::vector<SpecimenProgress> samples;
    std::int64_t polls = 0;
    SpecimenControl control;
    control.progress = [&](const SpecimenProgress& p) { samples.push_back(p); };
    control.stop = [&] {
        ++polls;
        return false;
    };
    const auto hooked = prepareSpecimen(smallSpec(), control);
    ASSERT_TRUE(hooked) << hooked.status().toString();
    EXPECT_EQ(hooked->world.stateHash(), plain->world.stateHash());
    EXPECT_EQ(hooked->steps, plain->steps);
    EXPECT_EQ(hooked->porosity, plain->porosity);
    // Progress: non-decreasing fraction in [0, 1] ending at 1, steps forward, both phases seen.
    ASSERT_GE(samples.size(), 3u);
    bool expansion = false, settling = false;
    for (std::size_t k = 0; k < samples.size(); ++k) {
        EXPECT_GE(samples[k].fraction, 0.0);
        EXPECT_LE(samples[k].fraction, 1.0);
        if (k > 0) {
            EXPECT_GE(samples[k].fraction, samples[k - 1].fraction);
            EXPECT_GE(samples[k].step, samples[k - 1].step);
        }
        expansion = expansion || std::string(samples[k].phase) == "radius expansion";
        settling = settling || std::string(samples[k].phase) == "equilibrium cycles";
    }
    EXPECT_TRUE(expansion);
    EXPECT_TRUE(settling);
    EXPECT_EQ(samples.back().fraction, 1.0);
    EXPECT_EQ(samples.back().step, plain->steps);
    // Polled at least every kStopPollSteps steps.
    EXPECT_GE(polls, plain->steps / kStopPollSteps);
}

TEST(SpecimenControl, AStopEndsThePreparationWithinAPollIntervalAsCancelled) {
    std::int64_t stoppedAt = -1, progressAfterStop = 0, lastStep = 0;
    SpecimenControl control;
    control.progress = [&](const SpecimenProgress& p) {
        lastStep = p.step;
        if (stoppedAt >= 0) ++progressAfterStop;
    };
    control.stop = [&] {
        if (stoppedAt < 0 && lastStep >= 500) stoppedAt = lastStep;
        return stoppedAt >= 0;
    };
    const auto r = prepareSpecimen(smallSpec(), control);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.status().code(), StatusCode::kCancelled) << r.status().toString();
    ASSERT_GE(stoppedAt, 500);
    // The stop came at the first poll after a progress sample: the step in the message is that
    // sample's step (the poll precedes the next slice of steps).
    EXPECT_NE(r.status().message().find("at step " + std::to_string(stoppedAt)), std::string::npos)
        << r.status().message();
    EXPECT_EQ(progressAfterStop, 0);
}

}  // namespace
}  // namespace rhizo
