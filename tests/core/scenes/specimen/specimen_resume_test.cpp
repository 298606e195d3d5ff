// Checkpoint and resume of a specimen preparation (core/scenes/specimen/specimen.hpp: the checkpoint
// hook of SpecimenControl and resumeSpecimen). A preparation stopped after a checkpoint taken
// during the radius expansion or the equilibrium cycles and resumed from it, at 1 or 2 threads,
// ends bitwise as the uninterrupted one: state hash, step count, porosity (also with confining
// servo walls). Taking checkpoints changes nothing; a corrupt, truncated, mismatched or foreign
// state is refused.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {
namespace {

/// ≈ 150 disks of 1.5–2.5 mm at porosity 0.22 (the service tests' soil specimen).
/// `confined`: with servo walls at 5 kPa in the equilibrium cycles.
SpecimenSpec<2> smallSpec(int threads = 1, bool confined = false) {
    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = Vec2(0.025, 0.025);
    spec.porosity = 0.22;
    spec.seed = 3;
    spec.threads = threads;
    spec.confiningStress = confined ? 5e3 : 0.0;
    return spec;
}

struct Saved {
    std::int64_t step;
    std::string phase;
    std::vector<std::byte> world;
    std::vector<std::byte> state;
};

constexpr std::int64_t kEvery = 500;  ///< checkpoint interval of these tests [steps]

/// Records a checkpoint every kEvery steps; stops the run (when `stopAfter` > 0) once that
/// many were taken in `stopPhase`.
struct Recorder {
    std::vector<Saved> saved;
    std::string stopPhase;
    std::size_t stopAfter = 0;
    std::size_t inPhase = 0;

