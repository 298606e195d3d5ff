#pragma once
/// Linear parallel bond (PFC "linearpbond"; Potyondy & Cundall, IJRMMS 41 (2004)). physics.md §3.
///
/// A finite elastic cement between two bodies, a rectangle of unit depth (2D) or a disk (3D) on
/// the contact plane, carrying force and moment until it breaks. Geometry from the current radii:
///   R̄ = λ·min(R1, R2);  2D: Ā = 2R̄, Ī = (2/3)R̄³ (per metre);  3D: Ā = πR̄², Ī = πR̄⁴/4, J̄ = 2Ī
///   k̄_n = Ē*/L, k̄_s = k̄_n/κ̄*, L = R1 + R2
/// Sign convention: F̄_n > 0 is TENSION (opposite to the contact laws); Δδ_n > 0 is opening.
///   F̄_n ← F̄_n + k̄_n·Ā·Δδ_n;  F̄_s ← rot(F̄_s) − k̄_s·Ā·Δδ_s (force on b)
///   M̄_b ← rot(M̄_b) − k̄_n·Ī·Δθ_b (moment on b);  M̄_t ← M̄_t − k̄_s·J̄·Δθ_t (3D, about n̂)
/// The force on b is −F̄_n·n̂ + F̄_s (tension pulls b back towards a); a receives the opposite.
/// Rim stresses: σ_max = F̄_n/Ā + β̄·|M̄_b|·R̄/Ī,  τ_max = |F̄_s|/Ā + β̄·|M̄_t|·R̄/J̄ (3D).
/// Strength: tensile σ̄_c; shear τ̄_c = c̄ − σ·tan φ̄ with σ = F̄_n/Ā (compression raises it).
/// Breaks in tension if σ_max ≥ σ̄_c, else in shear if τ_max ≥ τ̄_c.

#include <cstdint>
#include <type_traits>

#include "core/contact/contact_geometry.hpp"

namespace rhizo {

struct BondParams {
    double modulus = 100e6;          ///< Ē* [Pa], > 0
    double stiffnessRatio = 2.5;     ///< κ̄* = k̄_n/k̄_s [-], > 0
    double tensileStrength = 10e6;   ///< σ̄_c [Pa], > 0
    double cohesion = 10e6;          ///< c̄ [Pa], > 0
    double frictionAngle = 0.0;      ///< φ̄ [rad], in [0, π/2)
    double radiusMultiplier = 1.0;   ///< λ [-], > 0
    double momentFactor = 1.0;       ///< β̄ [-], in [0, 1]
};

template <int D>
struct BondHistory {
    double normalForce;     ///< F̄_n [N], tension positive
    Tangent<D> shearForce;  ///< F̄_s on b [N]
    Spin<D> bendMoment;     ///< M̄_b on b [N·m] (2D: the only moment)
    double twistMoment;     ///< M̄_t on b about n̂ [N·m] (3D; 0 in 2D)

    static BondHistory zero() {
        BondHistory h{};
        h.normalForce = 0.0;
        if constexpr (D == 2) {
            h.shearForce = 0.0;
        } else {
            h.shearForce = Vec3::Zero();
        }
        h.bendMoment = zeroSpin<D>();
        h.twistMoment = 0.0;
        return h;
    }
};

enum class BreakMode : std::uint8_t { kNone = 0, kTension = 1, kShear = 2 };

/// Section properties of a bond at the current radii.
template <int D>
struct BondSection {
    double radius;      ///< R̄ [m]
    double area;        ///< Ā [m²] (2D: m per m)
    double inertia;     ///< Ī [m⁴] (2D: m³ per m)
    double polar;       ///< J̄ [m⁴] (3D; 0 in 2D)
    double kn;          ///< k̄_n [Pa/m]
    double ks;          ///< k̄_s [Pa/m]
};

template <int D>
inline BondSection<D> bondSection(const BondParams& p, double ra, double rb) noexcept {
    BondSection<D> s;
    s.radius = p.radiusMultiplier * std::fmin(ra, rb);
    const double r = s.radius;
    if constexpr (D == 2) {
        s.area = 2.0 * r;
        s.inertia = 2.0 / 3.0 * r * r * r;
        s.polar = 0.0;
    } else {
        s.area = M_PI * r * r;
        s.inertia = 0.25 * M_PI * r * r * r * r;
        s.polar = 2.0 * s.inertia;
    }
    s.kn = p.modulus / (ra + rb);
    s.ks = s.kn / p.stiffnessRatio;
    return s;
}

/// Outcome of one bond update.
template <int D>
struct BondResult {
    ContactForce<D> force;   ///< with i = a, j = b
    BreakMode broke;         ///< kNone while intact
    double maxNormalStress;  ///< σ_max [Pa], tension positive
    double maxShearStress;   ///< τ_max [Pa]
};

template <int D>
struct ParallelBondLaw {
    using Params = BondParams;
    using History = BondHistory<D>;

