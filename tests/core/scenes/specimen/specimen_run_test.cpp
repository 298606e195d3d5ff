// SpecimenRun (core/scenes/specimen/specimen.hpp): the preparation in the scene-driver shape of
// core/scenes/scene_run.hpp. Advanced in slices of any size it ends bitwise as prepareSpecimen
// (state hash, steps, porosity), for the radius expansion and the layered deposition; saved
// between two slices and loaded (at another thread count) it continues bit for bit; a step
// budget is met in whole control intervals; another world or a damaged buffer is refused.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/scenes/scene_run.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {
namespace {

/// ≈ 150 disks of 1.5–2.5 mm at porosity 0.22 (as specimen_resume_test.cpp).
SpecimenSpec<2> smallSpec(int threads = 1) {
    SpecimenSpec<2> spec = smallSpecimenSpec();
    spec.box = Vec2(0.025, 0.025);
    spec.porosity = 0.22;
    spec.seed = 3;
    spec.threads = threads;
    return spec;
}

/// Runs to the end in slices of `slice` steps; the number of advance calls in `calls`.
Status runToEnd(SpecimenRun<2>& run, std::int64_t slice, int* calls = nullptr) {
    while (!run.finished()) {
        if (Status s = run.advance(run.world(), slice); !s) return s;
        if (calls != nullptr) ++*calls;
    }
    return Status::ok();
}

void expectSame(const SpecimenResult<2>& whole, const SpecimenRun<2>& run) {
    const SpecimenSummary<2> r = run.result();
    EXPECT_EQ(run.world().stateHash(), whole.world.stateHash());
    EXPECT_EQ(r.steps, whole.steps);
    EXPECT_EQ(r.porosity, whole.porosity);
    EXPECT_EQ(r.coordination, whole.coordination);
    EXPECT_EQ(r.preparationFriction, whole.preparationFriction);
}

TEST(SpecimenRun, SlicesOfAnySizeEndAsPrepareSpecimen) {
    const SpecimenSpec<2> spec = smallSpec();
    auto whole = prepareSpecimen(spec);
    ASSERT_TRUE(whole) << whole.status().toString();
    for (std::int64_t slice : {1, 137, 100'000}) {
        auto run = SpecimenRun<2>::start(spec);
        ASSERT_TRUE(run) << run.status().toString();
        int calls = 0;
        ASSERT_TRUE(runToEnd(*run, slice, &calls));
        expectSame(*whole, *run);
        // Whole intervals of 50 steps: at least ⌈steps / max(slice, 50)⌉ calls, one if the
        // budget exceeds the preparation.
        if (slice == 100'000) {
            EXPECT_EQ(calls, 1);
        }
        if (slice == 1) {
            EXPECT_EQ(calls, whole->steps / kSpecimenControlSteps);
        }
    }
}

TEST(SpecimenRun, ALayeredDepositionInSlicesEndsAsPrepareSpecimen) {
    SpecimenSpec<2> spec = smallSpecimenSpec();  // as specimen_methods_test.cpp
    spec.box = Vec2(0.04, 0.04);
    spec.method = PreparationMethod::kLayeredDeposition;
    spec.porosity = 0.26;
    auto whole = prepareSpecimen(spec);
    ASSERT_TRUE(whole) << whole.status().toString();
    auto run = SpecimenRun<2>::start(spec);
    ASSERT_TRUE(run) << run.status().toString();
    // A deposition not yet run restarts from its spec: the run is loaded from its first save,
    // then advanced in slices.
    auto loaded = SpecimenRun<2>::load(run->save());
    ASSERT_TRUE(loaded) << loaded.status().toString();
    ASSERT_TRUE(runToEnd(*loaded, 200));
    expectSame(*whole, *loaded);
}

TEST(SpecimenRun, SavedBetweenSlicesAndLoadedItContinuesBitForBit) {
    const SpecimenSpec<2> spec = smallSpec();
    auto whole = prepareSpecimen(spec);
    ASSERT_TRUE(whole) << whole.status().toString();
    auto run = SpecimenRun<2>::start(spec);
    ASSERT_TRUE(run) << run.status().toString();
    std::vector<std::vector<std::byte>> saved;
    saved.push_back(run->save());  // before the first interval
    while (!run->finished()) {
        ASSERT_TRUE(run->advance(run->world(), 700));
        saved.push_back(run->save());
    }
    ASSERT_GE(saved.size(), 4u);
    for (std::size_t k : {std::size_t{0}, saved.size() / 2, saved.size() - 1}) {
        auto loaded = SpecimenRun<2>::load(saved[k], {}, 2);
        ASSERT_TRUE(loaded) << loaded.status().toString();
        ASSERT_TRUE(runToEnd(*loaded, 300));
        EXPECT_EQ(loaded->world().stateHash(), whole->world.stateHash()) << "from save " << k;
        EXPECT_EQ(loaded->result().steps, whole->steps);
    }
    auto bad = saved[1];
    bad[bad.size() / 2] ^= std::byte{0x5a};
    EXPECT_EQ(SpecimenRun<2>::load(bad).status().code(), StatusCode::kDataLoss);
    EXPECT_EQ(SpecimenRun<2>::load(std::span(saved[1]).first(40)).status().code(),
              StatusCode::kDataLoss);
}

TEST(SpecimenRun, AdvanceDrivesOnlyItsOwnWorld) {
    auto run = SpecimenRun<2>::start(smallSpec());
    ASSERT_TRUE(run) << run.status().toString();
    auto other = SpecimenRun<2>::start(smallSpec());
    ASSERT_TRUE(other) << other.status().toString();
    const std::int64_t step = run->world().state().step;
    const Status refused = run->advance(other->world(), 100);
    EXPECT_EQ(refused.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(run->world().state().step, step);
    EXPECT_EQ(other->world().state().step, step);
}

static_assert(SceneRun<SpecimenRun<2>, 2>);

}  // namespace
}  // namespace rhizo
