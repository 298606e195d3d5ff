// Dormant soil (core/scenes/specimen/dormant_soil.hpp, Motion::kFrozen): frozen bodies stay exactly where
// they are, the contacts among them are not listed, and a free body still rests on them; waking
// one lists its contacts again; freezing the far part of a settled specimen leaves the near
// part's forces as they were, and the run stays deterministic and resumable.

#include "core/scenes/specimen/dormant_soil.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "tests/core/rooted_soil.hpp"
#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

using test::kGravity;

constexpr double kRadius = 1e-3;  // [m]

/// Two frozen disks on the x axis whose rims overlap by 1 µm, and a free one dropped onto the
/// pair from just above, under gravity with Cundall damping (it comes to rest).
WorldSpec<2> restingOnTwoFrozen() {
    WorldSpec<2> spec =
        test::oneMaterialSpec<2>(2500.0, test::springContact(1e5, 1e5 / 3.5, 0.5), 1e-6);
    spec.settings.gravity = Vec2(0.0, -kGravity);
    spec.settings.localDamping = 0.5;
    ParticleSpec<2> a, b, c;
    a.radius = b.radius = c.radius = kRadius;
    a.position = {-kRadius + 0.5e-6, 0.0};
    b.position = {kRadius - 0.5e-6, 0.0};
    a.motion = b.motion = Motion::kFrozen;
    c.position = {0.0, 2.0 * kRadius};  // 0.27 R above touching both
    spec.particles = {a, b, c};
    return spec;
}

std::size_t frozenPairs(const WorldState<2>& w) {
    std::size_t n = 0;
    const auto& ps = w.particles;
    for (std::size_t c = 0; c < w.pairs.size(); ++c) {
        n += ps.motion[w.pairs.i[c]] == Motion::kFrozen &&
             ps.motion[w.pairs.j[c]] == Motion::kFrozen && w.pairs.bond[c] < 0;
    }
    return n;
}