    /// Pure: no allocation, no I/O, no globals; safe for distinct bonds concurrently. On a
    /// break the returned force is zero and the history is left at its last intact value.
    static BondResult<D> evaluate(const Params& p, const BondSection<D>& s,
                                  const ContactGeometry<D>& g, const ContactMotion<D>& m,
                                  History& h, double dt) noexcept {
        const double vn = m.relVelocity.dot(g.normal);
        History next = h;
        next.normalForce += s.kn * s.area * vn * dt;
        Vec<D> shearVec;
        if constexpr (D == 2) {
            const double vt = m.relVelocity.dot(tangentOf(g.normal));
            next.shearForce -= s.ks * s.area * vt * dt;
            next.bendMoment -= s.kn * s.inertia * m.relSpin * dt;
            shearVec = next.shearForce * tangentOf(g.normal);
        } else {
            const Vec3 vt = m.relVelocity - vn * g.normal;
            next.shearForce = rotateIntoPlane(h.shearForce, g.normal) - s.ks * s.area * dt * vt;
            const double twistRate = m.relSpin.dot(g.normal);
            const Vec3 bend = m.relSpin - twistRate * g.normal;
            next.bendMoment = rotateIntoPlane(h.bendMoment, g.normal) - s.kn * s.inertia * dt * bend;
            next.twistMoment -= s.ks * s.polar * twistRate * dt;
            shearVec = next.shearForce;
        }
        BondResult<D> out;
        const double sigma = next.normalForce / s.area;
        out.maxNormalStress =
            sigma + p.momentFactor * spinNorm(next.bendMoment) * s.radius / s.inertia;
        double tau;
        if constexpr (D == 2) {
            tau = std::fabs(next.shearForce) / s.area;
        } else {
            tau = next.shearForce.norm() / s.area +
                  p.momentFactor * std::fabs(next.twistMoment) * s.radius / s.polar;
        }
        out.maxShearStress = tau;
        const double shearStrength = p.cohesion - sigma * std::tan(p.frictionAngle);
        out.broke = out.maxNormalStress >= p.tensileStrength ? BreakMode::kTension
                    : tau >= shearStrength                   ? BreakMode::kShear
                                                             : BreakMode::kNone;
        if (out.broke != BreakMode::kNone) {
            out.force.forceOnJ.setZero();
            out.force.torqueOnI = zeroSpin<D>();
            out.force.torqueOnJ = zeroSpin<D>();
            return out;
        }
        h = next;
        out.force.forceOnJ = -next.normalForce * g.normal + shearVec;
        if constexpr (D == 2) {
            shearTorques(g, next.shearForce, out.force.torqueOnI, out.force.torqueOnJ);
            out.force.torqueOnI -= next.bendMoment;
            out.force.torqueOnJ += next.bendMoment;
        } else {
            shearTorques(g, next.shearForce, out.force.torqueOnI, out.force.torqueOnJ);
            const Vec3 moment = next.bendMoment + next.twistMoment * g.normal;
            out.force.torqueOnI -= moment;
            out.force.torqueOnJ += moment;
        }
        return out;
    }

    /// Strain energy ½F̄_n²/(k̄_nĀ) + ½|F̄_s|²/(k̄_sĀ) + ½|M̄_b|²/(k̄_nĪ) + ½M̄_t²/(k̄_sJ̄) [J].
    static double strainEnergy(const BondSection<D>& s, const History& h) noexcept {
        double e = 0.5 * h.normalForce * h.normalForce / (s.kn * s.area);
        if constexpr (D == 2) {
            e += 0.5 * h.shearForce * h.shearForce / (s.ks * s.area);
        } else {
            e += 0.5 * h.shearForce.squaredNorm() / (s.ks * s.area);
            e += 0.5 * h.twistMoment * h.twistMoment / (s.ks * s.polar);
        }
        e += 0.5 * spinNorm2(h.bendMoment) / (s.kn * s.inertia);
        return e;
    }
};

}  // namespace rhizo
