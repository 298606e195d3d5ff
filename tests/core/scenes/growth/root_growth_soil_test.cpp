// Root growth in a prepared soil specimen (physics.md §6): a root grows through soil at the
// reference study's porosity 0.20 with the default watchdog, intact and at full size; the stress
// it leaves in the specimen is what its anchored base holds; a stiffer root keeps its heading
// better than a soft one.
//
// The specimen (0.06 m × 0.05 m, diameters 1.5–2.5 mm, ≈ 750 disks) is prepared once for the
// binary and copied through its checkpoint. Growth uses a surcharge equal to the stress the
// specimen's lid carries, so that the surface can heave. Elongation (0.1 m/s) and expansion
// (2e-5 per step) are faster than the defaults to keep the suite short; both stay below
// ~0.1 m/s of soil motion.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/observe/energy.hpp"
#include "core/observe/growth_response.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "core/walls/lid.hpp"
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
    bool settled = false;                  ///< at rest when `response` was measured
    double chainCompression = 0.0;         ///< mean compressive force of the root's bonds [N/m]
    std::vector<RegionResponse> released;  ///< the same bands after the base is let go
    bool releasedSettled = false;
    double lidAndWeight = 0.0;  ///< lid force + weight of the free bodies [N/m], at rest
    double anchorPush = 0.0;    ///< bottom wall's force − lid force − weight [N/m], anchored
    double releasedPush = 0.0;  ///< the same, with the base let go
};

/// The bottom wall's force less the lid's and the weight of every free body [N/m]: at rest in a
/// box with frictionless walls, the downward push of whatever else holds the bodies (the anchored
/// base of a root). Also returns the lid force + weight in `scale`.
double extraPush(const WorldState<2>& w, double& scale) {
    const std::size_t lid = *lidWall(w.walls);
    double bottom = 0.0;
    for (std::size_t k = 0; k < w.walls.size(); ++k) {
        if (w.walls.spec[k].normal.y() > 0.5) bottom = -w.walls.force[k].y();
    }
    double weight = 0.0;
    const auto& ps = w.particles;
    for (std::size_t i = 0; i < ps.position.size(); ++i) {
        if (ps.motion[i] == Motion::kFree) weight -= ps.mass[i] * w.settings.gravity.y();
    }
    scale = w.walls.force[lid].y() + weight;
    return bottom - scale;
}

