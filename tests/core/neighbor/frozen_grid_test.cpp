// The frozen bodies' grid kept between neighbour builds (core/neighbor/frozen_grid.hpp): the
// build that bins only the live bodies and queries the kept grid finds exactly the pair list of
// the full search (same pairs, same order), before and after the live bodies move and grow; the
// kept frozen wall lists give the wall pairs of a full scan, for walls that moved a little or
// far; and a world with dormant soil and a servo wall runs the same at 1 and 2 threads and when
// restored from checkpoints (which start with no grid kept).

#include "core/neighbor/frozen_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/base/rng.hpp"
#include "core/neighbor/neighbor_grid.hpp"
#include "tests/core/dense_box.hpp"

namespace rhizo {
namespace {

/// A loose random cloud of `n` grains (radii 0.5–1 mm) in a box (2D 60 mm, 3D 35 mm), every third
/// one live, with four large bodies (3–4 mm, two of them frozen): as particles of a real world.
template <int D>
ParticleStore<D> cloud(int n) {
    WorldSpec<D> spec;
    spec.settings.timeStep = 1e-7;
    spec.materials.density = {2650.0};
    ContactParams c;
    c.normalStiffness = 1e4;
    c.shearStiffness = 4e3;
    spec.materials.contact = {c};
    Rng rng(11);
    for (int k = 0; k < n; ++k) {
        ParticleSpec<D> p;
        p.radius = k < 4 ? rng.uniform(3e-3, 4e-3) : rng.uniform(0.5e-3, 1e-3);
        for (int a = 0; a < D; ++a) p.position[a] = rng.uniform(0.0, D == 2 ? 0.06 : 0.035);
        p.motion = k % 3 == 0 || k == 1 ? Motion::kFree : Motion::kFrozen;
        spec.particles.push_back(p);
    }
    spec.settings.allowUnstableTimeStep = true;
    auto world = World<D>::create(spec);
    EXPECT_TRUE(world) << world.status().toString();
    return world->state().particles;
}

std::size_t frozenPairCount(const std::vector<IndexPair>& pairs, const Column<Motion>& motion) {
    std::size_t n = 0;
    for (const auto& [i, j] : pairs)
        n += motion[i] == Motion::kFrozen && motion[j] == Motion::kFrozen;
    return n;
}

template <int D>
void expectSamePairsAsTheFullSearch() {
    ParticleStore<D> ps = cloud<D>(D == 2 ? 3000 : 6000);
    Exec exec(2);
    const double skin = 0.3e-3;
    FrozenGrid<D> fg;
    EXPECT_FALSE(refreshFrozenGrid(fg, ps));  // built, not kept
    EXPECT_GT(fg.frozenCount(), ps.size() / 2);
    EXPECT_FALSE(fg.large.empty());
    std::vector<IndexPair> full, kept;
    Rng rng(3);
    for (int round = 0; round < 3; ++round) {
        SCOPED_TRACE("round " + std::to_string(round));
        findCandidatePairs(ps, skin, exec, full);
        findDormantCandidatePairs(fg, ps, skin, exec, kept);
        EXPECT_GT(full.size(), 1000u);
        EXPECT_EQ(frozenPairCount(full, ps.motion), 0u);
        EXPECT_EQ(kept, full);  // the same pairs in the same order
        // The live bodies move by up to a radius and a live large one grows: the grid is kept.
        for (std::int32_t p : fg.live) {
            for (int a = 0; a < D; ++a) ps.position[p][a] += rng.uniform(-1e-3, 1e-3);
        }
        ps.radius[1] *= 1.2;
        EXPECT_TRUE(refreshFrozenGrid(fg, ps));
    }
}

TEST(FrozenGrid, FindsThePairListOfTheFullSearch2D) { expectSamePairsAsTheFullSearch<2>(); }
TEST(FrozenGrid, FindsThePairListOfTheFullSearch3D) { expectSamePairsAsTheFullSearch<3>(); }

template <int D>
std::vector<IndexPair> allWallPairs(const ParticleStore<D>& ps, const WallStore<D>& walls,
                                    double skin) {
    std::vector<IndexPair> out;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        for (std::size_t k = 0; k < walls.size(); ++k) {
            const double dist = (ps.position[p] - walls.spec[k].point).dot(walls.spec[k].normal);
            if (dist < ps.radius[p] + skin)
                out.emplace_back(static_cast<std::int32_t>(p), static_cast<std::int32_t>(k));
        }
    }
    return out;
}

TEST(FrozenGrid, KeptWallListsGiveTheWallPairsOfAFullScanAsTheWallsMove) {
    const ParticleStore<2> ps = cloud<2>(3000);
    WallStore<2> walls;
    WallSpec<2> floor, side;
    floor.normal = Vec2(0.0, 1.0);
    side.point = Vec2(0.06, 0.0);
    side.normal = Vec2(-1.0, 0.0);
    walls.spec = {floor, side};
    FrozenGrid<2> fg;
    refreshFrozenGrid(fg, ps);
    const double skin = 0.3e-3;
    std::vector<IndexPair> kept;
    // Walls moving into the grains by 0.1 mm steps (within the kept lists' reach, then beyond).
    for (int move = 0; move < 40; ++move) {
        SCOPED_TRACE("move " + std::to_string(move));
        findDormantWallPairs(fg, ps, walls, skin, kept);
        const auto full = allWallPairs(ps, walls, skin);
        EXPECT_GT(full.size(), 20u);
        EXPECT_EQ(kept, full);
        walls.spec[0].point.y() += 1e-4;
        walls.spec[1].point.x() -= 0.7e-4;
    }
}

/// The dense box with a servo top wall and the soil outside a central column frozen.
template <int D>
World<D> dormantBox(int threads) {
    auto options = testing::standardBox<D>();
    options.servoTop = true;
    auto world = World<D>::create(testing::denseBox<D>(options), threads);
    EXPECT_TRUE(world) << world.status().toString();
    const auto& ps = world->state().particles;
    std::vector<ParticleId> far;
    const double middle = 0.5 * testing::denseBoxSize(options)[0];
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (std::abs(ps.position[p][0] - middle) > 0.25 * middle) far.push_back(ps.id[p]);
    }
    for (ParticleId id : far) {
        EXPECT_TRUE(world->setMotion(id, Motion::kFrozen, Vec<D>::Zero(), zeroSpin<D>()));
    }
    return std::move(*world);
}

