#pragma once
/// Parameters of the linear contact family (physics.md §1–2), shared by the plain linear law
/// and the rolling-resistance law, and their resolution into the springs and dashpots of one
/// contact from the current radii and masses.
///
/// Stiffness is the sum of an explicit part and a modulus part, so either form is one
/// parameter set (set the other to zero):
///   k_n = normalStiffness + E*·A/L,  k_s = shearStiffness + (E*·A/L)/κ*,
///   A = 2·r·t (2D, t = 1 m) or π·r² (3D), r = min(R1, R2), L = R1 + R2 (ball–wall: r = L = R).
/// Damping likewise: c = dampingCoeff + 2·β·√(m_c·k), m_c = m1·m2/(m1+m2) (ball–wall: m).
/// The Hertz–Mindlin law reads E*, κ*, μ, μ_r and β from the same struct with Hertz's meaning
/// (laws/hertz_mindlin_law.hpp). Bounds: contact_validation.hpp, one set for every caller.

#include <cmath>

namespace rhizo {

struct ContactParams {
    double effectiveModulus = 0.0;    ///< E* [Pa]; modulus part of the stiffness
    double stiffnessRatio = 2.5;      ///< κ* = k_n/k_s of the modulus part [-], > 0
    double normalStiffness = 0.0;     ///< explicit k_n [N/m] (2D: N/m per m)
    double shearStiffness = 0.0;      ///< explicit k_s [N/m]
    double friction = 0.5;            ///< Coulomb μ [-], ≥ 0
    double rollingFriction = 0.0;     ///< μ_r [-], ≥ 0 (laws with a rolling spring)
    double normalDampingRatio = 0.0;  ///< β_n [-], in [0, 1] (1: critical)
    double shearDampingRatio = 0.0;   ///< β_s [-], in [0, 1]
    double normalDampingCoeff = 0.0;  ///< absolute c_n [N·s/m], ≥ 0
    double shearDampingCoeff = 0.0;   ///< absolute c_s [N·s/m], ≥ 0
    bool noTension = true;            ///< clip the total normal force (spring + dashpot) at ≥ 0
    bool shearDashpotWhileSliding = false;  ///< PFC "slip mode": false turns c_s off while sliding
    /// The two materials are parts of one body (a root's growing tip and its chain): the pair
    /// never exerts a force, stiffnesses may be zero, and overlaps are not watched.
    bool inert = false;
};

/// A pair that never exerts a force (see ContactParams::inert).
inline ContactParams inertContact() noexcept {
    ContactParams c;
    c.friction = 0.0;
    c.inert = true;
    return c;
}

/// The springs and dashpots of one contact at its current radii and masses.
struct ContactSprings {
    double kn;  ///< normal stiffness [N/m]
    double ks;  ///< shear stiffness [N/m]
    double cn;  ///< normal dashpot [N·s/m]
    double cs;  ///< shear dashpot [N·s/m]
};

/// The springs and dashpots a contact law presents to the time-step bound (physics.md §4) at one
/// overlap: normal, shear and rolling stiffness and the two dashpots.
struct BoundSprings {
    double kn;  ///< normal stiffness [N/m]
    double ks;  ///< shear stiffness [N/m]
    double kr;  ///< rolling stiffness [N·m/rad]; 0 for a law without rolling resistance
    double cn;  ///< normal dashpot [N·s/m]
    double cs;  ///< shear dashpot [N·s/m]
};

/// Radius `rj` = +inf and `invMassJ` = 0 describe a wall (infinite radius and mass).
template <int D>
inline ContactSprings resolveSprings(const ContactParams& p, double ri, double rj, double invMassI,
                                     double invMassJ) noexcept {
    // Without a modulus part the springs are the explicit ones (its terms would add exactly +0).
    double kn = p.normalStiffness;
    double ks = p.shearStiffness;
    if (p.effectiveModulus != 0.0) {
        const bool wall = std::isinf(rj);
        const double r = wall ? ri : std::fmin(ri, rj);
        const double length = wall ? ri : ri + rj;
        const double area = D == 2 ? 2.0 * r : M_PI * r * r;
        const double knModulus = p.effectiveModulus * area / length;
        kn += knModulus;
        ks += knModulus / p.stiffnessRatio;
    }
    double cn = p.normalDampingCoeff;
    double cs = p.shearDampingCoeff;
    // A zero damping ratio adds exactly +0 (the root is finite and ≥ 0): skip the square root,
    // and the division for the reduced mass when neither ratio needs it (the pair pass's hot path).
    if (p.normalDampingRatio == 0.0 && p.shearDampingRatio == 0.0) return {kn, ks, cn, cs};
    const double invSum = invMassI + invMassJ;
    const double reducedMass = invSum > 0.0 ? 1.0 / invSum : 0.0;
    if (p.normalDampingRatio != 0.0) cn += 2.0 * p.normalDampingRatio * std::sqrt(reducedMass * kn);
    if (p.shearDampingRatio != 0.0) cs += 2.0 * p.shearDampingRatio * std::sqrt(reducedMass * ks);
    return {kn, ks, cn, cs};
}

}  // namespace rhizo
