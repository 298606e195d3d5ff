// Sleeping grains (core/world/sleep.hpp): a settled bed falls asleep but near a prescribed body;
// a grain dropped on the sleeping bed wakes the grains it hits, and the bed falls asleep again;
// a neighbour or a load below the wake threshold wakes nobody, above it wakes; the same bits at
// one and two threads and from a checkpoint; a check that changes nothing changes no bit; off by
// default; the settings are validated by name.

#include "core/world/sleep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <vector>

#include "core/base/envelope.hpp"
#include "core/world/world.hpp"
#include "tests/core/world/sleep_bed.hpp"

namespace rhizo {
namespace {

using namespace testing::sleep_bed;

TEST(Sleep, SettledBedFallsAsleepButWithinTheMarginOfAPrescribedBody) {
    World<2> world = loadBed();
    // The disturbance: the grain nearest the top centre held where it is (a clamp, a root node).
    const auto& ps = world.state().particles;
    const Vec2 top(kColumns / 2 * 2.1 * kRadius, kRows * 2.1 * kRadius);
    ParticleId held = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if ((ps.position[p] - top).norm() < (ps.position[world.indexOf(held)] - top).norm())
            held = ps.id[p];
    }
    ASSERT_TRUE(world.setMotion(held, Motion::kPrescribed, Vec2::Zero(), 0.0));
    const double margin = 3.0 * kRadius;
    ASSERT_TRUE(world.setSleep(sleepOn(margin)));
    ASSERT_TRUE(world.run(1000));  // 10 checks: 3 calm ones and more
    // The margin's box around the held grain: its rim widened by the margin.
    const std::int32_t h = world.indexOf(held);
    const double reach = ps.radius[h] + margin;
    std::size_t inside = 0, outside = 0, outsideAsleep = 0, insideAsleep = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.id[p] == held) continue;
        const Vec2 d = (ps.position[p] - ps.position[h]).cwiseAbs();
        const bool near = d.x() <= reach && d.y() <= reach;
        (near ? inside : outside) += 1;
        (near ? insideAsleep : outsideAsleep) += asleep(world, ps.id[p]);
    }
    ASSERT_GT(inside, 3u);
    EXPECT_EQ(insideAsleep, 0u);
    EXPECT_EQ(outsideAsleep, outside);
    EXPECT_EQ(sleeperCount(world.state()), outside);
    EXPECT_EQ(world.state().sleep.fellAsleep, static_cast<std::int64_t>(outside));
    EXPECT_EQ(world.state().sleep.wokeUp, 0);
    // A sleeper is held at rest where it fell asleep.
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!asleep(world, ps.id[p])) continue;
        EXPECT_EQ(ps.velocity[p], Vec2::Zero());
        EXPECT_EQ(ps.spin[p], 0.0);
    }
}

TEST(Sleep, SwitchingSleepOffFreesEverySleeperAndTheBedRunsOnAwake) {
    World<2> world = loadBed();
    ASSERT_TRUE(world.setSleep(sleepOn()));
    ASSERT_TRUE(world.run(1000));  // 10 checks: the settled bed falls asleep
    const std::size_t slept = sleeperCount(world.state());
    ASSERT_GT(slept, freeGrains(world));  // most of the bed sleeps
    ASSERT_TRUE(world.setSleep(SleepSettings{}));
    // Nothing would wake a sleeper with sleeping off: every one is free again, at rest.
    EXPECT_EQ(sleeperCount(world.state()), 0u);
    EXPECT_EQ(world.state().sleep.wokeUp, static_cast<std::int64_t>(slept));
    const auto& ps = world.state().particles;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        EXPECT_EQ(ps.motion[p], Motion::kFree) << "grain " << ps.id[p];
    }
    ASSERT_TRUE(world.run(200));
    EXPECT_EQ(sleeperCount(world.state()), 0u);
}

/// Grains, other than `self`, whose disk overlaps that of dense index `self` [dense indices].
std::vector<std::size_t> touching(const World<2>& world, std::size_t self) {
    const auto& ps = world.state().particles;
    std::vector<std::size_t> out;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const double reach = ps.radius[p] + ps.radius[self];
        if (p != self && (ps.position[p] - ps.position[self]).norm() < reach) out.push_back(p);
    }
    return out;
}

