#pragma once
/// Small scene builders and accessors shared by the physics verification tests
/// (physics.md §8, tests/core/v*_test.cpp). Everything here is test-only convenience: it builds
/// WorldSpecs from a handful of physical numbers and reads bodies back by stable id.
///
/// Conventions: in 2D a body is a disk of unit thickness (mass and stiffness per metre); the
/// "vertical" axis is y in both dimensions, so a flat floor is the wall through the origin with
/// normal +y, and 3D scenes keep their motion in the xy-plane unless a test says otherwise.

#include <cmath>
#include <cstdint>

#include "core/world/world.hpp"

namespace rhizo::test {

/// Standard gravity [m/s²].
inline constexpr double kGravity = 9.81;

/// (x, y) in 2D, (x, y, z) in 3D.
template <int D>
Vec<D> vec(double x, double y, double z = 0.0) {
    if constexpr (D == 2) {
        return Vec2(x, y);
    } else {
        return Vec3(x, y, z);
    }
}

/// A spin about the z axis [rad/s]: the scalar in 2D, (0, 0, ω) in 3D.
template <int D>
Spin<D> spinZ(double omega) {
    if constexpr (D == 2) {
        return omega;
    } else {
        return Vec3(0.0, 0.0, omega);
    }
}

/// The z component of a spin, torque or moment.
template <int D>
double zOf(const Spin<D>& s) {
    if constexpr (D == 2) {
        return s;
    } else {
        return s.z();
    }
}

/// Mass of a disk (2D, per metre) or sphere (3D) [kg].
template <int D>
double bodyMass(double density, double radius) {
    return density * bodyVolume<D>(radius);
}

/// I/(mR²) [-]: ½ for a disk, 2/5 for a sphere.
template <int D>
inline constexpr double kInertiaRatio = kInertiaFactor<D>;

/// Linear contact with explicit springs: k_n [N/m], k_s [N/m], Coulomb μ [-].
inline ContactParams springContact(double kn, double ks, double friction) {
    ContactParams c;
    c.normalStiffness = kn;
    c.shearStiffness = ks;
    c.friction = friction;
    return c;
}

/// A spec with one material of `density` [kg/m³] and contact parameters `contact`.
template <int D>
WorldSpec<D> oneMaterialSpec(double density, const ContactParams& contact, double timeStep) {
    WorldSpec<D> spec;
    spec.settings.timeStep = timeStep;
    spec.materials.density = {density};
    spec.materials.contact = {contact};
    return spec;
}

/// The floor: a wall through the origin with normal +y.
template <int D>
WallSpec<D> floorWall() {
    WallSpec<D> wall;
    wall.point = Vec<D>::Zero();
    wall.normal = vec<D>(0.0, 1.0);
    return wall;
}

/// One ball on the floor, centre at height R − overlap [m], with velocity and spin.
struct BallOnFloor {
    double radius = 5e-3;    ///< R [m]
    double density = 2500;   ///< ρ [kg/m³]
    double overlap = 0.0;    ///< initial overlap with the floor [m]
    double velocityX = 0.0;  ///< [m/s]
    double velocityY = 0.0;  ///< [m/s]
};

template <int D>
WorldSpec<D> oneBallOnFloor(const BallOnFloor& b, const ContactParams& contact, double timeStep) {
    WorldSpec<D> spec = oneMaterialSpec<D>(b.density, contact, timeStep);
    spec.walls = {floorWall<D>()};
    ParticleSpec<D> p;
    p.radius = b.radius;
    p.position = vec<D>(0.0, b.radius - b.overlap);
    p.velocity = vec<D>(b.velocityX, b.velocityY);
    spec.particles = {p};
    return spec;
}

/// Two equal balls on the x axis, centres `gap` [m] beyond touching (negative: overlap).
template <int D>
WorldSpec<D> twoBallsOnX(double radius, double density, const ContactParams& contact,
                         double timeStep, double gap) {
    WorldSpec<D> spec = oneMaterialSpec<D>(density, contact, timeStep);
    ParticleSpec<D> a, b;
    a.radius = b.radius = radius;
    a.position = vec<D>(0.0, 0.0);
    b.position = vec<D>(2.0 * radius + gap, 0.0);
    spec.particles = {a, b};
    return spec;
}

template <int D>
const Vec<D>& positionOf(const World<D>& w, ParticleId id) {
    return w.state().particles.position[w.indexOf(id)];
}
template <int D>
const Vec<D>& velocityOf(const World<D>& w, ParticleId id) {
    return w.state().particles.velocity[w.indexOf(id)];
}
template <int D>
const Spin<D>& spinOf(const World<D>& w, ParticleId id) {
    return w.state().particles.spin[w.indexOf(id)];
}
template <int D>
const Spin<D>& torqueOf(const World<D>& w, ParticleId id) {
    return w.state().particles.torque[w.indexOf(id)];
}

/// Overlap of the first listed pair [m] (≤ 0 when apart), for two-body scenes.
template <int D>
double pairOverlap(const World<D>& w) {
    const auto& ps = w.state().particles;
    return ps.radius[0] + ps.radius[1] - (ps.position[1] - ps.position[0]).norm();
}

}  // namespace rhizo::test
