#pragma once
/// Hertz–Mindlin (no-slip) contact with Coulomb slip and the rolling resistance of
/// rolling_resistance_law.hpp, for spheres. Sources: H. Hertz, J. reine angew. Math. 92 (1882)
/// 156–171 (normal force); R. D. Mindlin, J. Appl. Mech. 16 (1949) 259–268 (tangential
/// stiffness); A. Di Renzo & F. P. Di Maio, Chem. Eng. Sci. 59 (2004) 525–541 (the no-slip
/// simplification and its accuracy). As LIGGGHTS' `pair_style granular` with `model hertz`,
/// `tangential history` and an elastic–plastic rolling spring (`rolling_friction epsd2`'s
/// family, here with k_r = k_t·R̄² as in Iwashita & Oda 1998), and YADE's
/// Law2_ScGeom_MindlinPhys_Mindlin (incremental shear force). physics.md §1–3.
///
/// Sign convention (as linear_law.hpp): F_n > 0 is compression; n̂ from i to j; δ > 0 is
/// interpenetration; the force on j is F_n·n̂ + F_s, on i its negative.
///   a     = √(R̄·δ)                       contact radius, δ = overlap − δ_ref
///   F_n^e = 4/3·E*·√R̄·δ^{3/2}             Hertz
///   S_n   = dF_n^e/dδ = 2·E*·a,  S_t = 8·G*·a = S_n/κ*      (Mindlin no-slip)
///   F_n   = F_n^e − c_n·v_n,  c_n = 2·β_n·√(m*·S_n)  (clipped at ≥ 0 when `noTension`)
///   F_s^e ← rot(F_s^e) − S_t·Δδ_s,  |F_s^e| ≤ μ·F_n^e;  F_s = F_s^e − c_s·v_t, c_s =
///   2·β_s·√(m*·S_t) M_r   ← rot(M_r) − k_r·Δθ_b,  k_r = S_t·R̄²,  |M_r| ≤ μ_r·R̄·F_n^e
/// Parameters (ContactParams): E* = `effectiveModulus`, Hertz's 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂
/// (not the PFC deformability modulus the linear laws read from the same field); κ* =
/// `stiffnessRatio` = S_n/S_t = E*/(4G*), for like materials of Poisson ratio ν
/// κ* = (2−ν)/(2(1−ν)) (ν = 0.25: 1.1667; ν = 0.3: 1.2143); μ, μ_r, β_n, β_s as for the linear
/// laws. The damping ratios act on the current tangent stiffness: LIGGGHTS' restitution damping γ_n
/// = 2·√(5/6)·β_e·√(m*·S_n), β_e = −ln e/√(ln²e + π²), is β_n = √(5/6)·β_e. The explicit springs
/// and dashpots (`normalStiffness`, `shearStiffness`, `*DampingCoeff`) have no Hertz meaning and
/// must be 0 (checkParams).
///
/// 2D: plane disks have no Hertz power law (a line contact's force is not a power of δ), so the
/// law is refused in 2D (kIn2D = false) rather than applied per unit thickness.
///
/// Its springs follow the overlap: ContactSprings holds their overlap-free prefactors,
/// kn = 2E*√R̄ [N/m^{3/2}], ks = kn/κ*, cn = 2β_n√(m*·kn) and cs = 2β_s√(m*·ks) [N·s/m^{5/4}], so
/// S_n = kn·δ^{1/2} and c_n = cn·δ^{1/4}; no pass may resolve them once for all pairs.

#include <cmath>
#include <string>
#include <string_view>

#include "core/base/format.hpp"
#include "core/contact/laws/rolling_resistance_law.hpp"

namespace rhizo {

template <int D>
struct HertzMindlinLaw {
    using Params = ContactParams;
    using History = ContactHistory<D>;
    static constexpr bool kIn2D = false;
    static constexpr bool kStiffnessFollowsOverlap = true;
    /// The time-step bound takes the springs at an overlap of at least this fraction of R̄ [-]
    /// (above the ≲ 1–2 % of a well-resolved granular simulation), or at the current overlap when
    /// that is larger: the bound is conservative for impacts up to about this overlap.
    static constexpr double kBoundOverlapRatio = 0.05;

