#pragma once
/// Settings of a World that are not particles, walls or bonds.

#include <cstdint>

#include "core/contact/contact_law.hpp"
#include "core/math/vec.hpp"

namespace rhizo {

/// The stability watchdog (DESIGN §3): every `checkEvery` steps it looks for non-finite state,
/// overlaps beyond `maxOverlapRatio` of the smaller radius, and mechanical energy (kinetic +
/// elastic + gravitational, less the work of walls and prescribed bodies) that grows by more
/// than `energyGrowthRatio` of its scale without work to account for it, or by more than
/// `energyGrowthRatio` of the largest kinetic + elastic energy in a period-2 oscillation
/// (core/integrate/watchdog.hpp, check 4).
struct WatchdogSettings {
    bool enabled = true;
    std::int64_t checkEvery = 100;    ///< [steps], ≥ 1
    double maxOverlapRatio = 0.5;     ///< δ / min(Ri, Rj) [-], > 0
    double energyGrowthRatio = 1.0;   ///< allowed unexplained growth / energy scale [-], > 0
};

template <int D>
struct WorldSettings {
    double timeStep = 0.0;             ///< Δt [s], > 0
    double safetyFactor = 0.8;         ///< Δt must not exceed this × the critical estimate, (0, 1]
    bool allowUnstableTimeStep = false;  ///< run above the limit anyway (stability studies)
    /// Δt = min(timeStep, safetyFactor × estimate) at every neighbour build: `timeStep` is then
    /// the largest step allowed (scenes with growing radii).
    bool adaptiveTimeStep = false;
    Vec<D> gravity = Vec<D>::Zero();   ///< [m/s²]
    double skin = 0.0;                 ///< Verlet skin [m]; 0 = half the smallest radius
    double localDamping = 0.0;         ///< Cundall α [-], in [0, 1)
    ContactModel contactModel = ContactModel::kRollingResistance;
    std::int32_t reorderEvery = 8;     ///< spatial re-sort every n-th neighbour rebuild; 0 = never
    WatchdogSettings watchdog;
    std::uint64_t seed = 1;            ///< RNG seed (scenes draw from the world's stream)
};

}  // namespace rhizo
