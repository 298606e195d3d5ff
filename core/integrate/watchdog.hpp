#pragma once
/// The stability watchdog (DESIGN §3, the last pass of a step), a free pass over WorldState.
/// Every `settings.watchdog.checkEvery` steps:
///  1. non-finite position, velocity or spin → which particle, where;
///  2. an overlap beyond `maxOverlapRatio` of the smaller radius → which pair;
///  3. energy growth without work: H = E_kin + E_elastic + E_grav − W_ext must not rise above
///     its lowest value by more than `energyGrowthRatio` × the energy scale seen at earlier
///     checks (largest E_kin + E_elastic + |E_grav − E_grav,0| + |W_ext|). Dissipation only
///     lowers H; a stable explicit scheme keeps it within O(Δt²); an unstable one multiplies it.
///  4. a period-2 oscillation: H rose above its minimum by more than `energyGrowthRatio` × the
///     largest kinetic + elastic energy seen at earlier checks (or |W_ext|, if larger), and at
///     least kReversalShare of that growth is reversal energy (below) — see "Check 4".
/// Each failure is a kUnstable status naming the likely cause: the time step against the
/// critical estimate, or sudden radius growth / prescribed motion when the step is below it.
/// The balance's running sums live in WorldState::watchdog (saved in checkpoints).
///
/// Check 4 (issue 17 §2: the stability map found slow 2D instabilities that check 3 missed).
/// Source: the leapfrog's linear stability analysis (e.g. Hairer, Lubich & Wanner, Geometric
/// Numerical Integration, 2nd ed., §I.5 and §XIII.2). For a mode of frequency ω and θ = ωΔt,
/// x(n+1) − (2 − θ²)·x(n) + x(n−1) = 0. For θ < 2 the roots are e^{±iφ}, cos φ = 1 − θ²/2: the
/// mode is bounded and the leapfrog conserves Ĥ = ½·m·v(n−½)·v(n+½) + ½·k·x(n)² exactly. For
/// θ > 2 a root is −λ with λ > 1, λ + 1/λ = θ² − 2: the mode flips sign every step and grows by
/// λ per step (period 2). Along it v(n+½) = −λ·v(n−½) and ½·m·v(n−½)·v(n+½) = −½·k·x(n)²:
/// Ĥ stays 0 while E_kin + E_el grows, all of the growth created by the scheme. The reversal
/// energy
///   R = Σ_bodies ½·max(0, −(m·v(n−½)·v(n+½) + I·ω(n−½)·ω(n+½)))  [J] (2D: J/m),
/// the kinetic energy of the bodies whose velocity reversed over the step just taken, is then
/// ½·k·x(n)², a share 1/(λ·(1 + λ)) of the E_kin(v(n+½)) + E_el(x(n+1)) the watchdog sees. In
/// resolved motion (θ ≪ 1) a reversal within one step needs |v| ≤ Δt·|a|, so R ≤ θ²/4 of the
/// mode's energy: R is ~0, and energy brought in by growth, insertion or unbooked work is not
/// carried by reversing bodies. Two things differ from check 3:
///  - the scale is the springs' energy, not the gravitational energy released: the leapfrog
///    integrates a constant force (gravity, a load) without energy error (the staggered H only
///    drifts down, by ½·m·g²·Δt² a step in free fall), so its error — the bounded swing of H for
///    θ < 2 — is carried by the springs' modes, whose energy is at most the largest
///    E_kin + E_el seen. A bed that settled far (its released E_grav dissipated) keeps check 3's
///    scale large, and a period-2 burst smaller than that fall went unseen;
///  - the growth must be carried by period-2 motion: R ≥ kReversalShare × (H − H_min). 1/10
///    holds the growing mode of every θ up to 2.25 (λ·(1 + λ) ≤ 10, λ ≤ 2.7); a faster mode
///    grows ≥ 7× a step in energy and meets checks 1–3 within a few steps of its growth.
/// Measured: at 0.9 of the exact limit the undamped bonded clusters of V11 swing H by up to
/// 0.92 × the largest kinetic + elastic energy (no gravity, no work: both scales coincide there),
/// so check 3's `energyGrowthRatio`, 1, is kept. The stability map (tests/bench/README.md):
/// check 4 stops the 2D runs check 3 let through and no stable run up to 2.5 × Δt_bound; one 3D
/// run at 3 ×, which created energy without breaking the map's ground truth, is stopped.

#include <cstdint>

#include "core/base/status.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

/// True when the step just taken is one the watchdog checks.
template <int D>
bool watchdogDue(const WorldState<D>& w) noexcept;

/// Checks 1 and 2 (finite state, overlaps).
template <int D>
Status watchdogStateCheck(const WorldState<D>& w);

/// Check 3 on energies of the current state [J] (2D: J/m): `mechanical` = kinetic + contact
/// elastic + bond elastic (summed in that order), `gravitational` = −Σ m·g·x. Updates the running
/// sums of w.watchdog.
template <int D>
Status watchdogEnergyCheck(WorldState<D>& w, double mechanical, double gravitational);

/// The watchdog pass: when due, checks 1–3. `energy()` returns the energies of `w` (an
/// EnergyReport: kinetic, contactElastic, bondElastic, gravitational [J]); it is called only
/// on a checked step, after checks 1 and 2 pass (the sums visit every pair).
template <int D, class EnergyOf>
Status watchdogPass(WorldState<D>& w, const EnergyOf& energy) {
    if (!watchdogDue(w)) return Status::ok();
    RHIZO_RETURN_IF_ERROR(watchdogStateCheck(w));
    const auto e = energy();
    return watchdogEnergyCheck(w, e.kinetic + e.contactElastic + e.bondElastic, e.gravitational);
}

/// Check 4's share of the unexplained growth that must be reversal energy [-] (see above).
inline constexpr double kReversalShare = 0.1;

/// Reversal energy R of the step just taken [J] (2D: J/m), see "Check 4": the free bodies'
/// v(n−½), ω(n−½) recovered from v(n+½), ω(n+½) and the force and torque of the step (with
/// local damping, per degree of freedom, the sign of v(n−½) the damping term used).
template <int D>
double reversalEnergy(const WorldState<D>& w) noexcept;

/// Kinetic + gravitational energy of dense index k [J] (2D: J/m): what adding (or re-moving) a
/// body brings into the energy balance as external work.
template <int D>
double bodyEnergy(const WorldState<D>& w, std::int32_t k) noexcept;

}  // namespace rhizo
