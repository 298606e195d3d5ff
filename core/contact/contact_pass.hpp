#pragma once
/// The contact pass (DESIGN §3, step 3) and the particle–wall contact pass: parallel over pairs,
/// each pair writes only its own force slot and history. The law is chosen once per pass.
/// Bonded pairs are skipped here: the bond pass writes their slots.

#include "core/exec/exec.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

template <int D>
void computeContactForces(WorldState<D>& w, Exec& exec);

template <int D>
void computeWallForces(WorldState<D>& w, Exec& exec);

}  // namespace rhizo
