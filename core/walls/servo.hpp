#pragma once
/// The wall servo (physics.md §7, direct shear): the speed along its normal at which a wall
/// closes a fraction of the error between the force the particles exert on it and its target.
///
/// Per step, with F the compressive force on the wall (along −normal), F* its target and Σk_n
/// the stiffness of its contacts this step:
///   speed = relaxation·(F − F*)/(Σk_n·Δt), clamped to ±maxSpeed,
/// and ±maxSpeed by the sign of the error while the wall touches nothing (Σk_n = 0). A positive
/// speed retreats from the particles: the wall velocity is −speed·normal.

#include "core/walls/wall.hpp"

namespace rhizo {

/// The servo speed [m/s] (positive: away from the particles) of a wall with `settings`, on
/// which the particles press with `pressing` [N] (2D: N/m; compressive, ≥ 0 usually) through
/// contacts of total normal stiffness `stiffness` [N/m], over a step of `timeStep` [s].
double servoSpeed(const ServoSettings& settings, double pressing, double stiffness,
                  double timeStep) noexcept;

}  // namespace rhizo
