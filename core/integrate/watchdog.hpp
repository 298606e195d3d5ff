#pragma once
/// The stability watchdog (DESIGN §3, the last pass of a step), a free pass over WorldState.
/// Every `settings.watchdog.checkEvery` steps:
///  1. non-finite position, velocity or spin → which particle, where;
///  2. an overlap beyond `maxOverlapRatio` of the smaller radius → which pair;
///  3. energy growth without work: H = E_kin + E_elastic + E_grav − W_ext must not rise above
///     its lowest value by more than `energyGrowthRatio` × the energy scale seen at earlier
///     checks (largest E_kin + E_elastic + |E_grav − E_grav,0| + |W_ext|). Dissipation only
///     lowers H; a stable explicit scheme keeps it within O(Δt²); an unstable one multiplies it.
/// Each failure is a kUnstable status naming the likely cause: the time step against the
/// critical estimate, or sudden radius growth / prescribed motion when the step is below it.
/// The balance's running sums live in WorldState::watchdog (saved in checkpoints).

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

/// Kinetic + gravitational energy of dense index k [J] (2D: J/m): what adding (or re-moving) a
/// body brings into the energy balance as external work.
template <int D>
double bodyEnergy(const WorldState<D>& w, std::int32_t k) noexcept;

}  // namespace rhizo
