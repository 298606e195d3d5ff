#pragma once
/// WorldState<D>: every piece of state a World owns, as plain data. The passes of a step are
/// free functions over it (one file each); World<D> wraps it with validation and the step loop.
/// Everything here is saved in a checkpoint (world/checkpoint.cpp), except what is marked as
/// derived (rebuilt on load from the saved data, identically).

#include <array>
#include <cstdint>
#include <vector>

#include "core/base/rng.hpp"
#include "core/bonds/bond_store.hpp"
#include "core/contact/contact_params.hpp"
#include "core/contact/pair_list.hpp"
#include "core/neighbor/active_set.hpp"
#include "core/neighbor/frozen_grid.hpp"
#include "core/particles/particle_store.hpp"
#include "core/walls/wall.hpp"
#include "core/world/sleep_state.hpp"
#include "core/world/world_settings.hpp"

namespace rhizo {

/// Per material: density; per pair of materials: contact parameters; bond parameter sets.
struct MaterialTable {
    std::vector<double> density;          ///< [kg/m³] per material
    std::vector<ContactParams> contact;   ///< n×n, symmetric, [a·n + b]
    std::vector<BondParams> bond;         ///< bond parameter sets, by index

    std::size_t count() const noexcept { return density.size(); }
    const ContactParams& pair(MaterialId a, MaterialId b) const noexcept {
        return contact[static_cast<std::size_t>(a) * density.size() + b];
    }
};

/// Running sums the watchdog needs; saved in checkpoints.
struct WatchdogState {
    double externalWork = 0.0;     ///< work done on the particles by walls and prescribed bodies [J]
    double energyScale = 0.0;      ///< largest kinetic + elastic + |ΔE_grav| + |W_ext| seen [J]
    double springScale = 0.0;      ///< largest kinetic + elastic energy seen (check 4) [J]
    double minHamiltonian = 0.0;   ///< lowest (energy − external work) seen [J]
    double referenceGravity = 0.0; ///< gravitational energy at the first check [J]
    bool primed = false;           ///< minHamiltonian holds a value
};

template <int D>
struct WorldState {
    WorldSettings<D> settings;
    MaterialTable materials;
    ParticleStore<D> particles;
    Column<std::uint8_t> massFromDensity;  ///< 1: mass and inertia follow the radius
    PairList<D> pairs;
    WallStore<D> walls;
    WallPairList<D> wallPairs;
    BondStore<D> bonds;
    ActiveSet active;  ///< the bodies the per-body passes visit (derived)
    /// The frozen bodies' grid and wall lists, kept between builds (derived, never saved; its
    /// `valid` flag is cleared by whatever changes the frozen bodies).
    FrozenGrid<D> frozen;

    double time = 0.0;               ///< simulated time [s]
    double timeStep = 0.0;           ///< current Δt [s]
    std::int64_t step = 0;           ///< steps taken
    std::int64_t rebuilds = 0;       ///< neighbour-list builds so far
    bool needRebuild = true;         ///< a structural change forces the next build
    /// Stable ids of the bodies added since the last build: the contacts the build finds for
    /// them start from their overlap at that moment (force-free insertion, physics.md §6).
    Column<ParticleId> insertedSinceBuild;
    bool needReorder = true;         ///< the next build also re-sorts spatially
    double maxDisplacement = 0.0;    ///< max |x − x_ref| + radius growth since the build [m]
    double criticalStep = 0.0;       ///< last critical time-step estimate [s] (derived)
    std::int32_t criticalParticle = -1;  ///< dense index that binds it (derived)
    WatchdogState watchdog;
    SleepState<D> sleep;  ///< sleeping grains (settings.sleep)
    Rng rng;
};

}  // namespace rhizo