template <int D>
void expectDormantRunsAlike() {
    constexpr std::int64_t kSteps = 1200, kChunk = 300;
    std::vector<std::uint64_t> reference;
    for (int variant = 0; variant < 3; ++variant) {
        SCOPED_TRACE("variant " + std::to_string(variant));  // 1 thread, 2 threads, resumed
        World<D> world = dormantBox<D>(variant == 1 ? 2 : 1);
        const std::int64_t rebuilds = world.state().rebuilds;
        std::vector<std::uint64_t> hashes;
        for (std::int64_t done = 0; done < kSteps; done += kChunk) {
            ASSERT_TRUE(world.run(kChunk));
            if (variant == 2) {
                auto restored = World<D>::loadCheckpoint(world.saveCheckpoint());
                ASSERT_TRUE(restored) << restored.status().toString();
                world = std::move(*restored);
            }
            hashes.push_back(world.stateHash());
        }
        EXPECT_GE(world.state().rebuilds - rebuilds, 10);
        const auto& motion = world.state().particles.motion;
        EXPECT_GT(std::count(motion.begin(), motion.end(), Motion::kFrozen),
                  static_cast<std::ptrdiff_t>(motion.size() / 3));
        if (reference.empty()) {
            reference = hashes;
        } else {
            EXPECT_EQ(hashes, reference);
        }
    }
}

TEST(FrozenGrid, DormantBoxRunsTheSameAtOneAndTwoThreadsAndResumed2D) {
    expectDormantRunsAlike<2>();
}
TEST(FrozenGrid, DormantBoxRunsTheSameAtOneAndTwoThreadsAndResumed3D) {
    expectDormantRunsAlike<3>();
}

}  // namespace
}  // namespace rhizo
