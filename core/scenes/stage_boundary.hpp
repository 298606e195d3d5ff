#pragma once
/// The walls of a box during a stage (a growth, a pull): which of them a servo holds, and the
/// set-up of a pull that takes the root out through the lid. One place for the reference scene
/// (reference_run.hpp) and the service's growth and pullout runners, so that both set a wall up
/// the same way.
///
/// Walls are found by their inward normal, never by their index: the lid faces down (−e_{D−1},
/// lid.hpp), the side is the high-x wall (normal −e_0). A servo at zero stress is a free surface:
/// the wall follows the soil at zero force (ServoSettings::target() = 0), so the soil can heave
/// (core/walls/wall.hpp; the wall's motion is part of the world's checkpoint).
///
/// Errors: kInvalidArgument naming the wall a world lacks ("boundary.side: the world has no wall
/// with normal -e_0"), the world's own validation of a servo otherwise.

#include <cstddef>
#include <optional>

#include "core/base/status.hpp"
#include "core/scenes/growth/root_trajectory.hpp"
#include "core/walls/lid.hpp"
#include "core/walls/wall.hpp"
#include "core/world/world.hpp"

namespace rhizo {

/// The walls a stage turns into servos (or rigid walls) at its start; an unset one is left as
/// the stage's input had it.
struct StageBoundary {
    std::optional<ServoSettings> lid;   ///< the top wall (lidWall)
    std::optional<ServoSettings> side;  ///< the high-x wall (sideWall)
};

/// Index of the high-x wall in `walls` (the first whose inward normal is exactly −e_0), or
/// nullopt.
template <int D>
std::optional<std::size_t> sideWall(const WallStore<D>& walls) noexcept {
    for (std::size_t w = 0; w < walls.spec.size(); ++w) {
        if (walls.spec[w].normal == -Vec<D>::Unit(0)) return w;
    }
    return std::nullopt;
}

/// Area of the high-x wall of the box [lo, hi] [m²] (2D: the box height per metre, t = 1 m).
template <int D>
double sideArea(const Vec<D>& lo, const Vec<D>& hi) noexcept {
    double area = 1.0;
    for (int a = 1; a < D; ++a) area *= hi[a] - lo[a];
    return area;
}

/// A servo holding `stress` [Pa] (≥ 0; 0 is a free surface) on a wall of `area` [m²], its speed
/// capped at `maxSpeed` [m/s]; the relaxation is ServoSettings' default.
ServoSettings stressServo(double stress, double area, double maxSpeed) noexcept;

/// A rigid wall of `area` [m²]: the servo off (the wall stops where it is), the other settings
/// ServoSettings' defaults.
ServoSettings rigidWall(double area) noexcept;

/// The lid's speed cap during a pull [m/s]: at least twice the pull velocity `pullVelocity`
/// [m/s], so that the soil the root drags up is not squeezed against a lid that cannot follow
/// it, and never below the growth's cap `lidSpeed` [m/s] (reference_scene.hpp, pullLid).
double pullLidSpeed(double lidSpeed, double pullVelocity) noexcept;

/// Sets the servo of each wall `boundary` names (an unset one is left as it is).
template <int D>
Status applyStageBoundary(World<D>& world, const StageBoundary& boundary);

/// Sets a world up for a pull out through its lid: the root's materials (of `root`'s first node
/// below the base and of its tip, the chain's and the cap's) stop touching the walls, and the
/// lid, when `lid` is given, becomes that servo. kFailedPrecondition for a root of fewer than two
/// nodes.
template <int D>
Status setUpPullThroughLid(World<D>& world, const RootTrajectory<D>& root,
                           const std::optional<ServoSettings>& lid);

}  // namespace rhizo
