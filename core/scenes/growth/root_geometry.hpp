#pragma once
/// Geometry helpers shared by the root-growth sources (internal to core/scenes).

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/math/vec.hpp"
#include "core/world/world_state.hpp"

namespace rhizo::root_geometry {

/// Axis-aligned bounds of the walls (a wall with normal ±e_a bounds axis a) [m].
template <int D>
void wallBounds(const WallStore<D>& walls, Vec<D>& lo, Vec<D>& hi) {
    lo = Vec<D>::Constant(-std::numeric_limits<double>::infinity());
    hi = Vec<D>::Constant(std::numeric_limits<double>::infinity());
    for (const auto& w : walls.spec) {
        for (int a = 0; a < D; ++a) {
            if (w.normal[a] == 1.0) lo[a] = std::max(lo[a], w.point[a]);
            if (w.normal[a] == -1.0) hi[a] = std::min(hi[a], w.point[a]);
        }
    }
}

/// Whether a sphere of `radius` at x lies inside the bounds with clearance.
template <int D>
bool insideBounds(const Vec<D>& x, double radius, const Vec<D>& lo, const Vec<D>& hi) {
    for (int a = 0; a < D; ++a) {
        if (!(x[a] - lo[a] > radius && hi[a] - x[a] > radius)) return false;
    }
    return true;
}

/// Cross-section of a root of `radius` [m²] (2D: 2r per metre of thickness).
template <int D>
double crossSection(double radius) {
    return D == 2 ? 2.0 * radius : M_PI * radius * radius;
}

/// 2D: v turned by `angle` [rad] counter-clockwise.
inline Vec2 turnBy(const Vec2& v, double angle, int) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
/// 3D: tilts v by `angle` away from its axis, in a plane set by the branch count (golden angle).
inline Vec3 turnBy(const Vec3& v, double angle, int count) {
    const Vec3 t = v.normalized();
    const Vec3 ref = std::fabs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 e1 = t.cross(ref).normalized();
    const Vec3 e2 = t.cross(e1);
    const double phi = 2.39996322972865332 * count;  // golden angle [rad]
    const Vec3 side = std::cos(phi) * e1 + std::sin(phi) * e2;
    return (std::cos(angle) * t + std::sin(angle) * side).normalized();
}

}  // namespace rhizo::root_geometry
