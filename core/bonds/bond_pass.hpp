#pragma once
/// The bond pass (DESIGN §3, step 4): parallel over bonds, each writes its pair's force slot;
/// then, serially and in bond order, the bonds that broke this step are recorded, their pair
/// falls back to the plain contact law starting from its overlap at that moment.

#include "core/exec/exec.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

template <int D>
void computeBondForces(WorldState<D>& w, Exec& exec);

}  // namespace rhizo
