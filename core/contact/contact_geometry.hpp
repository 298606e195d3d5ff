#pragma once
/// The geometry and relative motion of one contact, and the force it produces, in the form every
/// contact and bond law takes. Convention: n̂ points from body i to body j (for a wall contact,
/// from the particle to the wall); overlap δ > 0 means interpenetration; `forceOnJ` is the force
/// body j receives (body i receives its negative); torques are about each body's centre.

#include "core/math/vec.hpp"

namespace rhizo {

template <int D>
struct ContactGeometry {
    Vec<D> normal;     ///< unit n̂ from i to j
    double overlap;    ///< δ = Ri + Rj − |xj − xi| [m] (wall: R − distance)
    double armI;       ///< lever from i's centre to the contact point, Ri − δ/2 [m]
    double armJ;       ///< lever from j's centre, Rj − δ/2 [m] (wall: 0)
    double effRadius;  ///< R̄ = Ri·Rj/(Ri+Rj) [m] (wall: Ri)
};

template <int D>
struct ContactMotion {
    Vec<D> relVelocity;  ///< velocity of j's contact point minus i's [m/s]
    Spin<D> relSpin;     ///< ωj − ωi [rad/s]
};

template <int D>
struct ContactForce {
    Vec<D> forceOnJ;   ///< [N]
    Spin<D> torqueOnI;  ///< [N·m]
    Spin<D> torqueOnJ;  ///< [N·m]
};

/// Tangential unit vector of a 2D contact: t̂ = perp(n̂).
inline Vec2 tangentOf(const Vec2& n) { return {-n.y(), n.x()}; }

/// Effective radius R̄ = Ri·Rj/(Ri+Rj) of a ball–ball pair [m].
inline double effectiveRadius(double ri, double rj) noexcept { return ri * rj / (ri + rj); }

/// Geometry of a ball–ball pair from the centre offset d = xj − xi, its squared length
/// `dist2` = d.squaredNorm() (computed by the caller, which may have needed it already) and
/// the radii, all but `effRadius` (left at 0: a division that only some laws need). Requires
/// d ≠ 0.
template <int D>
inline ContactGeometry<D> ballBallFrame(const Vec<D>& d, double dist2, double ri,
                                        double rj) noexcept {
    const double dist = std::sqrt(dist2);  // = d.norm(), bit for bit
    ContactGeometry<D> g;
    g.normal = d / dist;
    g.overlap = ri + rj - dist;
    g.armI = ri - 0.5 * g.overlap;
    g.armJ = rj - 0.5 * g.overlap;
    g.effRadius = 0.0;
    return g;
}

/// Geometry of a ball of centre x and radius r against a wall through `wallPoint` with the unit
/// normal `wallNormal` pointing into the domain: n̂ = −wallNormal (from the ball to the wall),
/// δ = r − distance, armI = r − δ/2, armJ = 0, R̄ = r. δ ≤ 0: apart (−δ is the gap).
template <int D>
inline ContactGeometry<D> ballWallFrame(const Vec<D>& x, double r, const Vec<D>& wallPoint,
                                        const Vec<D>& wallNormal) noexcept {
    const double dist = (x - wallPoint).dot(wallNormal);
    ContactGeometry<D> g;
    g.normal = -wallNormal;
    g.overlap = r - dist;
    g.armI = r - 0.5 * g.overlap;
    g.armJ = 0.0;
    g.effRadius = r;
    return g;
}

/// Geometry of a ball–ball pair from centres and radii. Requires xj ≠ xi.
template <int D>
inline ContactGeometry<D> ballBallGeometry(const Vec<D>& xi, const Vec<D>& xj, double ri,
                                           double rj) noexcept {
    const Vec<D> d = xj - xi;
    ContactGeometry<D> g = ballBallFrame<D>(d, d.squaredNorm(), ri, rj);
    g.effRadius = effectiveRadius(ri, rj);
    return g;
}

/// Relative motion at the contact point.
template <int D>
inline ContactMotion<D> relativeMotion(const ContactGeometry<D>& g, const Vec<D>& vi,
                                       const Spin<D>& wi, const Vec<D>& vj,
                                       const Spin<D>& wj) noexcept {
    const Vec<D> leverI = g.armI * g.normal;
    const Vec<D> leverJ = -g.armJ * g.normal;
    ContactMotion<D> m;
    m.relVelocity = (vj + cross(wj, leverJ)) - (vi + cross(wi, leverI));
    if constexpr (D == 2) {
        m.relSpin = wj - wi;
    } else {
        m.relSpin = wj - wi;
    }
    return m;
}

/// Torques of a tangential force Fs on j (and −Fs on i) applied at the contact point:
/// τi = −armI·(n̂ × Fs), τj = −armJ·(n̂ × Fs). In 2D n̂ × (Fs·t̂) = Fs.
inline void shearTorques(const ContactGeometry<2>& g, double shearOnJ, double& ti, double& tj) {
    ti = -g.armI * shearOnJ;
    tj = -g.armJ * shearOnJ;
}
inline void shearTorques(const ContactGeometry<3>& g, const Vec3& shearOnJ, Vec3& ti, Vec3& tj) {
    const Vec3 nxf = g.normal.cross(shearOnJ);
    ti = -g.armI * nxf;
    tj = -g.armJ * nxf;
}

/// Rotates a stored in-plane vector into the current contact plane, keeping its magnitude
/// (the history "rotated with the contact plane", physics.md §1).
inline Vec3 rotateIntoPlane(const Vec3& stored, const Vec3& n) noexcept {
    const double before2 = stored.squaredNorm();
    if (before2 == 0.0) return stored;
    Vec3 projected = stored - stored.dot(n) * n;
    const double after2 = projected.squaredNorm();
    if (after2 == 0.0) return Vec3::Zero();
    return projected * std::sqrt(before2 / after2);
}

}  // namespace rhizo
