// Root growth in a prepared soil specimen (physics.md §6): a root grows through soil at the
// reference study's porosity 0.20 with the default watchdog, intact and at full size; the soil
// next to it carries more stress; a stiffer root keeps its heading better than a soft one.
//
// The specimen (0.06 m × 0.05 m, diameters 1.5–2.5 mm, ≈ 750 disks) is prepared once for the
// binary and copied through its checkpoint. Growth uses a surcharge equal to the stress the
// specimen's lid carries, so that the surface can heave. Elongation (0.1 m/s) and expansion
// (2e-5 per step) are faster than the defaults to keep the suite short; both stay below
// ~0.1 m/s of soil motion.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/observe/growth_response.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "tests/core/scenes/growth/root_below_lid.hpp"

namespace rhizo {
namespace {

const std::vector<std::byte>& specimenBytes() {
    static const std::vector<std::byte> bytes = [] {
        SpecimenSpec<2> spec = smallSpecimenSpec();
        spec.box = {0.06, 0.05};
        spec.threads = 2;
        auto result = prepareSpecimen(spec);
        EXPECT_TRUE(result) << result.status().toString();
        return result ? result->world.saveCheckpoint() : std::vector<std::byte>{};
    }();
    return bytes;
}

struct Grown {
    Status status;
    std::vector<RootTrajectory<2>> roots;
    std::size_t bondBreaks = 0;
    std::vector<RegionResponse> response;  ///< bands [1.5r, 2.5r), [2r, 4r), ≥ 0.02 m
};

/// Grows one root of `diameter` [m] and bond modulus [Pa] down from near the top of the
/// specimen; measures the response after 20,000 steps of relaxation.
Grown grow(double diameter, double modulus, double length) {
    Grown out;
    auto world = World<2>::loadCheckpoint(specimenBytes(), 2);
    EXPECT_TRUE(world) << world.status().toString();
    if (!world) return out;
    EXPECT_TRUE(world->step());  // contact forces for the "before" snapshot
    const AxisBox<2> box = wallBox(world->state());
    const std::vector<std::uint8_t> soil(world->state().materials.count(), 1);
    const SoilSnapshot<2> before = takeSoilSnapshot(world->state(), soil);
    GrowthSpec<2> g = test::rootBelowLid(world->state(), diameter, length, 0.001);
    g.roots[0].material.bond.modulus = modulus;
    g.roots[0].expansion.maxStrainPerStep = 2e-5;
    auto grower = GrowthRun<2>::start(*world, g);
    EXPECT_TRUE(grower) << grower.status().toString();
    if (!grower) return out;
    out.status = grower->growAll(*world);
    if (out.status) out.status = world->run(20'000);
    out.roots = grower->trajectories(*world);
    out.bondBreaks = world->state().bonds.breaks.size();
    std::vector<std::uint8_t> soilAfter(world->state().materials.count(), 0);
    soilAfter[0] = 1;
    const SoilSnapshot<2> after = takeSoilSnapshot(world->state(), soilAfter);
    AxisBox<2> inner = box;
    inner.lo += Vec2::Constant(0.004);
    inner.hi -= Vec2::Constant(0.004);
    const double rr = 0.5 * diameter;
    out.response =
        measureGrowthResponse<2>(before, after, {out.roots[0].positions}, inner,
                                 {{1.5 * rr, 2.5 * rr}, {2 * rr, 4 * rr}, {0.02, 1.0}}, 2e-4);
    return out;
}

TEST(RootGrowthInSoil, GrowsIntactToFullSizeAndStressesTheSoilNextToIt) {
    const double diameter = 0.006;
    const Grown g = grow(diameter, 100e6, 0.02);
    ASSERT_TRUE(g.status) << g.status.toString();  // default watchdog: no blow-up
    ASSERT_EQ(g.roots.size(), 1u);
    const RootTrajectory<2>& t = g.roots[0];
    EXPECT_NEAR(t.length, 0.02, 0.6 * 0.6 * diameter);  // to within about half a segment
    EXPECT_EQ(g.bondBreaks, 0u);
    for (std::size_t k = 0; k < t.radii.size(); ++k) {  // every node at its full radius
        EXPECT_NEAR(t.radii[k], 0.5 * diameter, 1e-3 * diameter) << "node " << k;
    }
    // The soil next to the root carries more stress than before growth. (In a box this small
    // the whole specimen responds, so there is no far-field control here; rhizo-grow-in-specimen
    // measures one on the 0.1 m box.)
    EXPECT_GT(g.response[0].stressIncreaseRatio, 1.1);
    EXPECT_GT(g.response[1].stressIncreaseRatio, 1.1);
}

TEST(RootGrowthInSoil, StifferRootIsStraighter) {
    // Issue 15, test 6: a 100x modulus ratio gives a visible gap, not only an order. The bending
    // cost β_b ∝ Ē* is 100x larger for the stiff root; the soil's pull on the soft one is the
    // same, so the soft root's excess length over its chord is at least twice the stiff one's.
    const Grown stiff = grow(0.004, 300e6, 0.025);
    const Grown soft = grow(0.004, 3e6, 0.025);
    ASSERT_TRUE(stiff.status) << stiff.status.toString();
    ASSERT_TRUE(soft.status) << soft.status.toString();
    RecordProperty("stiffTortuosity", std::to_string(stiff.roots[0].tortuosity));
    RecordProperty("softTortuosity", std::to_string(soft.roots[0].tortuosity));
    EXPECT_GE(soft.roots[0].tortuosity - 1.0, 2.0 * (stiff.roots[0].tortuosity - 1.0));
    EXPECT_GT(soft.roots[0].tortuosity, 1.0 + 1e-3);  // and the soft one did turn
}

TEST(RootGrowthInSoil, RepeatedCheckpointsResumeBitForBitAtAnyThreadCount) {
    // Growth in the specimen, with the surface servo, taken apart into 6 slices of 15,000 steps,
    // each slice resumed from the checkpoint of the one before, alternately on 1 and 2 threads.
    auto makeGrowth = [](World<2>& world) {
        const AxisBox<2> box = wallBox(world.state());
        GrowthSpec<2> g;
        RootSpec<2> r;
        r.seed = {0.5 * (box.lo.x() + box.hi.x()) + 0.001, box.hi.y() - 0.004};
        r.direction = {0.0, -1.0};
        r.diameter = 0.006;
        r.segmentLength = 0.0036;
        r.totalLength = 0.02;
        r.elongationRate = 0.1;
        r.expansion.maxStrainPerStep = 4e-5;
        g.roots = {r};
        g.surcharge = 3000.0;
        return GrowthRun<2>::start(world, g);
    };
    auto world = World<2>::loadCheckpoint(specimenBytes(), 2);
    ASSERT_TRUE(world) << world.status().toString();
    auto grower = makeGrowth(*world);
    ASSERT_TRUE(grower) << grower.status().toString();
    std::vector<std::byte> worldBytes = world->saveCheckpoint();
    std::vector<std::byte> growerBytes = grower->save();
    ASSERT_TRUE(grower->advance(*world, 90'000));
    for (int slice = 0; slice < 6; ++slice) {
        auto w = World<2>::loadCheckpoint(worldBytes, 1 + slice % 2);
        ASSERT_TRUE(w) << w.status().toString();
        auto gr = GrowthRun<2>::load(growerBytes);
        ASSERT_TRUE(gr) << gr.status().toString();
        ASSERT_TRUE(gr->advance(*w, 15'000));
        worldBytes = w->saveCheckpoint();
        growerBytes = gr->save();
        if (slice == 5) {
            EXPECT_EQ(w->state().step, world->state().step);
            EXPECT_EQ(w->stateHash(), world->stateHash());
            EXPECT_EQ(gr->trajectories(*w)[0].nodes.size(),
                      grower->trajectories(*world)[0].nodes.size());
        }
    }
    // The slices saw growth: the first node expanded and the tip advanced over 1 mm into the soil.
    EXPECT_GT(grower->trajectories(*world)[0].length, 0.001);
}

}  // namespace
}  // namespace rhizo