TEST(Sleep, SettledBedSleepsAtItsCalmCheckAndStaysWithinTheSleepSpeedDriftOfTheAwakeBed) {
    World<2> on = loadBed();
    World<2> off = loadBed();
    const SleepSettings set = sleepOn();
    ASSERT_TRUE(on.setSleep(set));
    const std::size_t n = on.state().particles.size();
    // Settled (32,000 steps, the last 2000 undamped): the grains are calm from the first check
    // on, so most sleep at check calmChecks, all within two more.
    ASSERT_TRUE(on.run(set.checkEvery * set.calmChecks));
    EXPECT_GE(sleeperCount(on.state()), 9 * n / 10);
    ASSERT_TRUE(on.run(2 * set.checkEvery));
    EXPECT_EQ(sleeperCount(on.state()), n);
    const std::int64_t steps = 2000;
    ASSERT_TRUE(on.run(steps - (set.calmChecks + 2) * set.checkEvery));
    ASSERT_TRUE(off.run(steps));
    // A sleeper moved slower than v_sleep when it fell asleep, and a settled bed does not
    // speed up: over the run the awake bed drifts from the sleeping one by at most v_sleep·t.
    const double g = on.state().settings.gravity.norm();
    const double vSleep = set.sleepSpeedRatio * std::sqrt(g * 2.0 * kRadius);        // [m/s]
    const double bound = vSleep * static_cast<double>(steps) * on.state().timeStep;  // [m]
    const auto& a = on.state().particles;
    const auto& b = off.state().particles;
    double worst = 0.0, heightOn = 0.0, heightOff = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
        const ParticleId id = a.id[p];
        const Vec2 x = b.position[off.indexOf(id)];
        worst = std::fmax(worst, (a.position[p] - x).norm());
        heightOn += a.position[p].y() / static_cast<double>(n);
        heightOff += x.y() / static_cast<double>(n);
    }
    EXPECT_LE(worst, bound) << "v_sleep t = " << bound << " m";
    EXPECT_LE(std::fabs(heightOn - heightOff), bound);  // the bed's settlement
}

TEST(Sleep, SleeperIgnoresANeighbourSlowerThanTheWakeSpeedAndWakesForAFasterOne) {
    World<2> world = loadBed();
    SleepSettings set = sleepOn();
    set.wakeForceRatio = 1e6;  // no load wakes a sleeper here: the speed criterion alone
    ASSERT_TRUE(world.setSleep(set));
    ASSERT_TRUE(world.run(500));  // a check at the last step
    ASSERT_EQ(freeGrains(world), 0u);
    const auto& ps = world.state().particles;
    const ParticleId q = ps.id[topCentre(world)];
    // The neighbour held (live, at rest), then moved along x for the one step before a check:
    // far less than its overlaps (≈ m·g/k_n ≈ 1e-7 m), so its contacts stay as they were.
    ASSERT_TRUE(world.setMotion(q, Motion::kPrescribed, Vec2::Zero(), 0.0));
    const double g = world.state().settings.gravity.norm();
    const double vWake = set.wakeSpeedRatio * std::sqrt(g * 2.0 * (1.0 - 0.2) * kRadius);
    const double vWakeMax = set.wakeSpeedRatio * std::sqrt(g * 2.0 * kRadius);  // [m/s]
    auto moveBeforeCheck = [&](double speed) {
        EXPECT_TRUE(world.run(set.checkEvery - 1));
        EXPECT_TRUE(world.setMotion(q, Motion::kPrescribed, Vec2(speed, 0.0), 0.0));
        EXPECT_TRUE(world.step());  // the check
        EXPECT_EQ(world.state().step % set.checkEvery, 0);
        EXPECT_TRUE(world.setMotion(q, Motion::kPrescribed, Vec2::Zero(), 0.0));
    };
    // Half the smallest grain's wake speed: five times the sleep speed, and nobody wakes.
    moveBeforeCheck(0.5 * vWake);
    EXPECT_EQ(world.state().sleep.wokeUp, 0);
    EXPECT_EQ(freeGrains(world), 0u);
    // Twice the largest grain's wake speed: exactly the grains it touches wake.
    moveBeforeCheck(2.0 * vWakeMax);
    const std::vector<std::size_t> near =
        touching(world, static_cast<std::size_t>(world.indexOf(q)));
    ASSERT_GE(near.size(), 2u);
    for (std::size_t p : near) EXPECT_EQ(ps.motion[p], Motion::kFree) << "id " << ps.id[p];
    EXPECT_EQ(freeGrains(world), near.size());
    EXPECT_EQ(world.state().sleep.wokeUp, static_cast<std::int64_t>(near.size()));
}