    SpecimenControl control() {
        SpecimenControl c;
        c.checkpointDue = [](std::int64_t step) { return step % kEvery == 0; };
        c.checkpoint = [this](const SpecimenCheckpoint& cp) {
            saved.push_back({cp.step, cp.phase, cp.world, cp.state});
            if (stopPhase == cp.phase) ++inPhase;
            return Status::ok();
        };
        if (stopAfter > 0) c.stop = [this] { return inPhase >= stopAfter; };
        return c;
    }
};

struct Reference {
    std::uint64_t hash = 0;
    std::int64_t steps = 0;
    double porosity = 0.0;
    std::size_t expansionCheckpoints = 0;
    std::size_t equilibriumCheckpoints = 0;
    std::vector<Saved> saved;
};

/// The uninterrupted preparation, once, with every kEvery-th checkpoint recorded; also checks
/// that taking them leaves the result bitwise as without hooks.
Reference makeReference(bool confined) {
    Reference r;
    const auto plain = prepareSpecimen(smallSpec(1, confined));
    EXPECT_TRUE(plain.isOk()) << plain.status().toString();
    if (!plain) return r;
    Recorder rec;
    const SpecimenControl control = rec.control();
    const auto hooked = prepareSpecimen(smallSpec(1, confined), control);
    EXPECT_TRUE(hooked.isOk()) << hooked.status().toString();
    if (!hooked) return r;
    EXPECT_EQ(hooked->world.stateHash(), plain->world.stateHash()) << "checkpoints observe";
    EXPECT_EQ(hooked->steps, plain->steps);
    r.hash = plain->world.stateHash();
    r.steps = plain->steps;
    r.porosity = plain->porosity;
    for (const Saved& s : rec.saved) {
        ++(s.phase == "radius expansion" ? r.expansionCheckpoints : r.equilibriumCheckpoints);
    }
    r.saved = rec.saved;
    return r;
}

const Reference& reference(bool confined = false) {
    static const Reference plain = makeReference(false);
    if (!confined) return plain;
    static const Reference held = makeReference(true);
    return held;
}

/// Stops a preparation once it took `after` checkpoints in `phase`, resumes it at `threads`
/// from the last one, and checks it ends as the uninterrupted one.
void stopResumeAndCompare(const std::string& phase, std::size_t after, int threads,
                          bool confined = false) {
    const Reference& ref = reference(confined);
    ASSERT_GT(ref.steps, 0);
    Recorder rec;
    rec.stopPhase = phase;
    rec.stopAfter = after;
    const SpecimenControl control = rec.control();
    const auto stopped = prepareSpecimen(smallSpec(1, confined), control);
    ASSERT_FALSE(stopped.isOk());
    ASSERT_EQ(stopped.status().code(), StatusCode::kCancelled) << stopped.status().toString();
    ASSERT_FALSE(rec.saved.empty());
    const Saved& last = rec.saved.back();
    ASSERT_EQ(last.phase, phase);
    ASSERT_GT(last.step, 0);
    ASSERT_LT(last.step, ref.steps);
    const auto resumed = resumeSpecimen(smallSpec(threads, confined), last.world, last.state);
    ASSERT_TRUE(resumed.isOk()) << resumed.status().toString();
    EXPECT_EQ(resumed->world.stateHash(), ref.hash) << "resumed at step " << last.step;
    EXPECT_EQ(resumed->steps, ref.steps);
    EXPECT_EQ(resumed->porosity, ref.porosity);
    std::printf("%s: stopped after the checkpoint of step %lld of %lld, resumed at %d threads\n",
                phase.c_str(), static_cast<long long>(last.step), static_cast<long long>(ref.steps),
                threads);
}

TEST(SpecimenResume, TakingCheckpointsDuringBothPhasesLeavesTheResultBitwiseUnchanged) {
    const Reference& ref = reference();
    ASSERT_GT(ref.steps, 0);
    EXPECT_GE(ref.expansionCheckpoints, 2u);
    EXPECT_GE(ref.equilibriumCheckpoints, 2u);
    for (const Saved& s : ref.saved) EXPECT_EQ(s.step % kEvery, 0) << "due only when asked";
}

TEST(SpecimenResume, StoppedMidExpansionAndResumedEndsBitwiseAsUninterruptedAt1And2Threads) {
    const Reference& ref = reference();
    ASSERT_GE(ref.expansionCheckpoints, 2u);
    stopResumeAndCompare("radius expansion", 1, 1);
    stopResumeAndCompare("radius expansion", ref.expansionCheckpoints / 2 + 1, 2);
}

TEST(SpecimenResume, StoppedMidEquilibriumAndResumedEndsBitwiseAsUninterruptedAt1And2Threads) {
    const Reference& ref = reference();
    ASSERT_GE(ref.equilibriumCheckpoints, 2u);
    stopResumeAndCompare("equilibrium cycles", 1, 1);
    stopResumeAndCompare("equilibrium cycles", ref.equilibriumCheckpoints - 1, 2);
}

TEST(SpecimenResume, AConfinedSpecimenStoppedMidEquilibriumResumesWithItsServoWallsBitwise) {
    const Reference& ref = reference(true);
    ASSERT_GE(ref.equilibriumCheckpoints, 2u);
    stopResumeAndCompare("equilibrium cycles", ref.equilibriumCheckpoints / 2, 2, true);
}

TEST(SpecimenResume, ACorruptTruncatedMismatchedOrForeignStateIsRefused) {
    const Reference& ref = reference();
    ASSERT_GE(ref.saved.size(), 2u);
    const Saved& a = ref.saved[0];
    const Saved& b = ref.saved[1];
    std::vector<std::byte> flipped = a.state;
    flipped[flipped.size() / 2] ^= std::byte{0x10};
    auto r = resumeSpecimen(smallSpec(), a.world, flipped);
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << r.status().toString();

    const std::vector<std::byte> truncated(a.state.begin(), a.state.end() - 9);
    r = resumeSpecimen(smallSpec(), a.world, truncated);
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << r.status().toString();

    r = resumeSpecimen(smallSpec(), a.world, b.state);  // the state of another step
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << r.status().toString();
    EXPECT_NE(r.status().message().find("does not belong"), std::string::npos);

    std::vector<std::byte> world = a.world;
    world[world.size() / 3] ^= std::byte{0x01};
    r = resumeSpecimen(smallSpec(), world, a.state);
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), StatusCode::kDataLoss) << r.status().toString();

    SpecimenSpec<2> other = smallSpec();
    other.seed = 4;
    r = resumeSpecimen(other, a.world, a.state);
    ASSERT_FALSE(r.isOk());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << r.status().toString();
}

}  // namespace
}  // namespace rhizo
