/// Results do not depend on the thread count, nor on the spatial re-sorts (DESIGN §1.4, §3).
///
/// The scene is the dense box of dense_box.hpp: ~3000 grains under gravity with rolling
/// resistance and a bonded chain, big enough that the pair and particle loops split into
/// several chunks on more than one thread, and busy enough that neighbour lists are rebuilt and
/// particles re-sorted many times during the run.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tests/core/dense_box.hpp"

namespace rhizo::testing {
namespace {

constexpr std::int64_t kSteps = 3000;
constexpr std::int64_t kChunk = 500;

template <int D>
bool anyRollingMoment(const WorldState<D>& w) {
    for (const auto& h : w.pairs.history) {
        if (spinNorm2(h.rollingMoment) > 0.0) return true;
    }
    return false;
}

template <int D>
void expectSameHashAtAnyThreadCount() {
    const WorldSpec<D> spec = denseBox<D>(standardBox<D>());
    std::vector<std::uint64_t> reference;
    for (int threads : {1, 2, 4}) {
        SCOPED_TRACE("threads = " + std::to_string(threads));
        auto world = World<D>::create(spec, threads);
        ASSERT_TRUE(world) << world.status().toString();
        const std::vector<ParticleId> idsAtStart(world->state().particles.id.begin(),
                                                 world->state().particles.id.end());
        const std::int64_t rebuildsAtStart = world->state().rebuilds;
        std::vector<std::uint64_t> hashes;
        for (std::int64_t done = 0; done < kSteps; done += kChunk) {
            const Status ran = world->run(kChunk);
            ASSERT_TRUE(ran) << ran.toString();
            hashes.push_back(world->stateHash());
        }
        const WorldState<D>& s = world->state();
        // The run exercised what it claims to: rebuilds, re-sorts, rolling, an intact chain.
        EXPECT_GE(s.rebuilds - rebuildsAtStart, 20);
        EXPECT_NE(std::vector<ParticleId>(s.particles.id.begin(), s.particles.id.end()),
                  idsAtStart);
        EXPECT_TRUE(anyRollingMoment(s));
        EXPECT_EQ(s.bonds.intactCount(), 5u);
        if (reference.empty()) {
            reference = hashes;
        } else {
            EXPECT_EQ(hashes, reference);  // every 500 steps, so a mismatch says when
        }
    }
}

TEST(Determinism, DenseBoxWithRollingAndBondsHashesTheSameOn1And2And4Threads2D) {
    expectSameHashAtAnyThreadCount<2>();
}

TEST(Determinism, DenseBoxWithRollingAndBondsHashesTheSameOn1And2And4Threads3D) {
    expectSameHashAtAnyThreadCount<3>();
}

/// A run that re-sorts at every rebuild and one that never re-sorts differ only in summation
/// order, so they agree to round-off. A pair whose (i, j) order flips in a re-sort must have its
/// history converted (3D shear force and rolling moment negated, 2D rolling moment negated):
/// a missing or wrong conversion puts an error of the size of the history itself into the
/// forces at once. The runs stop at 2000 steps, before chaos amplifies round-off past 1e-9.
template <int D>
void expectResortedRunMatchesUnsortedRun() {
    DenseBoxOptions<D> options = standardBox<D>();
    options.reorderEvery = 1;
    const WorldSpec<D> sortedSpec = denseBox<D>(options);
    options.reorderEvery = 0;
    const WorldSpec<D> unsortedSpec = denseBox<D>(options);
    auto sorted = World<D>::create(sortedSpec, 2);
    auto unsorted = World<D>::create(unsortedSpec, 2);
    ASSERT_TRUE(sorted) << sorted.status().toString();
    ASSERT_TRUE(unsorted) << unsorted.status().toString();
    const std::vector<ParticleId> idsAtStart(sorted->state().particles.id.begin(),
                                             sorted->state().particles.id.end());
    constexpr std::int64_t kCompareAt = 2000;
    Status ran = sorted->run(kCompareAt);
    ASSERT_TRUE(ran) << ran.toString();
    ran = unsorted->run(kCompareAt);
    ASSERT_TRUE(ran) << ran.toString();

    const auto& a = sorted->state().particles;
    const auto& b = unsorted->state().particles;
    ASSERT_EQ(a.size(), b.size());
    EXPECT_NE(std::vector<ParticleId>(a.id.begin(), a.id.end()), idsAtStart);
    EXPECT_EQ(std::vector<ParticleId>(b.id.begin(), b.id.end()), idsAtStart);
    EXPECT_TRUE(anyRollingMoment(sorted->state()));
    int mismatches = 0;
    for (ParticleId id = 0; id < static_cast<ParticleId>(a.size()); ++id) {
        const Vec<D>& xa = a.position[a.indexOf(id)];
        const Vec<D>& xb = b.position[b.indexOf(id)];
        const double relative = (xa - xb).norm() / xb.norm();  // |x| ≥ R_min: inside the box
        if (relative > 1e-9 && ++mismatches <= 5) {
            ADD_FAILURE() << "particle id " << id << ": relative position difference " << relative;
        }
    }
    EXPECT_EQ(mismatches, 0);
}

TEST(Determinism, ResortingRunMatchesUnsortedRunToRoundOff2D) {
    expectResortedRunMatchesUnsortedRun<2>();
}

TEST(Determinism, ResortingRunMatchesUnsortedRunToRoundOff3D) {
    expectResortedRunMatchesUnsortedRun<3>();
}

}  // namespace
}  // namespace rhizo::testing
