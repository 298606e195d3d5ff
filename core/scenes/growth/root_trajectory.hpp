#pragma once
/// What a grown root is, for everything downstream of growth (pullout, the service's stored
/// trajectories): its nodes by stable id, its polyline, its shape measures and its tip history.

#include <cstdint>
#include <vector>

#include "core/math/vec.hpp"
#include "core/particles/particle_store.hpp"

namespace rhizo {

/// One event of the tip, for the tip force history: a heading decision (after a node, or a
/// re-choice after a stall) or, with `stalled`, the onset of a stall (the cap stopped).
struct TipSample {
    std::int64_t step;
    double length;   ///< root length at the event [m]
    double axial;    ///< axial resistance P on the cap [N] (2D: N/m), along the heading
    double lateral;  ///< |R⊥| [N]
    bool stalled;
    /// A decision's turn from the heading the cap had to the one it takes [rad]: signed in 2D
    /// (counter-clockwise > 0), the angle in 3D; 0 for a stall's onset.
    double turn;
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
    /// Work the root did on its surroundings [J] (2D: per metre): the tip's advances, Σ max(P, 0)
    /// × the cap's travel, plus `expansionWork`.
    double growthWork;
    /// The radial expansion's part of `growthWork` [J] (2D: per metre): Σ over radius increments
    /// of its nodes and cap of the compressive normal force of their unbonded contacts (soil,
    /// walls, other roots) × the increment Δr, the left sum of ∫ F_n·ṙ dt.
    double expansionWork;
    /// The soil stopped the tip short of the spec's total length: the cap stalled (axial force ≥
    /// the growth force) and `rule.deflectLimit` re-choices did not get it moving, or no
    /// passable candidate heading was left untried (the root ends there).
    bool stoppedBySoil;
};

}  // namespace rhizo
