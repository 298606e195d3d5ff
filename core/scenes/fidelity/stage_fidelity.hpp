#pragma once
/// The fidelity knobs of a quasi-static stage — a growth or a pull (issue 17 §1, the
/// speed–accuracy chart): approximations that trade accuracy for wall time, each off (neutral)
/// by default, so that a stage run with the default knobs is the stage without them, bit for bit.
///
/// - time step fraction f ∈ (0, 1]: Δt = f × the stable bound the world runs at (its safety
///   factor × the critical estimate, time_step.hpp), and f × its adaptive cap. Neutral: 1.
/// - mass scale s_m ≥ 1 (density scaling): every body's mass and inertia (soil, root and walls'
///   partners alike) and every material's density × s_m, gravity ÷ s_m, so that weights and the
///   static stresses are unchanged while every inertial time grows by √s_m: Δt_bound × √s_m
///   (the bound is 2/ω_max with ω² ∝ 1/m; damping ratios, not coefficients, are kept). The
///   inertial number a result reports grows by √s_m as well (it reads the scaled density).
///   Neutral: 1.
/// - stiffness scale s_k ∈ (0, 1] (softer grains): every contact pair's E* and explicit
///   stiffnesses × s_k, explicit dashpot coefficients × √s_k (so the damping ratios are kept);
///   bonds keep theirs. A bound set by contact springs grows by 1/√s_k. The overlaps a stage
///   starts from then carry s_k × their force: the soil settles a little before it responds.
///   Neutral: 1.
/// - dormant margin [m] ≥ 0: the soil beyond this distance of the stage's active region (the
///   root's straight path for a growth, its grown polyline raised by the pull's travel for a
///   pull) is frozen (dormant_soil.hpp): a domain-size approximation. Neutral: 0 (all active).
/// - skin [m] ≥ 0: the Verlet skin of the neighbour lists (world_settings.hpp); a speed knob,
///   exact in principle (it changes when the lists are rebuilt, and so the summation order of
///   re-sorted bodies: chaos-level differences only). Neutral: 0 (the world's own).
/// - (hook) sleeping, issue 17 §3: SleepParams (branch h/active) joins the knobs here.
/// The adaptive Δt's cap is scaled with the bound (× f·√(s_m/s_k)), so that Δt scales the same
/// whichever binds.
///
/// A growth's knobs hold for the growth only: `undoStageFidelity` restores the masses, gravity,
/// stiffnesses and Δt and wakes the dormant soil at its end, so that the grown state a pull
/// starts from is the unscaled world (the pull applies its own). The skin stays.
/// Errors: kInvalidArgument names the field under the caller's path.

#include <cstddef>
#include <string>
#include <vector>

#include "core/base/status.hpp"
#include "core/observe/soil_metrics.hpp"
#include "core/world/world.hpp"

namespace rhizo {

struct StageFidelity {
    double timeStepFraction = 1.0;  ///< Δt / the stable bound [-], in (0, 1]
    double massScale = 1.0;         ///< density (mass) scaling [-], in [1, 1e6]
    double stiffnessScale = 1.0;    ///< contact stiffness scaling [-], in [1e-4, 1]
    double dormantMargin = 0.0;     ///< margin of the active region [m], ≥ 0; 0 = all active
    double skin = 0.0;              ///< Verlet skin [m], ≥ 0; 0 = the world's own
    // Hook for sleeping (issue 17 §3, branch h/active): `SleepParams sleep;` goes here.
};

/// Every knob at its neutral value (applying the knobs then changes nothing).
bool isNeutral(const StageFidelity& knobs) noexcept;

/// Checks the ranges above; kInvalidArgument names the field ("<path>.massScale = 0.5: must be
/// in [1, 1e6]").
Status validateStageFidelity(const StageFidelity& knobs, const std::string& path);

/// What applyStageFidelity did.
struct FidelityReport {
    double timeStepBefore = 0.0;   ///< Δt [s]
    double timeStepAfter = 0.0;    ///< Δt [s]
    std::size_t frozen = 0;        ///< bodies the margin froze
    std::size_t activeBodies = 0;  ///< bodies not frozen afterwards
};

/// Applies the knobs to `world` (see the file comment), freezing the soil (material `soil`)
/// outside `region` widened by the margin when the margin is > 0. Neutral knobs change nothing.
template <int D>
Result<FidelityReport> applyStageFidelity(World<D>& world, const StageFidelity& knobs,
                                          const AxisBox<D>& region, MaterialId soil = 0);

/// Undoes applyStageFidelity of the same knobs: masses, gravity, contact stiffnesses and Δt back
/// (up to rounding: a mass × s_m ÷ s_m), every frozen body of `soil` awake. The skin stays.
template <int D>
Status undoStageFidelity(World<D>& world, const StageFidelity& knobs, MaterialId soil = 0);

/// The box a pull sweeps: the bounding box of the root's nodes (stable ids `nodes`), its top
/// raised by `rise` [m] along the vertical axis D−1 (the pull's maximum displacement).
template <int D>
AxisBox<D> pullRegion(const World<D>& world, const std::vector<ParticleId>& nodes, double rise);

extern template Result<FidelityReport> applyStageFidelity<2>(World<2>&, const StageFidelity&,
                                                             const AxisBox<2>&, MaterialId);
extern template Result<FidelityReport> applyStageFidelity<3>(World<3>&, const StageFidelity&,
                                                             const AxisBox<3>&, MaterialId);
extern template Status undoStageFidelity<2>(World<2>&, const StageFidelity&, MaterialId);
extern template Status undoStageFidelity<3>(World<3>&, const StageFidelity&, MaterialId);
extern template AxisBox<2> pullRegion<2>(const World<2>&, const std::vector<ParticleId>&, double);
extern template AxisBox<3> pullRegion<3>(const World<3>&, const std::vector<ParticleId>&, double);

}  // namespace rhizo
