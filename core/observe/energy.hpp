#pragma once
/// Elastic contact energy attributed to one particle, for the energy balance of scenes that
/// change radii (growth): the difference before and after `World::setRadius` is work done on
/// the system, which the watchdog must not mistake for instability.

#include <cstdint>

#include "core/world/world_state.hpp"

namespace rhizo {

/// ½k_n(δ − δ_ref)² summed over the touching, unbonded contacts (pairs and walls) of dense
/// index k, with the stiffness at the current radii [J]. Uses the current pair lists; a particle
/// added since the last build has none yet (0).
template <int D>
double normalEnergyOfParticle(const WorldState<D>& w, std::int32_t k);

}  // namespace rhizo
