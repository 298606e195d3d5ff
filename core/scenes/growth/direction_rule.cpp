#include "core/scenes/growth/direction_rule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rhizo {

namespace {

Vec2 rotate(const Vec2& v, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// A unit vector perpendicular to t (3D), deterministic.
Vec3 anyPerpendicular(const Vec3& t) {
    const Vec3 axis = std::fabs(t.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    return t.cross(axis).normalized();
}

/// The turn [rad] the sine law makes over `segment` from an angle φ to gravity, capped.
double gravitropicTurn(double phi, double gravitropism, double segment, double maxTurn) {
    const double after = 2.0 * std::atan(std::tan(0.5 * phi) * std::exp(-gravitropism * segment));
    return std::min(phi - after, maxTurn);
}

}  // namespace

template <int D>
double angleBetween(const Vec<D>& a, const Vec<D>& b) noexcept {
    if constexpr (D == 2) {
        return std::fabs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)));
    } else {
        return std::atan2(a.cross(b).norm(), a.dot(b));
    }
}

template <int D>
Vec<D> freeGrowthHeading(const Vec<D>& previous, const Vec<D>& gravity, double gravitropism,
                         double segment, double maxTurn) noexcept {
    const Vec<D> t = previous.normalized();
    const double gn = gravity.norm();
    if (gn == 0.0 || gravitropism == 0.0) return t;
    const Vec<D> g = gravity / gn;
    if constexpr (D == 2) {
        const double cross = t.x() * g.y() - t.y() * g.x();  // > 0: gravity counter-clockwise
        const double phi = std::atan2(std::fabs(cross), t.dot(g));
        const double turn = gravitropicTurn(phi, gravitropism, segment, maxTurn);
        return rotate(t, cross >= 0.0 ? turn : -turn).normalized();
    } else {
        const Vec3 across = g - g.dot(t) * t;  // towards gravity, perpendicular to t
        const double an = across.norm();
        if (an == 0.0) return t;  // along gravity, or against it (an unstable balance)
        const double phi = std::atan2(an, t.dot(g));
        const double turn = gravitropicTurn(phi, gravitropism, segment, maxTurn);
        return (std::cos(turn) * t + std::sin(turn) * (across / an)).normalized();
    }
}

template <int D>
std::vector<Vec<D>> candidateHeadings(const Vec<D>& previous, const Vec<D>& free,
                                      const Vec<D>& gravity, const DirectionRule& rule) {
    const Vec<D> t = previous.normalized();
    const int m = rule.candidates;
    const double step = rule.maxTurn / m;
    std::vector<Vec<D>> out;
    out.push_back(free.normalized());
    out.push_back(t);
    if constexpr (D == 2) {
        for (int k = 1; k <= m; ++k) {
            out.push_back(rotate(t, k * step).normalized());
            out.push_back(rotate(t, -k * step).normalized());
        }
    } else {
        Vec3 e1 = gravity - gravity.dot(t) * t;  // the first azimuth points towards gravity
        e1 = e1.norm() > 1e-12 * std::max(1.0, gravity.norm()) ? Vec3(e1.normalized())
                                                               : anyPerpendicular(t);
        const Vec3 e2 = t.cross(e1);
        for (int k = 1; k <= m; ++k) {
            const double polar = k * step;
            const int azimuths = 6 * k;
            for (int a = 0; a < azimuths; ++a) {
                const double psi = 2.0 * M_PI * a / azimuths;
                const Vec3 side = std::cos(psi) * e1 + std::sin(psi) * e2;
                out.push_back((std::cos(polar) * t + std::sin(polar) * side).normalized());
            }
        }
    }
    return out;
}

double bendingCoefficient(double tipBendingStiffness, double growthForce, double segment) noexcept {
    return tipBendingStiffness / (2.0 * growthForce * segment * segment);
}

HeadingPick leastCostHeading(std::span<const double> impedance, std::span<const double> offFree,
                             std::span<const std::uint8_t> excluded, double growthForce,
                             double bending) noexcept {
    auto scan = [&](bool needPassable) {
        HeadingPick best{-1, std::numeric_limits<double>::infinity(), false};
        for (std::size_t k = 0; k < impedance.size(); ++k) {
            if (excluded[k]) continue;
            const bool passable = impedance[k] < growthForce;
            if (needPassable && !passable) continue;
            const double cost = impedance[k] / growthForce + bending * offFree[k] * offFree[k];
            // Strictly better by more than round-off: ties keep the earlier candidate.
            if (best.index < 0 || cost < best.cost - 1e-12 * std::max(1.0, std::fabs(best.cost))) {
                best = {static_cast<std::int32_t>(k), cost, passable};
            }
        }
        return best;
    };
    const HeadingPick passable = scan(true);
    return passable.index >= 0 ? passable : scan(false);
}

template double angleBetween<2>(const Vec2&, const Vec2&) noexcept;
template double angleBetween<3>(const Vec3&, const Vec3&) noexcept;
template Vec2 freeGrowthHeading<2>(const Vec2&, const Vec2&, double, double, double) noexcept;
template Vec3 freeGrowthHeading<3>(const Vec3&, const Vec3&, double, double, double) noexcept;
template std::vector<Vec2> candidateHeadings<2>(const Vec2&, const Vec2&, const Vec2&,
                                                const DirectionRule&);
template std::vector<Vec3> candidateHeadings<3>(const Vec3&, const Vec3&, const Vec3&,
                                                const DirectionRule&);

}  // namespace rhizo
