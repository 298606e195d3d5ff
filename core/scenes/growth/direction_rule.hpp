#pragma once
/// The direction rule of a growing root tip (physics.md §6).
///
/// Three drivers set the next heading t̂' from the current one t̂:
///
/// * Soil resistance. R is the sum of the contact forces the soil exerts on the tip node plus,
///   weighted by `lookAhead`, the force the soil would exert on a virtual node of the tip's
///   size placed one segment ahead (the packing just ahead, evaluated with the root–soil
///   normal springs at the current overlaps). Split R into the axial resistance P = −R·t̂ and
///   the lateral part R⊥ = R − (R·t̂)t̂, which points away from the obstacle, towards lower
///   impedance. The tip of a root of bending stiffness EI under a lateral end load |R⊥| over a
///   segment s turns like a cantilever end: θ_s = |R⊥|·s²/(2·EI) towards R̂⊥. EI = Ē*·Ī of the
///   root's own bonds (Ī ∝ d³ per metre in 2D, ∝ d⁴ in 3D), so a stiff or thick root keeps its
///   heading and a soft or thin one follows the pores. This is the reference study's "stiffer
///   and thicker roots keep their heading" made quantitative: the only material constant is the
///   root's, the only load the soil's.
/// * Gravitropism. A turn towards gravity ĝ of θ_g = σ_g·s·sin∠(t̂, ĝ) per segment (σ_g in
///   rad/m), the classic sine law of root tropism models.
/// * Growth force. The tip advances only while P stays below F_g = p_g·A_tip (maximum growth
///   pressure times the tip cross-section: d·t in 2D, πd²/4 in 3D). Otherwise it stalls; the
///   soil relaxes between attempts, and after `stallLimit` stalled attempts the tip deflects by
///   the maximum turn towards R̂⊥ (it finds its way round).
///
/// The turns add (as rotation vectors in 3D, signed angles in 2D) and are capped at `maxTurn`.

#include "core/math/vec.hpp"
#include "core/scenes/growth/root_spec.hpp"

namespace rhizo {

template <int D>
struct HeadingChoice {
    Vec<D> heading;      ///< t̂' (unit)
    double axial;        ///< P [N] (2D: N/m), > 0 when the soil pushes back
    double lateral;      ///< |R⊥| [N]
    double soilTurn;     ///< θ_s before capping [rad]
    double gravityTurn;  ///< θ_g [rad]
    bool stalled;        ///< P ≥ F_g: do not advance
};

/// Pure. `gravity` may be zero (no gravitropism). `deflect` forces a maxTurn towards R̂⊥ (or,
/// when R⊥ vanishes, to the side `side` = ±1 in 2D / a fixed perpendicular in 3D).
template <int D>
HeadingChoice<D> chooseHeading(const Vec<D>& heading, const Vec<D>& gravity,
                               const Vec<D>& resistance, double segment, double bendingStiffness,
                               double growthForce, double gravitropism, const DirectionRule& rule,
                               bool deflect, int side) noexcept;

}  // namespace rhizo