/// Runs `world` until it is at rest, at least 20,000 steps and at most 100,000: the kinetic
/// energy below 1e-3 of the contacts' elastic energy and the lid's force within 2 % of the
/// surcharge it holds. A fixed window can end in a slip event: one that released a stiff root's
/// locked-in force 8,000 steps after growth still had 80 times the resting kinetic energy and the
/// lid at 70 % of its target 20,000 steps after growth, and the stresses 22 % below their rest.
bool settle(World<2>& world, double lidTarget) {
    const std::size_t lid = *lidWall(world.state().walls);
    for (int chunk = 0; chunk < 50; ++chunk) {
        if (!world.run(2'000)) return false;
        if (chunk < 9) continue;
        const EnergyReport e = world.energy();
        const double lidForce = std::fabs(world.state().walls.force[lid].y());
        if (e.kinetic < 1e-3 * e.contactElastic &&
            std::fabs(lidForce - lidTarget) < 0.02 * lidTarget)
            return true;
    }
    return false;
}

/// Grows one root of `diameter` [m] and bond modulus [Pa] down from near the top of the
/// specimen; measures the response at rest after growth, and with `release` once more at rest
/// after its anchored base has been let go.
Grown grow(double diameter, double modulus, double length, bool release = false) {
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
    const double lidTarget = g.surcharge * (box.hi.x() - box.lo.x());  // [N/m]
    auto grower = GrowthRun<2>::start(*world, g);
    EXPECT_TRUE(grower) << grower.status().toString();
    if (!grower) return out;
    out.status = grower->growAll(*world);
    if (out.status) out.settled = settle(*world, lidTarget);
    out.roots = grower->trajectories(*world);
    out.bondBreaks = world->state().bonds.breaks.size();
    AxisBox<2> inner = box;
    inner.lo += Vec2::Constant(0.004);
    inner.hi -= Vec2::Constant(0.004);
    const double rr = 0.5 * diameter;
    auto respond = [&] {
        std::vector<std::uint8_t> soilAfter(world->state().materials.count(), 0);
        soilAfter[0] = 1;
        const SoilSnapshot<2> after = takeSoilSnapshot(world->state(), soilAfter);
        return measureGrowthResponse<2>(before, after, {out.roots[0].positions}, inner,
                                        {{1.5 * rr, 2.5 * rr}, {2 * rr, 4 * rr}, {0.02, 1.0}},
                                        2e-4);
    };
    out.response = respond();
    out.anchorPush = extraPush(world->state(), out.lidAndWeight);
    const auto& bonds = world->state().bonds;
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        out.chainCompression -= bonds.history[b].normalForce / static_cast<double>(bonds.size());
    }
    if (release && out.status) {
        EXPECT_TRUE(
            world->setMotion(out.roots[0].nodes[0], Motion::kFree, Vec2::Zero(), zeroSpin<2>()));
        out.releasedSettled = settle(*world, lidTarget);
        out.released = respond();
        double scale = 0.0;
        out.releasedPush = extraPush(world->state(), scale);
    }
    return out;
}

TEST(RootGrowthInSoil, GrowsIntactToFullSizeAndTheStressItLeavesIsItsAnchors) {
    const double diameter = 0.006;
    const Grown g = grow(diameter, 100e6, 0.02, true);
    ASSERT_TRUE(g.status) << g.status.toString();  // default watchdog: no blow-up
    ASSERT_EQ(g.roots.size(), 1u);
    const RootTrajectory<2>& t = g.roots[0];
    EXPECT_NEAR(t.length, 0.02, 0.6 * 0.6 * diameter);  // to within about half a segment
    EXPECT_EQ(g.bondBreaks, 0u);
    for (std::size_t k = 0; k < t.radii.size(); ++k) {  // every node at its full radius
        EXPECT_NEAR(t.radii[k], 0.5 * diameter, 1e-3 * diameter) << "node " << k;
    }
    // The stress growth leaves in this box is the anchored base's. The tip pushes with up to
    // F_g = p_g·d/2 = 2.4 kN/m; after growth the chain, held by its anchored base, keeps part of
    // that push locked in as a strut between the base and the soil below the tip, and the whole
    // specimen carries it. With the bonds' Ē* = 100 MPa the chain kept 176 N/m and left the far
    // field (≥ 0.02 m from the root) at 1.95 × its stress before growth, the soil next to the
    // root at 1.60 ×; with the base let go, 0.99 × and 0.96 ×. Whether the strut keeps its force
    // is decided by the slip events after growth: the chain with Ē* = E·d/s = 167 MPa lost all
    // but 30 of its 900 N/m in one 8,000 steps after growth (the specimen ended at 0.80 ×, next
    // to the root 0.70 ×), at E = 95 MPa it kept 437 N/m (2.6 ×, 2.0 ×). So the soil's stress
    // with the base anchored measures the anchor, not the root (it is recorded, not checked).
    // With the base let go, statics decides: the walls are frictionless, so at rest the bottom
    // wall carries the lid and the weight of every body, nothing else; the vertical stress is
    // again the surcharge and overburden, and the mean stress σ_m = σ_v(1 + K)/2 can differ from
    // before only by the lateral stress ratio K, which lies between the active (1 − sin φ)/(1 +
    // sin φ) ≥ 0.22 (φ ≤ 40°) and 1 (the specimen is prepared by isotropic compression): the
    // far field's ratio lies in [(1 + 0.22)/2, 2/(1 + 0.22)] = [0.61, 1.64]. (The soil next to
    // the root dilates at this porosity, physics.md §6; rhizo-grow-in-specimen measures the
    // response on the 0.1 m box.)
    EXPECT_TRUE(g.settled);
    EXPECT_TRUE(g.releasedSettled);
    RecordProperty("chainCompression", std::to_string(g.chainCompression));
    RecordProperty("anchorPush", std::to_string(g.anchorPush));
    for (std::size_t b = 0; b < g.response.size(); ++b) {
        RecordProperty("anchoredStressRatio" + std::to_string(b),
                       std::to_string(g.response[b].stressIncreaseRatio));
    }
    const RootSpec<2> defaults;  // F_g = p_g × the cap's width, initialFraction·d [N/m]
    const double growthForce =
        defaults.rule.growthPressure * defaults.expansion.initialFraction * diameter;
    // The anchor's net force on the specimen: its chain's push down less the load of the soil
    // resting on the base (here −31 N/m: the base node holds up grains under the lid).
    EXPECT_LT(std::fabs(g.anchorPush), growthForce);
    EXPECT_LT(std::fabs(g.releasedPush), 0.01 * g.lidAndWeight);  // nothing but lid and weight
    ASSERT_EQ(g.released.size(), 3u);
    for (std::size_t b = 0; b < g.released.size(); ++b) {
        RecordProperty("releasedStressRatio" + std::to_string(b),
                       std::to_string(g.released[b].stressIncreaseRatio));
    }
    EXPECT_GT(g.released[2].stressIncreaseRatio, 0.61);
    EXPECT_LT(g.released[2].stressIncreaseRatio, 1.64);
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
