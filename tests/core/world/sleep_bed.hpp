#pragma once
/// The settled bed the sleeping tests share (sleep_test.cpp, kept_contacts_test.cpp): a 16 × 6
/// jittered lattice of disks (R_max 1 mm) in a box, settled once per test binary, and helpers.

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "core/world/world.hpp"
#include "tests/core/dense_box.hpp"

namespace rhizo::testing::sleep_bed {

constexpr double kRadius = 1e-3;  // R_max [m]
constexpr int kColumns = 16;
constexpr int kRows = 6;  // a taller lattice of these grains keeps collapsing for 40k+ steps

inline DenseBoxOptions<2> bedOptions() {
    DenseBoxOptions<2> o;
    o.perAxis = {kColumns, kRows};
    o.radius = kRadius;
    o.initialSpeed = 0.0;
    o.chainLength = 0;
    return o;
}

/// The bed settled: 30,000 steps with Cundall damping 0.7, then 2000 without (checkpoint bytes);
/// its grains are then at rest to ~1e-13 m/s.
inline const std::vector<std::byte>& settledBed() {
    static const std::vector<std::byte> bytes = [] {
        auto world = World<2>::create(denseBox(bedOptions()));
        EXPECT_TRUE(world) << world.status().toString();
        EXPECT_TRUE(world->setLocalDamping(0.7));
        EXPECT_TRUE(world->run(30'000));
        EXPECT_TRUE(world->setLocalDamping(0.0));
        EXPECT_TRUE(world->run(2000));
        return world->saveCheckpoint();
    }();
    return bytes;
}

inline World<2> loadBed(int threads = 1) {
    auto world = World<2>::loadCheckpoint(settledBed(), threads);
    EXPECT_TRUE(world) << world.status().toString();
    return std::move(*world);
}

inline SleepSettings sleepOn(double rootMargin = 0.0) {
    SleepSettings s;
    s.enabled = true;
    s.checkEvery = 100;
    s.calmChecks = 3;
    s.rootMargin = rootMargin;
    return s;
}

inline bool asleep(const World<2>& world, ParticleId id) {
    const auto& s = world.state().sleep;
    return static_cast<std::size_t>(id) < s.asleep.size() && s.asleep[id] != 0 &&
           world.state().particles.motion[world.indexOf(id)] == Motion::kFrozen;
}

inline std::size_t freeGrains(const World<2>& world) {
    std::size_t n = 0;
    for (Motion m : world.state().particles.motion) n += m == Motion::kFree;
    return n;
}

/// The dense index of the grain nearest the top centre of the bed.
inline std::size_t topCentre(const World<2>& world) {
    const auto& ps = world.state().particles;
    const Vec2 top(kColumns / 2 * 2.1 * kRadius, kRows * 2.1 * kRadius);
    std::size_t best = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if ((ps.position[p] - top).norm() < (ps.position[best] - top).norm()) best = p;
    }
    return best;
}

}  // namespace rhizo::testing::sleep_bed