TEST(Sleep, SleeperIgnoresALoadBelowTheWakeRatioAndWakesAboveIt) {
    World<2> world = loadBed();
    const SleepSettings set = sleepOn();
    ASSERT_TRUE(world.setSleep(set));
    ASSERT_TRUE(world.run(500));
    ASSERT_EQ(freeGrains(world), 0u);
    const ParticleId s = world.state().particles.id[topCentre(world)];
    const double scale = world.state().sleep.loadScale[s];  // Σ|F_c| at sleep [N/m]
    ASSERT_GT(scale, 0.0);
    // Half the wake ratio (five times the sleep ratio): it sleeps on through five checks.
    ASSERT_TRUE(world.setExternalForce(s, Vec2(0.0, -0.5 * set.wakeForceRatio * scale)));
    ASSERT_TRUE(world.run(5 * set.checkEvery));
    EXPECT_TRUE(asleep(world, s));
    EXPECT_EQ(world.state().sleep.wokeUp, 0);
    // Twice the wake ratio: it wakes at the next check.
    ASSERT_TRUE(world.setExternalForce(s, Vec2(0.0, -2.0 * set.wakeForceRatio * scale)));
    ASSERT_TRUE(world.run(set.checkEvery));
    EXPECT_FALSE(asleep(world, s));
    EXPECT_EQ(world.state().particles.motion[world.indexOf(s)], Motion::kFree);
    EXPECT_EQ(world.state().sleep.wokeUp, 1);
}

TEST(Sleep, OffByDefaultLeavesNoSleepStateInTheWorldOrItsCheckpoint) {
    EXPECT_FALSE(WorldSettings<2>{}.sleep.enabled);
    World<2> world = loadBed();
    ASSERT_TRUE(world.run(1000));
    const auto& s = world.state().sleep;
    EXPECT_TRUE(s.calm.empty() && s.asleep.empty() && s.load.empty());
    EXPECT_EQ(s.fellAsleep, 0);
    // Nothing to save either: the checkpoint's sleep section stays absent through a round trip.
    auto resumed = World<2>::loadCheckpoint(world.saveCheckpoint());
    ASSERT_TRUE(resumed) << resumed.status().toString();
    EXPECT_EQ(resumed->state().settings.sleep, SleepSettings{});
    EXPECT_TRUE(resumed->state().sleep.calm.empty());
    EXPECT_EQ(resumed->stateHash(), world.stateHash());
}

/// The sleeping bed with a grain of R_max dropped onto its top centre from 2 R_max above it
/// at 0.3 m/s (≈ 2·√(g·d)) downwards. Returns its id.
ParticleId dropOnSleepingBed(World<2>& world) {
    EXPECT_TRUE(world.setSleep(sleepOn()));
    EXPECT_TRUE(world.run(500));
    EXPECT_EQ(freeGrains(world), 0u);  // the whole bed sleeps: no margin, nothing moves
    const auto& ps = world.state().particles;
    const double centre = kColumns / 2 * 2.1 * kRadius;
    double surface = 0.0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (std::fabs(ps.position[p].x() - centre) < 2.0 * kRadius)
            surface = std::fmax(surface, ps.position[p].y() + ps.radius[p]);
    }
    ParticleSpec<2> drop;
    drop.radius = kRadius;
    drop.position = Vec2(centre, surface + 3.0 * kRadius);
    drop.velocity = Vec2(0.0, -0.3);
    auto id = world.addParticle(drop);
    EXPECT_TRUE(id) << id.status().toString();
    return *id;
}

