#pragma once
/// Linear spring–dashpot contact with Coulomb slip (PFC "linear" model; Cundall & Strack 1979;
/// Itasca PFC manual, linear contact model). physics.md §1.
///
/// Sign convention: F_n > 0 is compression; n̂ from i to j; the force on j is F_n·n̂ + F_s.
///   F_n^l = k_n·(δ − δ_ref) for δ > δ_ref, else no contact (history reset)
///   F_n   = F_n^l − c_n·v_n          (v_n = relative normal velocity, > 0 when separating),
///           clipped at ≥ 0 when `noTension`
///   F_s^l ← rot(F_s^l) − k_s·Δδ_s,   |F_s^l| ≤ μ·F_n^l (slip), Δδ_s = v_t·Δt
///   F_s   = F_s^l − c_s·v_t           (c_s off while sliding unless `shearDashpotWhileSliding`)
/// The Coulomb limit uses the linear (spring) normal force, as PFC does.
/// Beside the kernel it provides what contact_law.hpp asks of every law: its springs, its elastic
/// energy ½k_n·δ² + ½|F_s^l|²/k_s, and its stiffnesses for the time-step bound (constant in δ).

#include <string_view>

#include "core/base/status.hpp"
#include "core/contact/contact_geometry.hpp"
#include "core/contact/contact_history.hpp"
#include "core/contact/contact_params.hpp"

namespace rhizo {

/// Result of the normal and shear parts, for laws that build on this one.
template <int D>
struct LinearParts {
    ContactForce<D> force;
    double springNormalForce;  ///< F_n^l [N], ≥ 0
    bool touching;
};

template <int D>
struct LinearLaw {
    using Params = ContactParams;
    using History = ContactHistory<D>;
    /// Defined for plane disks of unit thickness (the springs are per metre).
    static constexpr bool kIn2D = true;
    /// The springs do not change with the overlap: a pass may resolve them once when they do
    /// not depend on radii or masses either (contact_pass.cpp's fixed-spring path).
    static constexpr bool kStiffnessFollowsOverlap = false;

    /// The springs and dashpots of a contact at radii ri, rj (rj = +inf: a wall) [N/m, N·s/m].
    static ContactSprings springs(const Params& p, double ri, double rj, double invMassI,
                                  double invMassJ) noexcept {
        return resolveSprings<D>(p, ri, rj, invMassI, invMassJ);
    }
    /// Tangent normal stiffness dF_n/dδ at `overlap` δ − δ_ref [N/m].
    static double normalStiffness(const ContactSprings& s, double /*overlap*/) noexcept {
        return s.kn;
    }
    /// Elastic energy of the normal spring at `overlap` δ − δ_ref > 0: ½k_n·δ² [J].
    static double normalEnergy(const ContactSprings& s, double overlap) noexcept {
        return 0.5 * s.kn * overlap * overlap;
    }
    /// Energy ½|F_s^l|²/k_s of the shear spring [J].
    static double shearEnergy(const ContactSprings& s, const History& h) noexcept {
        if constexpr (D == 2) {
            return 0.5 * h.shearForce * h.shearForce / s.ks;
        } else {
            return 0.5 * h.shearForce.squaredNorm() / s.ks;
        }
    }
    /// Elastic energy of the contact (normal and shear springs) at `overlap` δ − δ_ref [J]; 0 when
    /// apart or for an inert pair (no springs).
    static double elasticEnergy(const ContactSprings& s, double overlap, const History& h,
                                double /*effRadius*/) noexcept {
        if (overlap <= 0.0 || s.ks <= 0.0) return 0.0;
        return normalEnergy(s, overlap) + shearEnergy(s, h);
    }
    /// The springs the time-step bound counts (no rolling spring) at any overlap.
    static BoundSprings boundSprings(const ContactSprings& s, double /*overlap*/,
                                     double /*effRadius*/) noexcept {
        return {s.kn, s.ks, 0.0, s.cn, s.cs};
    }
    /// Rules of this law beyond validateContactParams' common bounds: none.
    static Status checkParams(const Params& /*p*/, std::string_view /*field*/) {
        return Status::ok();
    }

    /// Pure: no allocation, no I/O, no globals; safe for distinct contacts concurrently.
    static LinearParts<D> parts(const ContactSprings& s, const Params& p,
                                const ContactGeometry<D>& g, const ContactMotion<D>& m,
                                History& h, double dt) noexcept {
        LinearParts<D> out;
        if (h.referenceOverlap > 0.0) {
            h.referenceOverlap = std::fmax(0.0, std::fmin(h.referenceOverlap, g.overlap));
        }
        const double overlap = g.overlap - h.referenceOverlap;
        if (overlap <= 0.0) {
            const double ref = h.referenceOverlap;
            h = History::zero();
            h.referenceOverlap = ref;
            out.force.forceOnJ.setZero();
            out.force.torqueOnI = zeroSpin<D>();
            out.force.torqueOnJ = zeroSpin<D>();
            out.springNormalForce = 0.0;
            out.touching = false;
            return out;
        }
        const double fnSpring = s.kn * overlap;
        const double vn = m.relVelocity.dot(g.normal);
        double fn = fnSpring - s.cn * vn;
        // As std::fmax(fn, 0.0) (NaN gives 0; fn is never −0 here as F_n^l ≥ +0), without the
        // libm call GCC emits for fmax.
        if (p.noTension && !(fn > 0.0)) fn = 0.0;
        const double limit = p.friction * fnSpring;
        Tangent<D> shear;
        if constexpr (D == 2) {
            const double vt = m.relVelocity.dot(tangentOf(g.normal));
            double fs = h.shearForce - s.ks * vt * dt;
            const bool sliding = std::fabs(fs) > limit;
            if (sliding) fs = std::copysign(limit, fs);
            h.shearForce = fs;
            const double cs = (sliding && !p.shearDashpotWhileSliding) ? 0.0 : s.cs;
            shear = fs - cs * vt;
            out.force.forceOnJ = fn * g.normal + shear * tangentOf(g.normal);
        } else {
            const Vec3 vt = m.relVelocity - vn * g.normal;
            Vec3 fs = rotateIntoPlane(h.shearForce, g.normal) - s.ks * dt * vt;
            const double mag2 = fs.squaredNorm();
            const bool sliding = mag2 > limit * limit;
            if (sliding) fs *= limit / std::sqrt(mag2);
            h.shearForce = fs;
            const double cs = (sliding && !p.shearDashpotWhileSliding) ? 0.0 : s.cs;
            shear = fs - cs * vt;
            out.force.forceOnJ = fn * g.normal + shear;
        }
        shearTorques(g, shear, out.force.torqueOnI, out.force.torqueOnJ);
        out.springNormalForce = fnSpring;
        out.touching = true;
        return out;
    }

    static ContactForce<D> evaluate(const ContactSprings& s, const Params& p,
                                    const ContactGeometry<D>& g, const ContactMotion<D>& m,
                                    History& h, double dt) noexcept {
        return parts(s, p, g, m, h, dt).force;
    }
};

}  // namespace rhizo
