#pragma once
// The jobs of a service graph run again in process, straight through the core, from the
// resolved specs the service stored (GetJob): the converters of server/convert/ and the core
// calls the runners make, with each final state passed on through its checkpoint bytes as the
// service passes it through its artefacts. A service result is then compared with these bit for
// bit: the service runs exactly the core's physics for the spec it stored, slices,
// checkpoints and all.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/observe/soil_metrics.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/shear/direct_shear.hpp"
#include "core/scenes/specimen/specimen.hpp"
#include "core/scenes/stage_boundary.hpp"
#include "core/walls/lid.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/growth_convert.hpp"
#include "server/convert/pullout_convert.hpp"
#include "server/convert/shear_convert.hpp"
#include "server/convert/specimen_convert.hpp"

namespace rhizo::server::testing {

/// The final world of a specimen spec, as the bytes its job's "world" artefact holds.
template <int D>
std::vector<std::byte> specimenInProcess(const v1::SpecimenSpec& stored) {
    auto r = prepareSpecimen(toCoreSpecimen<D>(stored, 1));
    EXPECT_TRUE(r) << r.status().toString();
    return r ? r->world.saveCheckpoint() : std::vector<std::byte>{};
}

/// The stress the specimen's lid carries [Pa], the growth runner's surcharge for a spec
/// without surcharge_pa.
template <int D>
double lidStressOf(const World<D>& world) {
    const AxisBox<D> box = wallBox(world.state());
    return lidStress(world.state().walls, box.lo, box.hi);
}

/// A growth's final world and grower bytes and its root length [m], from its specimen's world.
template <int D>
struct Grown {
    std::vector<std::byte> world, grower;
    double length = 0.0;
    std::int64_t steps = 0;
};

template <int D>
Grown<D> growInProcess(const v1::GrowthSpec& stored, const v1::SpecimenSpec& specimen,
                       const std::vector<std::byte>& specimenBytes) {
    Grown<D> out;
    auto spec = growthToCore<D>(stored, specimenBox(specimen), "growth", Limits{});
    EXPECT_TRUE(spec) << spec.status().toString();
    auto world = World<D>::loadCheckpoint(specimenBytes, 1);
    EXPECT_TRUE(world) << world.status().toString();
    if (!spec || !world) return out;
    EXPECT_TRUE(applyStageBoundary(*world, spec->boundary));
    GrowthSpec<D> core = spec->spec;
    if (spec->surchargeFromLid) core.surcharge = lidStressOf(*world);
    const std::int64_t start = world->state().step;
    auto grower = GrowthRun<D>::start(*world, core);
    EXPECT_TRUE(grower) << grower.status().toString();
    if (!grower) return out;
    const Status grown = grower->growAll(*world);
    EXPECT_TRUE(grown) << grown.toString();
    for (const auto& t : grower->trajectories(*world)) out.length += t.length;
    out.steps = world->state().step - start;
    out.world = world->saveCheckpoint();
    out.grower = grower->save();
    return out;
}

/// The pull of a grown root.
template <int D>
std::optional<PulloutResult<D>> pullInProcess(const v1::PulloutSpec& stored,
                                              const Grown<D>& grown) {
    auto spec = pulloutToCore<D>(stored, "pullout", Limits{});
    EXPECT_TRUE(spec) << spec.status().toString();
    auto world = World<D>::loadCheckpoint(grown.world, 1);
    auto grower = GrowthRun<D>::load(grown.grower);
    EXPECT_TRUE(world && grower);
    if (!spec || !world || !grower) return std::nullopt;
    const auto roots = grower->trajectories(*world);
    if (stored.has_lid() && static_cast<std::size_t>(spec->clamp.root) < roots.size()) {
        const AxisBox<D> box = wallBox(world->state());
        EXPECT_TRUE(setUpPullThroughLid(*world, roots[spec->clamp.root],
                                        pullLidToCore(stored, lidArea<D>(box.lo, box.hi))));
    }
    auto r = runPullout(*world, roots, *spec);
    EXPECT_TRUE(r) << r.status().toString();
    if (!r) return std::nullopt;
    return *r;
}

/// The direct shear of a specimen's world.
template <int D>
std::optional<DirectShearResult> shearInProcess(const v1::ShearSpec& stored,
                                                const v1::SpecimenSpec& specimen,
                                                const std::vector<std::byte>& specimenBytes) {
    auto spec = shearToCore<D>(stored, specimenBox(specimen), "shear", Limits{}, 1);
    EXPECT_TRUE(spec) << spec.status().toString();
    auto world = World<D>::loadCheckpoint(specimenBytes, 1);
    EXPECT_TRUE(world) << world.status().toString();
    if (!spec || !world) return std::nullopt;
    auto box = buildShearBox(*world, *spec, {});
    EXPECT_TRUE(box) << box.status().toString();
    if (!box) return std::nullopt;
    auto r = runDirectShear(*box, *spec);
    EXPECT_TRUE(r) << r.status().toString();
    if (!r) return std::nullopt;
    return *r;
}

}  // namespace rhizo::server::testing