TEST(DormantSoil, FrozenBodiesStayPutListNoPairAmongThemselvesAndCarryAFreeOne) {
    auto world = World<2>::create(restingOnTwoFrozen());
    ASSERT_TRUE(world) << world.status().toString();
    const Vec2 a0 = world->state().particles.position[world->indexOf(0)];
    const Vec2 b0 = world->state().particles.position[world->indexOf(1)];
    ASSERT_TRUE(world->run(100'000));
    const auto& ps = world->state().particles;
    EXPECT_EQ(frozenCount(world->state()), 2u);
    EXPECT_EQ(frozenPairs(world->state()), 0u);     // the overlapping frozen pair is not listed
    EXPECT_EQ(ps.position[world->indexOf(0)], a0);  // bitwise where they were
    EXPECT_EQ(ps.position[world->indexOf(1)], b0);
    EXPECT_EQ(ps.velocity[world->indexOf(0)], Vec2::Zero());
    // The free disk rests in the notch: centre at √((2R)² − R²) = √3 R above the axis, less
    // the contacts' compression (weight / (2 cos 30° k_n) ≈ 3e-7 m) — and its contact forces
    // carry its weight.
    const std::int32_t c = world->indexOf(2);
    EXPECT_NEAR(ps.position[c].x(), 0.0, 1e-9);
    EXPECT_NEAR(ps.position[c].y(), std::sqrt(3.0) * kRadius, 1e-6);
    const double weight = ps.mass[c] * kGravity;
    EXPECT_NEAR(ps.force[c].y(), weight, 1e-4 * weight);
}

TEST(DormantSoil, WakingAFrozenBodyListsItsContactsAgain) {
    // A large frozen disk (3 R: searched through the neighbour grid's large-body path) and a
    // small frozen one overlapping it by 1 µm; two free disks far off set the grid's size.
    WorldSpec<2> spec = restingOnTwoFrozen();
    spec.settings.gravity = Vec2::Zero();
    spec.particles[0].radius = 3.0 * kRadius;
    spec.particles[0].position = {-3.0 * kRadius + 0.5e-6, 0.0};
    spec.particles[2].position = {0.05, 0.0};
    spec.particles.push_back(spec.particles[2]);
    spec.particles[3].position = {0.06, 0.0};
    auto world = World<2>::create(spec);
    ASSERT_TRUE(world) << world.status().toString();
    ASSERT_TRUE(world->run(10));
    EXPECT_EQ(world->state().pairs.size(), 0u);
    ASSERT_TRUE(world->setMotion(1, Motion::kFree, Vec2::Zero(), 0.0));
    ASSERT_TRUE(world->run(1000));
    ASSERT_EQ(world->state().pairs.size(), 1u);
    // The 1 µm overlap pushed the woken disk away (+x), the frozen one stayed.
    EXPECT_GT(world->state().particles.velocity[world->indexOf(1)].x(), 0.0);
    EXPECT_EQ(world->state().particles.velocity[world->indexOf(0)], Vec2::Zero());
}

/// The tiny 10 kPa specimen's soil, with everything outside its central 20 mm × 20 mm frozen.
const AxisBox<2> kCentre{Vec2(0.01, 0.01), Vec2(0.03, 0.03)};

TEST(DormantSoil, FreezingTheFarSoilLeavesTheForcesOnTheActiveSoilAsTheyWere) {
    const auto& bytes = test::tinySoilCheckpoint();
    auto full = World<2>::loadCheckpoint(bytes);
    auto part = World<2>::loadCheckpoint(bytes);
    ASSERT_TRUE(full && part);
    auto frozen = freezeOutside(*part, kCentre);
    ASSERT_TRUE(frozen) << frozen.status().toString();
    std::size_t outside = 0;
    const auto& ps = part->state().particles;
    auto inside = [&](std::size_t p) {
        const Vec2& x = ps.position[p];
        return x.x() >= 0.01 && x.x() < 0.03 && x.y() >= 0.01 && x.y() < 0.03;
    };
    for (std::size_t p = 0; p < ps.size(); ++p) outside += !inside(p);
    EXPECT_EQ(*frozen, outside);
    EXPECT_GT(outside, ps.size() / 2);
    // Both lists rebuilt at this step, from the same positions (setMotion marks them stale).
    const ParticleId first = full->state().particles.id[0];
    ASSERT_TRUE(full->setMotion(first, Motion::kFree, Vec2::Zero(), 0.0));
    ASSERT_TRUE(full->step());
    ASSERT_TRUE(part->step());
    EXPECT_EQ(frozenPairs(part->state()), 0u);
    EXPECT_LT(part->state().pairs.size(), full->state().pairs.size() / 2);
    // The per-body passes visit the free grains and no frozen one without a pair to compute:
    // the frozen ones sit after the free ones, and the rest hold no force.
    const ActiveSet& set = part->state().active;
    EXPECT_EQ(set.count(), ps.size() - outside);
    EXPECT_EQ(set.runBegin, std::vector<std::int32_t>{0});
    EXPECT_EQ(full->state().active.count(), ps.size());
    for (std::size_t p = set.count(); p < ps.size(); ++p) {
        EXPECT_EQ(ps.motion[p], Motion::kFrozen);
        EXPECT_EQ(ps.force[p], Vec2::Zero()) << "frozen particle " << ps.id[p];
    }
    // The contacts between active grains carry bitwise the same forces; those between an active
    // and a frozen grain differ by their dashpots alone (the frozen grain's velocity is now 0;
    // the tiny specimen's fastest grain moves at ≈ 0.03 m/s).
    std::map<std::pair<ParticleId, ParticleId>, Vec2> before;
    const auto& fs = full->state();
    for (std::size_t c = 0; c < fs.pairs.size(); ++c) {
        const ParticleId i = fs.particles.id[fs.pairs.i[c]], j = fs.particles.id[fs.pairs.j[c]];
        before[{std::min(i, j), std::max(i, j)}] =
            i < j ? fs.pairs.forceOnJ[c] : -fs.pairs.forceOnJ[c];
    }
    double meanForce = 0.0, maxMixedChange = 0.0;
    std::size_t activePairs = 0, mixedPairs = 0;
    const auto& pl = part->state().pairs;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const ParticleId i = ps.id[pl.i[c]], j = ps.id[pl.j[c]];
        const Vec2 f = i < j ? pl.forceOnJ[c] : -pl.forceOnJ[c];
        const Vec2& f0 = before.at({std::min(i, j), std::max(i, j)});
        const bool mixed =
            ps.motion[pl.i[c]] == Motion::kFrozen || ps.motion[pl.j[c]] == Motion::kFrozen;
        if (mixed) {
            maxMixedChange = std::fmax(maxMixedChange, (f - f0).norm());
            ++mixedPairs;
        } else {
            EXPECT_EQ(f, f0) << "pair " << i << "-" << j;
            meanForce += f0.norm();
            ++activePairs;
        }
    }
    ASSERT_GT(activePairs, 100u);
    ASSERT_GT(mixedPairs, 20u);
    // Nothing an active grain touches is missing: every pair of the full run with a free body
    // in it is listed (the frozen bodies do not search; their free neighbours find them).
    std::size_t withFree = 0;
    for (std::size_t c = 0; c < fs.pairs.size(); ++c) {
        const ParticleId i = fs.particles.id[fs.pairs.i[c]], j = fs.particles.id[fs.pairs.j[c]];
        withFree +=
            ps.motion[ps.indexOf(i)] == Motion::kFree || ps.motion[ps.indexOf(j)] == Motion::kFree;
    }
    EXPECT_EQ(withFree, activePairs + mixedPairs);
    meanForce /= static_cast<double>(activePairs);
    EXPECT_LT(maxMixedChange, 0.02 * meanForce) << "mean contact force " << meanForce << " N/m";
}

TEST(DormantSoil, FrozenSoilRunsTheSameAtOneAndTwoThreadsAndResumesBitForBit) {
    const auto& bytes = test::tinySoilCheckpoint();
    auto one = World<2>::loadCheckpoint(bytes, 1);
    auto two = World<2>::loadCheckpoint(bytes, 2);
    ASSERT_TRUE(one && two);
    ASSERT_TRUE(freezeOutside(*one, kCentre));
    ASSERT_TRUE(freezeOutside(*two, kCentre));
    // A disturbance: the grain nearest the centre pushed at 0.05 m/s for a while.
    const auto& ps = one->state().particles;
    std::size_t nearest = 0;
    for (std::size_t p = 1; p < ps.size(); ++p) {
        if ((ps.position[p] - Vec2(0.02, 0.02)).norm() <
            (ps.position[nearest] - Vec2(0.02, 0.02)).norm())
            nearest = p;
    }
    const ParticleId pushed = ps.id[nearest];
    std::vector<Vec2> before(ps.indexOfId.size());  // by id: the store re-sorts
    for (std::size_t p = 0; p < ps.size(); ++p) before[ps.id[p]] = ps.position[p];
    for (World<2>* w : {&*one, &*two}) {
        ASSERT_TRUE(w->setMotion(pushed, Motion::kPrescribed, Vec2(0.05, 0.0), 0.0));
        ASSERT_TRUE(w->run(2'000));
    }
    const std::vector<std::byte> mid = one->saveCheckpoint();
    ASSERT_TRUE(one->run(2'000));
    ASSERT_TRUE(two->run(2'000));
    EXPECT_EQ(one->stateHash(), two->stateHash());
    auto resumed = World<2>::loadCheckpoint(mid, 2);
    ASSERT_TRUE(resumed) << resumed.status().toString();
    ASSERT_TRUE(resumed->run(2'000));
    EXPECT_EQ(resumed->stateHash(), one->stateHash());
    // The frozen grains did not move at all; some active ones did.
    const auto& after = one->state().particles;
    double moved = 0.0;
    for (std::size_t p = 0; p < after.size(); ++p) {
        const Vec2& x0 = before[after.id[p]];
        if (after.motion[p] == Motion::kFrozen) {
            EXPECT_EQ(after.position[p], x0) << "frozen particle " << after.id[p];
        } else if (after.id[p] != pushed) {
            moved = std::fmax(moved, (after.position[p] - x0).norm());
        }
    }
    EXPECT_GT(moved, 1e-6);
}

TEST(DormantSoil, WakingABoxFreesExactlyItsFrozenGrainsAtRestAndListsTheirContacts) {
    auto world = World<2>::loadCheckpoint(test::tinySoilCheckpoint());
    ASSERT_TRUE(world);
    auto frozen = freezeOutside(*world, kCentre);
    ASSERT_TRUE(frozen) << frozen.status().toString();
    ASSERT_TRUE(world->step());
    const AxisBox<2> wider{Vec2(0.005, 0.005), Vec2(0.035, 0.035)};  // kCentre + 5 mm
    const auto& ps = world->state().particles;
    std::size_t expected = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const Vec2& x = ps.position[p];
        expected += ps.motion[p] == Motion::kFrozen && x.x() >= 0.005 && x.x() < 0.035 &&
                    x.y() >= 0.005 && x.y() < 0.035;
    }
    ASSERT_GT(expected, 10u);
    auto woken = wakeInside(*world, wider);
    ASSERT_TRUE(woken) << woken.status().toString();
    EXPECT_EQ(*woken, expected);
    EXPECT_EQ(frozenCount(world->state()), *frozen - expected);
    ASSERT_TRUE(world->step());
    // The woken grains are in the active set and touch each other again; none is frozen.
    EXPECT_EQ(world->state().active.count(), ps.size() - frozenCount(world->state()));
    EXPECT_EQ(frozenPairs(world->state()), 0u);
    std::size_t amongWoken = 0;
    const auto& pl = world->state().pairs;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        auto outsideCentre = [&](std::int32_t p) {
            const Vec2& x = ps.position[p];
            return !(x.x() >= 0.01 && x.x() < 0.03 && x.y() >= 0.01 && x.y() < 0.03);
        };
        amongWoken += ps.motion[pl.i[c]] == Motion::kFree && ps.motion[pl.j[c]] == Motion::kFree &&
                      outsideCentre(pl.i[c]) && outsideCentre(pl.j[c]);
    }
    EXPECT_GT(amongWoken, expected / 2);
    auto flat = wakeInside(*world, AxisBox<2>{Vec2(0.03, 0.01), Vec2(0.01, 0.03)});
    ASSERT_FALSE(flat);
    EXPECT_NE(flat.status().message().find("wake box: lo[0]"), std::string::npos);
}

TEST(DormantSoil, BadActiveBoxesAndMovingFrozenBodiesAreRefused) {
    auto world = World<2>::loadCheckpoint(test::tinySoilCheckpoint());
    ASSERT_TRUE(world);
    auto flat = freezeOutside(*world, AxisBox<2>{Vec2(0.01, 0.02), Vec2(0.03, 0.02)});
    ASSERT_FALSE(flat);
    EXPECT_NE(flat.status().message().find("active box"), std::string::npos);
    auto noMaterial = freezeOutside(*world, kCentre, 7);
    ASSERT_FALSE(noMaterial);
    EXPECT_NE(noMaterial.status().message().find("soil material 7"), std::string::npos);
    EXPECT_FALSE(world->setMotion(0, Motion::kFrozen, Vec2(0.1, 0.0), 0.0));
    WorldSpec<2> spec = restingOnTwoFrozen();
    spec.particles[0].velocity = Vec2(0.0, 0.1);
    auto moving = World<2>::create(spec);
    ASSERT_FALSE(moving);
    EXPECT_NE(moving.status().message().find("particles[0].velocity"), std::string::npos)
        << moving.status().toString();
}

}  // namespace
}  // namespace rhizo
