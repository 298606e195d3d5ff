#pragma once
/// Settings of a World that are not particles, walls or bonds.

#include <cstdint>

#include "core/contact/contact_law.hpp"
#include "core/math/vec.hpp"
#include "core/particles/particle_store.hpp"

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

/// Sleeping grains (issue 17 §3; core/world/sleep.hpp): every `checkEvery` steps a free soil
/// grain far from the root that has been at rest and in force balance for `calmChecks` checks
/// in a row is frozen (Motion::kFrozen, the dormant soil's mechanism) until a neighbour moves
/// or its load changes. Off by default: a world without it steps exactly as before.
///
/// Speeds are fractions of a grain's rearrangement speed √(|g|·d) (d = 2R, its diameter): the
/// speed it gains falling through its own diameter, the scale at which grains rearrange under
/// gravity. Forces are fractions of the sum of its contact force magnitudes Σ|F_c| (its weight
/// m|g| when it touches nothing): the per-grain form of the unbalanced-force ratio the specimen
/// preparation brings below 1e-3 on average (physics.md §5). The wake thresholds sit above the
/// sleep ones (hysteresis), so a grain at the limit does not fall asleep and wake at every check.
struct SleepSettings {
    bool enabled = false;
    std::int64_t checkEvery = 100;  ///< [steps], ≥ 1
    std::int32_t calmChecks = 5;    ///< consecutive calm checks before a grain sleeps, ≥ 1
    /// A grain is calm when |v| and |ω|·R are below this × √(|g|·d) [-], > 0.
    double sleepSpeedRatio = 1e-3;
    /// A sleeper wakes when a body touching it moves faster than this × √(|g|·d) [-], ≥ sleep.
    double wakeSpeedRatio = 1e-2;
    /// A grain is calm when |F_net| ≤ this × Σ|F_c| [-], > 0 (ten times the preparation's mean).
    double sleepForceRatio = 1e-2;
    /// A sleeper wakes when the load from its live contacts, walls and external force has
    /// changed by more than this × its Σ|F_c| at sleep since it fell asleep [-], ≥ sleep.
    double wakeForceRatio = 1e-1;
    MaterialId soil = 0;  ///< only grains of this material sleep
    /// [m] ≥ 0: no grain sleeps (and a sleeper wakes) within this of the box around every body
    /// that is not soil or is prescribed (the root, a clamp, a plough): the dormant margin's role.
    double rootMargin = 0.0;

    bool operator==(const SleepSettings&) const = default;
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
    SleepSettings sleep;               ///< sleeping grains; off by default
    std::uint64_t seed = 1;            ///< RNG seed (scenes draw from the world's stream)
};

}  // namespace rhizo
