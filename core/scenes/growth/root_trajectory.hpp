#pragma once
/// What a grown root is, for everything downstream of growth (pullout, the service's stored
/// trajectories): its nodes by stable id, its polyline, its shape measures and its tip history.

#include <cstdint>
#include <vector>

#include "core/math/vec.hpp"
#include "core/particles/particle_store.hpp"

namespace rhizo {

/// One tip decision, for the tip force history.
struct TipSample {
    std::int64_t step;
    double length;   ///< root length at the decision [m]
    double axial;    ///< axial resistance P [N] (2D: N/m)
    double lateral;  ///< |R⊥| [N]
    bool stalled;
};

template <int D>
struct RootTrajectory {
    std::int32_t root;        ///< index among all roots (parents first)
    std::int32_t parent;      ///< parent root, −1 for a primary root
    std::int32_t attachNode;  ///< node of the parent it emerges from, −1 for a primary root
    std::int32_t order;       ///< 0 primary, 1 first-order lateral, ...
    std::vector<ParticleId> nodes;
    std::vector<Vec<D>> positions;  ///< [m]
    std::vector<double> radii;      ///< current radii [m]
    double length;                  ///< along the polyline [m]
    double tortuosity;              ///< length / chord [-], 1 for a straight root
    double maxCurvature;            ///< largest turn between segments / segment length [1/m]
    std::vector<TipSample> tipHistory;
    double growthWork;  ///< Σ max(P, 0)·s over advances + expansion work [J]
    /// The soil stopped the tip short of the spec's total length: it resisted more than the
    /// growth force through `rule.deflectLimit` deflections in a row (the root ends there).
    bool stoppedBySoil;
};

}  // namespace rhizo
