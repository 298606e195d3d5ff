#pragma once
/// The energy sums of a world's state: kinetic, elastic (contacts and bonds) and gravitational,
/// with deterministic reductions (fixed split points, fixed combine order). Each contact's elastic
/// energy is its law's (contact_law.hpp). Free functions over WorldState, so that World, the
/// watchdog and scenes use them without this folder depending on core/world/world.hpp.

#include <cstdint>

#include "core/exec/exec.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

/// Energies of the current state [J] (2D: per metre).
struct EnergyReport {
    double kinetic = 0.0;  ///< translational + rotational
    double contactElastic =
        0.0;  ///< the laws' elastic energy, e.g. ½k_nδ² + ½|F_s|²/k_s + ½|M_r|²/k_r
    double bondElastic = 0.0;
    double gravitational = 0.0;  ///< −Σ m·g·x
};

/// The energies of `w` (what World::energy returns), reduced in parallel on `exec`.
template <int D>
EnergyReport energyOf(const WorldState<D>& w, Exec& exec);

/// Elastic energy of the normal springs of the touching, unbonded contacts (pairs and walls) of
/// dense index k, with the stiffness at the current radii [J], for the energy balance of scenes
/// that change radii (growth): the difference before and after `World::setRadius` is work done
/// on the system, which the watchdog must not mistake for instability. Uses the current pair
/// lists; a particle added since the last build has none yet (0).
template <int D>
double normalEnergyOfParticle(const WorldState<D>& w, std::int32_t k);

}  // namespace rhizo
