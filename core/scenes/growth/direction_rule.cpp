#include "core/scenes/growth/direction_rule.hpp"

#include <algorithm>
#include <cmath>

namespace rhizo {

namespace {

Vec2 rotate(const Vec2& v, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// Rodrigues rotation of v by the rotation vector w.
Vec3 rotate(const Vec3& v, const Vec3& w) {
    const double angle = w.norm();
    if (angle == 0.0) return v;
    const Vec3 k = w / angle;
    return v * std::cos(angle) + k.cross(v) * std::sin(angle) +
           k * k.dot(v) * (1.0 - std::cos(angle));
}

/// A unit vector perpendicular to t (3D), deterministic.
Vec3 anyPerpendicular(const Vec3& t) {
    const Vec3 axis = std::fabs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    return t.cross(axis).normalized();
}

}  // namespace

template <int D>
HeadingChoice<D> chooseHeading(const Vec<D>& heading, const Vec<D>& gravity,
                               const Vec<D>& resistance, double segment, double bendingStiffness,
                               double growthForce, double gravitropism, const DirectionRule& rule,
                               bool deflect, int side) noexcept {
    const Vec<D> t = heading.normalized();
    HeadingChoice<D> out;
    out.axial = -resistance.dot(t);
    const Vec<D> lateral = resistance + out.axial * t;  // R − (R·t̂)t̂
    out.lateral = lateral.norm();
    out.soilTurn = out.lateral * segment * segment / (2.0 * bendingStiffness);
    out.stalled = out.axial >= growthForce && !deflect;
    const double gnorm = gravity.norm();
    Vec<D> g = gnorm > 0.0 ? Vec<D>(gravity / gnorm) : Vec<D>::Zero();
    double sinToGravity = 0.0;
    if constexpr (D == 2) {
        sinToGravity = t.x() * g.y() - t.y() * g.x();  // signed: > 0 turns counter-clockwise
    } else {
        sinToGravity = t.cross(g).norm();
    }
    out.gravityTurn = gravitropism * segment * std::fabs(sinToGravity);
    const double soilTurn = deflect ? rule.maxTurn : out.soilTurn;
    if constexpr (D == 2) {
        double soilSign = t.x() * lateral.y() - t.y() * lateral.x();
        soilSign = out.lateral > 0.0 ? (soilSign >= 0.0 ? 1.0 : -1.0) : (deflect ? side : 0.0);
        const double gravSign = sinToGravity > 0.0 ? 1.0 : (sinToGravity < 0.0 ? -1.0 : 0.0);
        double turn = soilSign * soilTurn + gravSign * out.gravityTurn;
        turn = std::clamp(turn, -rule.maxTurn, rule.maxTurn);
        out.heading = rotate(t, turn).normalized();
    } else {
        Vec3 axisSoil = out.lateral > 0.0 ? Vec3(t.cross(lateral / out.lateral))
                                          : (deflect ? anyPerpendicular(t) : Vec3::Zero());
        Vec3 axisGrav = t.cross(g);
        const double an = axisGrav.norm();
        if (an > 0.0) axisGrav /= an;
        Vec3 w = soilTurn * axisSoil + out.gravityTurn * axisGrav;
        const double wn = w.norm();
        if (wn > rule.maxTurn) w *= rule.maxTurn / wn;
        out.heading = rotate(t, w).normalized();
    }
    return out;
}

template HeadingChoice<2> chooseHeading<2>(const Vec2&, const Vec2&, const Vec2&, double, double,
                                           double, double, const DirectionRule&, bool,
                                           int) noexcept;
template HeadingChoice<3> chooseHeading<3>(const Vec3&, const Vec3&, const Vec3&, double, double,
                                           double, double, const DirectionRule&, bool,
                                           int) noexcept;

}  // namespace rhizo