TEST(Sleep, DroppedGrainWakesTheGrainsItHitsAndTheBedFallsAsleepAgain) {
    World<2> world = loadBed();
    const ParticleId dropped = dropOnSleepingBed(world);
    const std::size_t bed = sleeperCount(world.state());
    ASSERT_EQ(bed, world.state().particles.size() - 1);
    // Step by step: the grains the dropped one touches, and the grains ever woken.
    std::set<ParticleId> hit, woken;
    const auto& ps = world.state().particles;
    const auto& pl = world.state().pairs;
    for (int k = 0; k < 3000; ++k) {
        ASSERT_TRUE(world.step());
        const std::int32_t d = world.indexOf(dropped);
        for (std::size_t c = 0; c < pl.size(); ++c) {
            if (pl.i[c] != d && pl.j[c] != d) continue;
            const std::int32_t o = pl.i[c] == d ? pl.j[c] : pl.i[c];
            const double touch = ps.radius[d] + ps.radius[o];
            if ((ps.position[o] - ps.position[d]).norm() < touch) hit.insert(ps.id[o]);
        }
        for (std::size_t p = 0; p < ps.size(); ++p) {
            if (ps.id[p] != dropped && ps.motion[p] == Motion::kFree) woken.insert(ps.id[p]);
        }
    }
    ASSERT_FALSE(hit.empty());
    for (ParticleId id : hit) EXPECT_TRUE(woken.count(id)) << "hit grain " << id << " never woke";
    EXPECT_GE(world.state().sleep.wokeUp, static_cast<std::int64_t>(woken.size()));
    // The impact (0.3 m/s, 200 × v_wake) shakes this six-row bed through: it wakes, and
    // rearranges for some 8000 steps. Then it falls asleep again, most of it (a few grains by
    // the side walls creep at about v_sleep for long after; tests/bench/README.md, "Sleeping").
    ASSERT_TRUE(world.run(20'000));
    EXPECT_GE(sleeperCount(world.state()), 9 * world.state().particles.size() / 10);
    EXPECT_GT(world.state().sleep.fellAsleep, static_cast<std::int64_t>(bed));
}

/// The drop scenario at `threads`, `split` steps, then (optionally through a checkpoint) the rest.
std::uint64_t dropHash(int threads, int split, bool viaCheckpoint) {
    World<2> world = loadBed(threads);
    dropOnSleepingBed(world);
    EXPECT_TRUE(world.run(split));
    if (viaCheckpoint) {
        auto resumed = World<2>::loadCheckpoint(world.saveCheckpoint(), threads);
        EXPECT_TRUE(resumed) << resumed.status().toString();
        world = std::move(*resumed);
    }
    EXPECT_TRUE(world.run(4000 - split));
    EXPECT_GT(world.state().sleep.wokeUp, 0);
    return world.stateHash();
}

TEST(Sleep, SameBitsAtOneAndTwoThreadsAndFromACheckpointBetweenChecks) {
    const std::uint64_t one = dropHash(1, 1250, false);
    EXPECT_EQ(dropHash(2, 1250, false), one);
    EXPECT_EQ(dropHash(1, 1250, true), one);  // mid-interval: calm counters and loads saved
    EXPECT_EQ(dropHash(2, 1300, true), one);  // at a check
}

TEST(Sleep, CheckThatPutsNobodyToSleepChangesNoBit) {
    World<2> off = loadBed();
    World<2> checked = loadBed();
    SleepSettings never = sleepOn();
    never.calmChecks = 1'000'000;
    ASSERT_TRUE(checked.setSleep(never));
    ASSERT_TRUE(off.run(1000));
    ASSERT_TRUE(checked.run(1000));
    const auto& a = off.state().particles;
    const auto& b = checked.state().particles;
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(Vec2)), 0);
    EXPECT_EQ(std::memcmp(a.velocity.data(), b.velocity.data(), a.size() * sizeof(Vec2)), 0);
    EXPECT_EQ(sleeperCount(checked.state()), 0u);
    EXPECT_GT(checked.state().sleep.calm[0], 0);  // the checks ran, and counted
}

