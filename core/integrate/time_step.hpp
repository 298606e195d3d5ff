#pragma once
/// Critical time step estimate (physics.md §4).
///
/// The per-body estimate 2√(m/Σk) is not conservative: springs couple bodies, and a tangential
/// spring couples translation with rotation. We bound the highest frequency of the linearised
/// system instead. Write the mass-normalised stiffness as A = Σ_s k_s·u_s·u_sᵀ, one term per
/// spring s, with u_s = M^(−1/2)·b_s and b_s the spring's unit direction in the degrees of
/// freedom it couples. Block Gershgorin over bodies gives
///     ω_max² ≤ max_p Σ_{s ∋ p} k_s·|u_s,p|·(|u_s,p| + |u_s,q|),
/// where |u_s,p|² is what the spring "sees" of body p:
///     normal spring               1/m_p
///     shear spring (lever a_p)    1/m_p + a_p²/I_p    (3D: its two in-plane directions have
///                                                      orthogonal u of equal norm, so they
///                                                      count once)
///     rolling/bending/twist       1/I_p
/// and 0 for walls and prescribed bodies. Springs counted: the normal, shear and rolling springs
/// of every listed pair that is touching or closer than `anticipation`·(Ri+Rj) to touching (so
/// contacts about to form are included), the bond springs k̄_nĀ, k̄_sĀ, k̄_nĪ, k̄_sJ̄, and the wall
/// contacts. A dashpot of ratio β lowers the limit by (√(1+β²) − β), taken at the largest β.
/// Then Δt_crit = 2/ω_max·(√(1+β²) − β); the world runs at most `safetyFactor`·Δt_crit.

#include <cstdint>
#include <string>

#include "core/world/world_state.hpp"

namespace rhizo {

struct CriticalStep {
    double timeStep;            ///< Δt_crit [s]; +inf when no spring couples anything
    std::int32_t particle;      ///< dense index of the body that binds it, −1 if none
    double maxDampingRatio;     ///< largest β among the springs counted [-]
    std::string bindingSpring;  ///< "shear/rotation", "normal", "bond bending", ...
};

/// Pairs whose gap is below this fraction of Ri + Rj count as contacts for the estimate.
inline constexpr double kAnticipation = 0.05;

template <int D>
CriticalStep estimateCriticalStep(const WorldState<D>& w);

}  // namespace rhizo
