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

/// Area fractions of the loosest and densest packings of disks 1.5–2.5 mm in diameter (uniform by
/// number), measured with rhizo's specimen generator (radius expansion, E* = 10 MPa, 5 kPa servo
/// walls, 40 mm box, seeds 7 and 8; solid area of the grains centred ≥ 5 mm from the walls over
/// that area; tests/bench/README.md "Least resistance"): the loosest at the soil's full friction
/// (μ = 0.5, no lowering: it jams at wall-box porosity 0.25) 0.773 and 0.778; the densest with
/// the friction lowered towards 0 to the generator's densest target (porosity 0.198, 0.005 above
/// the frictionless jam) 0.811 and 0.820. Root_spec.hpp, DirectionRule::loosestSolidFraction.
constexpr double kLoosestDisks = 0.776;
constexpr double kDensestDisks = 0.815;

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

template <int D>
double ballMeasure(double r) noexcept {
    if constexpr (D == 2) {
        return M_PI * r * r;
    } else {
        return 4.0 / 3.0 * M_PI * r * r * r;
    }
}

template <int D>
double sharedMeasure(double a, double b, double distance) noexcept {
    if (distance >= a + b) return 0.0;
    if (distance <= std::fabs(a - b)) return ballMeasure<D>(std::min(a, b));
    const double d = distance;
    if constexpr (D == 2) {  // two circular segments, cut by the chord
        const double ca = std::clamp((d * d + a * a - b * b) / (2.0 * d * a), -1.0, 1.0);
        const double cb = std::clamp((d * d + b * b - a * a) / (2.0 * d * b), -1.0, 1.0);
        const double kite =
            0.5 * std::sqrt(std::max(0.0, (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b)));
        return a * a * std::acos(ca) + b * b * std::acos(cb) - kite;
    } else {  // two spherical caps, cut by the plane of the circle where the spheres meet
        const double h = a + b - d;
        return M_PI * h * h * (d * d + 2.0 * d * (a + b) - 3.0 * (a - b) * (a - b)) / (12.0 * d);
    }
}

template <int D>
double windowSolidFraction(std::span<const Vec<D>> position, std::span<const double> radius,
                           std::span<const std::int32_t> members, const Vec<D>& centre,
                           double window) noexcept {
    double solid = 0.0;
    for (const std::int32_t p : members) {
        const auto q = static_cast<std::size_t>(p);
        solid += sharedMeasure<D>(window, radius[q], (position[q] - centre).norm());
    }
    return std::min(1.0, solid / ballMeasure<D>(window));
}

double relativeDensity(double solid, double loosest, double densest) noexcept {
    if (solid <= 0.0) return -std::numeric_limits<double>::infinity();
    auto voidRatio = [](double phi) { return (1.0 - phi) / phi; };
    const double eMax = voidRatio(loosest), eMin = voidRatio(densest);
    return (eMax - voidRatio(solid)) / (eMax - eMin);
}

double densityFactor(double relative, double exponent) noexcept {
    if (exponent == 0.0) return 1.0;
    return std::exp(exponent * std::min(relative, 1.0));
}

template <int D>
PackingLimits packingLimits(const DirectionRule& rule) noexcept {
    if (rule.loosestSolidFraction > 0.0)
        return {rule.loosestSolidFraction, rule.densestSolidFraction};
    if constexpr (D == 2) {
        return {kLoosestDisks, kDensestDisks};
    } else {
        return {0.555, 0.64};
    }
}

template PackingLimits packingLimits<2>(const DirectionRule&) noexcept;
template PackingLimits packingLimits<3>(const DirectionRule&) noexcept;
template double ballMeasure<2>(double) noexcept;
template double ballMeasure<3>(double) noexcept;
template double sharedMeasure<2>(double, double, double) noexcept;
template double sharedMeasure<3>(double, double, double) noexcept;
template double windowSolidFraction<2>(std::span<const Vec2>, std::span<const double>,
                                       std::span<const std::int32_t>, const Vec2&, double) noexcept;
template double windowSolidFraction<3>(std::span<const Vec3>, std::span<const double>,
                                       std::span<const std::int32_t>, const Vec3&, double) noexcept;
template double angleBetween<2>(const Vec2&, const Vec2&) noexcept;
template double angleBetween<3>(const Vec3&, const Vec3&) noexcept;
template Vec2 freeGrowthHeading<2>(const Vec2&, const Vec2&, double, double, double) noexcept;
template Vec3 freeGrowthHeading<3>(const Vec3&, const Vec3&, double, double, double) noexcept;
template std::vector<Vec2> candidateHeadings<2>(const Vec2&, const Vec2&, const Vec2&,
                                                const DirectionRule&);
template std::vector<Vec3> candidateHeadings<3>(const Vec3&, const Vec3&, const Vec3&,
                                                const DirectionRule&);

}  // namespace rhizo
