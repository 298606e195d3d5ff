#pragma once
/// Linear contact with linear rolling resistance (PFC "rrlinear"; Iwashita & Oda, J. Eng. Mech.
/// 124 (1998); Ai, Chen, Rotter & Ooi, Powder Technol. 206 (2011), type C without dashpot).
/// physics.md §2.
///
/// The linear law of linear_law.hpp plus an elastic–perfectly-plastic rolling spring:
///   k_r = k_s·R̄²,  M_r ← rot(M_r) − k_r·Δθ_b,  |M_r| ≤ μ_r·R̄·F_n^l
/// Δθ_b = (ωj − ωi)·Δt with the twist about n̂ projected out (3D). M_r acts on j, −M_r on i;
/// forces are unchanged. When F_n^l drops the stored moment is cut back at once.

#include <cstdint>

#include "core/contact/laws/linear_law.hpp"

namespace rhizo {

template <int D>
struct RollingResistanceLaw {
    using Params = ContactParams;
    using History = ContactHistory<D>;

    /// Pure: no allocation, no I/O, no globals; safe for distinct contacts concurrently.
    static ContactForce<D> evaluate(const ContactSprings& s, const Params& p,
                                    const ContactGeometry<D>& g, const ContactMotion<D>& m,
                                    History& h, double dt) noexcept {
        LinearParts<D> lin = LinearLaw<D>::parts(s, p, g, m, h, dt);
        if (!lin.touching) return lin.force;
        const double kr = s.ks * g.effRadius * g.effRadius;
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
        return lin.force;
    }
};

/// Which law the soil contacts use; chosen once per pass, never per contact.
enum class ContactModel : std::uint8_t { kLinear = 0, kRollingResistance = 1 };

}  // namespace rhizo