TEST(Sleep, SettingsAreValidatedByName) {
    World<2> world = loadBed();
    SleepSettings s = sleepOn();
    s.wakeSpeedRatio = 0.5 * s.sleepSpeedRatio;
    Status bad = world.setSleep(s);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.message().find("settings.sleep.wakeSpeedRatio"), std::string::npos);
    s = sleepOn();
    s.checkEvery = 0;
    bad = world.setSleep(s);
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.message().find("settings.sleep.checkEvery"), std::string::npos);
    EXPECT_FALSE(world.state().settings.sleep.enabled);  // a refused setting is not applied
}

TEST(Sleep, CheckpointsOfTheFormatsBeforeSleepingAndCheck4AreStillRead) {
    // Version 5 is version 6 without watchdog.springScale, version 4 is version 5 without the
    // sleep section's presence byte (state_fields.hpp: the payload ends springScale,
    // minHamiltonian, referenceGravity, primed, the presence byte, the RNG's four words). A
    // results database's checkpoints from before them stay readable: the same state, with
    // springScale taken as energyScale, saved again as the current version. (A bed that never
    // slept has no sleep section, so its version-6 payload is its version-7 one.)
    const World<2> bed = loadBed();
    ASSERT_FALSE(bed.state().settings.sleep.enabled);
    const std::vector<std::byte> current = bed.saveCheckpoint();
    std::vector<std::byte> payload(current.begin() + 24, current.end() - 8);
    const std::size_t presence = payload.size() - 4 * sizeof(std::uint64_t) - 1;
    const std::size_t spring = presence - sizeof(bool) - 3 * sizeof(double);
    ASSERT_EQ(payload[presence], std::byte{0});  // absent
    double stored = 0.0;
    std::memcpy(&stored, payload.data() + spring, sizeof stored);
    ASSERT_EQ(stored, bed.state().watchdog.springScale);
    payload.erase(payload.begin() + static_cast<std::ptrdiff_t>(spring),
                  payload.begin() + static_cast<std::ptrdiff_t>(spring + sizeof(double)));
    const EnvelopeFormat v5{{'R', 'H', 'Z', 'O', 'C', 'K', 'P', 'T'}, 5, "checkpoint"};
    auto five = World<2>::loadCheckpoint(sealEnvelope(v5, 2, payload));
    ASSERT_TRUE(five) << five.status().toString();
    payload.erase(payload.begin() + static_cast<std::ptrdiff_t>(presence - sizeof(double)));
    const EnvelopeFormat v4{{'R', 'H', 'Z', 'O', 'C', 'K', 'P', 'T'}, 4, "checkpoint"};
    auto four = World<2>::loadCheckpoint(sealEnvelope(v4, 2, payload));
    ASSERT_TRUE(four) << four.status().toString();
    for (const World<2>* old : {&*five, &*four}) {
        EXPECT_EQ(old->state().watchdog.springScale, bed.state().watchdog.energyScale);
        const auto& ps = old->state().particles;
        ASSERT_EQ(ps.size(), bed.state().particles.size());
        for (std::size_t k = 0; k < ps.size(); ++k) {
            EXPECT_EQ(ps.position[k], bed.state().particles.position[k]) << k;
            EXPECT_EQ(ps.velocity[k], bed.state().particles.velocity[k]) << k;
        }
        EXPECT_EQ(old->state().step, bed.state().step);
        auto again = World<2>::loadCheckpoint(old->saveCheckpoint());
        ASSERT_TRUE(again) << again.status().toString();
        EXPECT_EQ(again->stateHash(), old->stateHash());  // saved as version 7 and read back
    }
    // Older ones are refused by version.
    std::vector<std::byte> v3 = current;
    const std::uint32_t before = 3;
    std::memcpy(v3.data() + 8, &before, sizeof before);
    auto older = World<2>::loadCheckpoint(v3);
    ASSERT_FALSE(older);
    EXPECT_EQ(older.status().code(), StatusCode::kDataLoss);
    EXPECT_NE(older.status().message().find(
                  "checkpoint format version 3 is not supported (this build reads version 7)"),
              std::string::npos)
        << older.status().toString();
}

}  // namespace
}  // namespace rhizo
