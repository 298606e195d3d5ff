#pragma once
/// BondStore<D>: the parallel bonds of a World (root segments), struct of arrays. A bond names
/// its bodies by stable id (`a` < `b`), so it survives spatial re-sorts; `pair` is the slot of
/// the pair (a, b) in the current pair list, refreshed at every rebuild. Broken bonds stay in
/// the store (flagged) so bond indices, and with them the break records, remain stable.

#include <cstdint>
#include <vector>

#include "core/base/column.hpp"
#include "core/bonds/parallel_bond_law.hpp"
#include "core/particles/particle_store.hpp"

namespace rhizo {

/// One break, as recorded at the step it happened.
template <int D>
struct BondBreak {
    std::int32_t bond;        ///< index in the bond store
    ParticleId a, b;          ///< stable ids of the two bodies
    std::int64_t step;        ///< step of the break
    double time;              ///< [s]
    Vec<D> position;          ///< contact point [m]
    BreakMode mode;           ///< tension or shear
    double normalForce;       ///< F̄_n just before the break [N], tension positive
    double shearForce;        ///< |F̄_s| just before the break [N]
    double maxNormalStress;   ///< σ_max at the break [Pa]
    double maxShearStress;    ///< τ_max at the break [Pa]
};

template <int D>
struct BondStore {
    Column<ParticleId> a;                ///< stable id of the first body (a < b)
    Column<ParticleId> b;                ///< stable id of the second body
    Column<std::uint8_t> param;          ///< index into the world's bond parameter table
    Column<std::uint8_t> broken;         ///< 1 once broken (never re-forms)
    Column<BondHistory<D>> history;
    Column<std::int32_t> pair;           ///< slot in the pair list, −1 while broken
    // per-step scratch, written by the bond pass (each bond its own slot)
    Column<BreakMode> breakNow;
    Column<double> maxNormalStress;      ///< σ_max of the current step [Pa]
    Column<double> maxShearStress;       ///< τ_max of the current step [Pa]
    std::vector<BondBreak<D>> breaks;    ///< every break so far, in order

    std::size_t size() const noexcept { return a.size(); }
    std::size_t intactCount() const noexcept {
        std::size_t n = 0;
        for (auto f : broken) n += f == 0;
        return n;
    }
};

}  // namespace rhizo
