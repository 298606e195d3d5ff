#pragma once
/// The reference scene's stages on a prepared specimen (reference_scene.hpp): grow its root,
/// then pull it, each stage optionally with the soil far from the root dormant
/// (dormant_soil.hpp). The example program (`rhizo-demo --reference`) and the benchmarks
/// (`rhizo-pullout-reference`, `rhizo-pullout-domain`) run the scene through these two calls, so
/// that they run the same scene.
///
/// Growth: the lid and side servos of the scene are set (applyStageBoundary), the soil beyond
/// `margin` of the root's straight path (seed to full length) is frozen, the root is grown, and
/// the world is then set up for the pull (setUpPullThroughLid): the root's materials do not
/// touch the walls (it leaves through the lid) and the lid follows the pull
/// (`ReferenceScene::pullLid`). The service's growth and pullout runners set a spec's walls up
/// through the same two calls (core/scenes/stage_boundary.hpp).
/// Pull: the soil beyond `margin` of the grown root (its top to its tip, the box raised by the
/// pull's maximum displacement) is frozen as well, then the scene's pullout runs.
/// A margin ≤ 0 freezes nothing (every grain active: the scene as the study ran it).
/// Errors: the stages' own (validation names the field; kUnstable from the world).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/base/status.hpp"
#include "core/scenes/growth/root_growth.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/reference/reference_scene.hpp"
#include "core/world/world.hpp"

namespace rhizo {

struct ReferenceGrowth {
    std::vector<RootTrajectory<2>> roots;  ///< one root
    std::vector<std::byte> grower;         ///< GrowthRun::save at the end of growth
    std::int64_t steps = 0;
    std::size_t activeBodies = 0;  ///< bodies not frozen during growth (before the root's)
};

struct ReferencePull {
    PulloutResult<2> result;
    std::size_t activeBodies = 0;  ///< bodies not frozen during the pull (root included)
};

/// Grows the scene's root in `world` (a specimen of the scene) with the soil beyond `margin` [m]
/// of its path frozen, and sets the world up for the pull; `progress` as for GrowthRun::advance.
Result<ReferenceGrowth> growReferenceRoot(World<2>& world, const ReferenceScene& scene,
                                          double margin, const GrowthProgress& progress = {});

/// Freezes the soil beyond `margin` [m] of the root's straight path from its seed to its full
/// length (nothing when margin ≤ 0); growReferenceRoot does this first. Returns how many froze.
Result<std::size_t> freezeAroundGrowth(World<2>& world, const ReferenceScene& scene, double margin);

/// Freezes the soil beyond `margin` [m] of the grown root (nothing when margin ≤ 0); the pull
/// does this itself, and freezing again before the root moves freezes nothing more. Returns how
/// many it froze.
Result<std::size_t> freezeAroundPull(World<2>& world, const ReferenceScene& scene,
                                     const RootTrajectory<2>& root, double margin);

/// Pulls the grown root out of `world` with the soil beyond `margin` [m] of it frozen;
/// `progress` as for PulloutRun::advance.
Result<ReferencePull> pullReferenceRoot(World<2>& world, const ReferenceScene& scene,
                                        const std::vector<RootTrajectory<2>>& roots, double margin,
                                        const PulloutProgress& progress = {});

}  // namespace rhizo
