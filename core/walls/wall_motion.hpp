#pragma once
/// The wall pass (DESIGN §3, after integration): the force the particles exert on each wall
/// and the stiffness of its contacts are summed from the wall-pair slots (in pair order, so the
/// sums do not depend on threads); then every wall moves by its velocity over the step — a
/// servo sets that velocity first (walls/servo.hpp), otherwise it is the prescribed one.

#include "core/world/world_state.hpp"

namespace rhizo {

/// Sums WallStore::force [N] (2D: N/m) and WallStore::contactStiffness [N/m] from this step's
/// wall-pair slots.
template <int D>
void sumWallForces(WorldState<D>& w);

/// Sets each servo wall's velocity, then moves every wall by velocity·Δt (adding it to the
/// displacement the neighbour-list trigger reads). Returns the work the walls did on the
/// particles this step [J] (2D: J/m). Reads the sums of `sumWallForces`.
template <int D>
double moveWalls(WorldState<D>& w);

}  // namespace rhizo
