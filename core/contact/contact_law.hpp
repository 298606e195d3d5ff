#pragma once
/// The contact laws of the soil in one place: the `ContactModel` a world uses, the one dispatch
/// `withLaw<D>(model, f)` from a model to its law, and what every law provides. A pass that needs
/// the law calls withLaw once and runs its whole loop with the law as a template parameter: the
/// law is chosen once per pass, never per contact.
///
/// A law `L` (a class template over D, in core/contact/laws/) provides
///   Params = ContactParams, History = ContactHistory<D>
///   kIn2D                       defined for plane disks (validation refuses it in 2D if not)
///   kStiffnessFollowsOverlap    its springs change with δ: no pass may resolve them once
///   springs(p, ri, rj, 1/mi, 1/mj)         its ContactSprings (rj = +inf: a wall)
///   evaluate(s, p, g, m, h, dt)            the pure kernel
///   normalStiffness(s, δ)                  tangent dF_n/dδ [N/m] (wall servos)
///   normalEnergy(s, δ), elasticEnergy(s, δ, h, R̄)   [J] (energy balance)
///   boundSprings(s, δ, R̄)                  normal, shear, rolling springs for the Δt bound
///   checkParams(p, field)                  its rules beyond validateContactParams' bounds
/// Adding a law: its header, a line in the enum and its name in kContactModelNames, a case below.

#include <array>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "core/contact/laws/hertz_mindlin_law.hpp"
#include "core/contact/laws/linear_law.hpp"
#include "core/contact/laws/rolling_resistance_law.hpp"

namespace rhizo {

/// Which law the soil contacts use (WorldSettings::contactModel); stored in checkpoints by value.
enum class ContactModel : std::uint8_t { kLinear = 0, kRollingResistance = 1, kHertzMindlin = 2 };

/// Names by value, for messages.
inline constexpr std::array<const char*, 3> kContactModelNames = {"kLinear", "kRollingResistance",
                                                                  "kHertzMindlin"};

inline bool isContactModel(ContactModel m) noexcept {
    return static_cast<std::size_t>(m) < kContactModelNames.size();
}

/// Calls f(std::type_identity<Law>{}) with the law of `model` and returns its result. A value
/// outside the enum (refused by validation) falls back to the rolling-resistance law.
template <int D, class F>
decltype(auto) withLaw(ContactModel model, F&& f) {
    switch (model) {
        case ContactModel::kLinear:
            return f(std::type_identity<LinearLaw<D>>{});
        case ContactModel::kHertzMindlin:
            return f(std::type_identity<HertzMindlinLaw<D>>{});
        case ContactModel::kRollingResistance:
            break;
    }
    return f(std::type_identity<RollingResistanceLaw<D>>{});
}

/// The springs of a ball of radius r [m] and inverse mass [1/kg] against a wall (a body of
/// infinite radius and mass).
template <class Law>
ContactSprings wallSprings(const ContactParams& p, double r, double invMass) noexcept {
    return Law::springs(p, r, std::numeric_limits<double>::infinity(), invMass, 0.0);
}

}  // namespace rhizo
