#pragma once
/// Linear contact with linear rolling resistance (PFC "rrlinear"; Iwashita & Oda, J. Eng. Mech.
/// 124 (1998); Ai, Chen, Rotter & Ooi, Powder Technol. 206 (2011), type C without dashpot).
/// physics.md §2.
///
/// The linear law of linear_law.hpp plus an elastic–perfectly-plastic rolling spring:
///   k_r = k_s·R̄²,  M_r ← rot(M_r) − k_r·Δθ_b,  |M_r| ≤ μ_r·R̄·F_n^l
/// Δθ_b = (ωj − ωi)·Δt with the twist about n̂ projected out (3D). M_r acts on j, −M_r on i;
/// forces are unchanged. When F_n^l drops the stored moment is cut back at once.
/// Elastic energy: the linear law's plus ½|M_r|²/k_r; the time-step bound counts k_r too.

#include "core/contact/laws/linear_law.hpp"

namespace rhizo {

/// Builds on LinearLaw: its springs, normal stiffness and energy, parameters and checks are the
/// linear law's (inherited); the energy, the time-step springs and the kernel add the rolling
/// spring.
template <int D>
struct RollingResistanceLaw : LinearLaw<D> {
    using typename LinearLaw<D>::Params;
    using typename LinearLaw<D>::History;

    /// The linear law's energy plus ½|M_r|²/k_r, k_r = k_s·R̄² [J].
    static double elasticEnergy(const ContactSprings& s, double overlap, const History& h,
                                double effRadius) noexcept {
        if (overlap <= 0.0 || s.ks <= 0.0) return 0.0;
        double e = LinearLaw<D>::elasticEnergy(s, overlap, h, effRadius);
        const double kr = s.ks * effRadius * effRadius;
        if (kr > 0.0) e += 0.5 * spinNorm2(h.rollingMoment) / kr;
        return e;
    }
    /// The linear law's springs and the rolling spring k_r = k_s·R̄² [N·m/rad].
    static BoundSprings boundSprings(const ContactSprings& s, double /*overlap*/,
                                     double effRadius) noexcept {
        return {s.kn, s.ks, s.ks * effRadius * effRadius, s.cn, s.cs};
    }

    /// Pure: no allocation, no I/O, no globals; safe for distinct contacts concurrently.
    static ContactForce<D> evaluate(const ContactSprings& s, const Params& p,
                                    const ContactGeometry<D>& g, const ContactMotion<D>& m,
                                    History& h, double dt) noexcept {
        LinearParts<D> lin = LinearLaw<D>::parts(s, p, g, m, h, dt);
        if (!lin.touching) return lin.force;
        addRolling(lin, s.ks, p, g, m, h, dt);
        return lin.force;
    }

    /// Adds the rolling spring k_r = ks·R̄² to the touching contact `lin` (for laws that build on
    /// this one with their own shear stiffness `ks` [N/m]).
    static void addRolling(LinearParts<D>& lin, double ks, const Params& p,
                           const ContactGeometry<D>& g, const ContactMotion<D>& m, History& h,
                           double dt) noexcept {
        const double kr = ks * g.effRadius * g.effRadius;
        const double limit = p.rollingFriction * g.effRadius * lin.springNormalForce;
        if constexpr (D == 2) {
            double mr = h.rollingMoment - kr * m.relSpin * dt;
            if (std::fabs(mr) > limit) mr = std::copysign(limit, mr);
            h.rollingMoment = mr;
            lin.force.torqueOnI -= mr;
            lin.force.torqueOnJ += mr;
        } else {
            const Vec3 bend = m.relSpin - m.relSpin.dot(g.normal) * g.normal;
            Vec3 mr = rotateIntoPlane(h.rollingMoment, g.normal) - kr * dt * bend;
            const double mag2 = mr.squaredNorm();
            if (mag2 > limit * limit) mr *= limit / std::sqrt(mag2);
            h.rollingMoment = mr;
            lin.force.torqueOnI -= mr;
            lin.force.torqueOnJ += mr;
        }
    }
};

}  // namespace rhizo
