#pragma once
/// Forces a set of bodies receives from everything outside the set (other bodies through
/// contacts and bonds, and walls), read from the pair lists' force slots of the last step.
/// Scenes use it to measure what a clamp, or a moving box frame, transmits: a prescribed body
/// moves whatever the forces, so the force its driver exerts is the opposite of this sum.
///
/// Pairs with both bodies in the set are internal and skipped. Gravity and external loads are
/// not included. Call after at least one step (the slots and the gather tables are written by
/// the step).
/// Thread-safety: a pure function of a const state; serial, fixed order (deterministic).
/// Cost: O(pairs of the set's bodies).

#include <cstdint>
#include <span>
#include <vector>

#include "core/world/world_state.hpp"

namespace rhizo {

/// Membership of bodies by stable id: mask[id] = 1 for members (ids beyond the mask are not).
struct BodySet {
    std::vector<ParticleId> ids;     ///< members, in a fixed order
    std::vector<std::uint8_t> mask;  ///< by stable id

    static BodySet of(std::span<const ParticleId> members) {
        BodySet s;
        s.ids.assign(members.begin(), members.end());
        for (ParticleId id : members) {
            if (id >= static_cast<ParticleId>(s.mask.size())) s.mask.resize(id + 1, 0);
            s.mask[id] = 1;
        }
        return s;
    }
    bool contains(ParticleId id) const noexcept {
        return id >= 0 && id < static_cast<ParticleId>(mask.size()) && mask[id] != 0;
    }
};

/// Sum of the forces [N] (2D: N/m) the members receive from non-members and walls. With
/// `walls` false, wall contacts are left out; with `onlyFrom` non-null, only pairs whose other
/// body is in `onlyFrom` count (walls are then left out too).
template <int D>
Vec<D> forceOnSet(const WorldState<D>& w, const BodySet& set, bool walls = true,
                  const BodySet* onlyFrom = nullptr);

/// Σ F_n [N] (2D: N/m) over the touching pairs between a member and a non-member particle (walls
/// left out): the pair's force along the line of centres, compression positive — e.g. the soil's
/// normal load on a root. With `onlyFrom` non-null, only pairs whose other body is in it.
template <int D>
double normalForceOnSet(const WorldState<D>& w, const BodySet& set,
                        const BodySet* onlyFrom = nullptr);

/// The lateral part of that normal load on a chain of bodies (a root, base first) [N] (2D:
/// N/m): Σ F_n·|n − (n·t)t| over the touching pairs between a chain node and a particle off the
/// chain, n the pair's unit normal and t the chain's local axis at that node (from the node
/// before it to the node after it; an end node: along its one segment). A contact pressing along
/// the axis — the tip's end bearing, a grain caught in the step between overlapping nodes —
/// counts for its lateral share only, so that this over the lateral area (2D: 2L per metre, 3D:
/// π d L) is the shaft's normal stress that friction along the root acts on. A chain of fewer
/// than two nodes has no axis: 0.
template <int D>
double lateralNormalForceOnChain(const WorldState<D>& w, std::span<const ParticleId> chain);

extern template Vec<2> forceOnSet<2>(const WorldState<2>&, const BodySet&, bool, const BodySet*);
extern template Vec<3> forceOnSet<3>(const WorldState<3>&, const BodySet&, bool, const BodySet*);
extern template double normalForceOnSet<2>(const WorldState<2>&, const BodySet&, const BodySet*);
extern template double normalForceOnSet<3>(const WorldState<3>&, const BodySet&, const BodySet*);
extern template double lateralNormalForceOnChain<2>(const WorldState<2>&,
                                                    std::span<const ParticleId>);
extern template double lateralNormalForceOnChain<3>(const WorldState<3>&,
                                                    std::span<const ParticleId>);

}  // namespace rhizo