    /// The overlap-free prefactors at radii ri, rj (rj = +inf: a wall, R̄ = ri, m* = mi).
    static ContactSprings springs(const Params& p, double ri, double rj, double invMassI,
                                  double invMassJ) noexcept {
        const double rbar = std::isinf(rj) ? ri : effectiveRadius(ri, rj);
        const double kn = 2.0 * p.effectiveModulus * std::sqrt(rbar);
        const double ks = kn / p.stiffnessRatio;
        const double invSum = invMassI + invMassJ;
        const double reducedMass = invSum > 0.0 ? 1.0 / invSum : 0.0;
        return {kn, ks, 2.0 * p.normalDampingRatio * std::sqrt(reducedMass * kn),
                2.0 * p.shearDampingRatio * std::sqrt(reducedMass * ks)};
    }
    /// The springs and dashpots at `overlap` δ > 0: {S_n, S_t, c_n, c_s}.
    static ContactSprings at(const ContactSprings& s, double overlap) noexcept {
        const double root = std::sqrt(overlap);
        const double quarter = std::sqrt(root);
        return {s.kn * root, s.ks * root, s.cn * quarter, s.cs * quarter};
    }
    /// Tangent normal stiffness S_n at `overlap` [N/m]; 0 when apart.
    static double normalStiffness(const ContactSprings& s, double overlap) noexcept {
        return overlap > 0.0 ? s.kn * std::sqrt(overlap) : 0.0;
    }
    /// ∫F_n^e dδ = 8/15·E*·√R̄·δ^{5/2} = 4/15·kn·δ^{5/2} [J].
    static double normalEnergy(const ContactSprings& s, double overlap) noexcept {
        return overlap > 0.0 ? (4.0 / 15.0) * s.kn * overlap * overlap * std::sqrt(overlap) : 0.0;
    }
    /// Normal energy plus ½|F_s^e|²/S_t and ½|M_r|²/k_r at the current tangent stiffness [J]
    /// (the incremental shear spring is path dependent; this is the energy it would release).
    static double elasticEnergy(const ContactSprings& s, double overlap, const History& h,
                                double effRadius) noexcept {
        if (overlap <= 0.0 || s.ks <= 0.0) return 0.0;
        const ContactSprings now = at(s, overlap);
        double e = normalEnergy(s, overlap) + LinearLaw<D>::shearEnergy(now, h);
        const double kr = now.ks * effRadius * effRadius;
        if (kr > 0.0) e += 0.5 * spinNorm2(h.rollingMoment) / kr;
        return e;
    }
    /// The tangent springs at max(overlap, kBoundOverlapRatio·R̄), with k_r = S_t·R̄².
    static BoundSprings boundSprings(const ContactSprings& s, double overlap,
                                     double effRadius) noexcept {
        const ContactSprings now = at(s, std::fmax(overlap, kBoundOverlapRatio * effRadius));
        return {now.kn, now.ks, now.ks * effRadius * effRadius, now.cn, now.cs};
    }
    /// E* > 0, and no explicit springs or dashpots (they have no Hertz meaning).
    static Status checkParams(const Params& p, std::string_view field) {
        if (p.inert) return Status::ok();
        const std::string f(field);
        if (!(p.effectiveModulus > 0.0)) {
            return invalidArgument(f + ".effectiveModulus = " + fmt(p.effectiveModulus) +
                                   " Pa: must be > 0 for the Hertz-Mindlin law (its stiffness "
                                   "follows from E* and the overlap)");
        }
        const std::pair<const char*, double> unused[] = {
            {".normalStiffness", p.normalStiffness},
            {".shearStiffness", p.shearStiffness},
            {".normalDampingCoeff", p.normalDampingCoeff},
            {".shearDampingCoeff", p.shearDampingCoeff}};
        for (const auto& [name, value] : unused) {
            if (value != 0.0) {
                return invalidArgument(f + name + " = " + fmt(value) +
                                       ": must be 0 for the Hertz-Mindlin law (it takes its "
                                       "springs from effectiveModulus and stiffnessRatio, its "
                                       "dashpots from the damping ratios)");
            }
        }
        return Status::ok();
    }

    /// Pure: no allocation, no I/O, no globals; safe for distinct contacts concurrently.
    static ContactForce<D> evaluate(const ContactSprings& s, const Params& p,
                                    const ContactGeometry<D>& g, const ContactMotion<D>& m,
                                    History& h, double dt) noexcept {
        // The overlap the linear kernel will measure (it applies the same δ_ref rule to h).
        double ref = h.referenceOverlap;
        if (ref > 0.0) ref = std::fmax(0.0, std::fmin(ref, g.overlap));
        const double overlap = g.overlap - ref;
        // The linear kernel with the secant normal stiffness F_n^e/δ = ⅔·S_n and the tangent
        // shear stiffness S_t and dashpots at this overlap (apart: it resets the history).
        ContactSprings now{0.0, 0.0, 0.0, 0.0};
        if (overlap > 0.0) {
            now = at(s, overlap);
            now.kn *= 2.0 / 3.0;
        }
        LinearParts<D> lin = LinearLaw<D>::parts(now, p, g, m, h, dt);
        if (!lin.touching) return lin.force;
        RollingResistanceLaw<D>::addRolling(lin, now.ks, p, g, m, h, dt);
        return lin.force;
    }
};

}  // namespace rhizo
