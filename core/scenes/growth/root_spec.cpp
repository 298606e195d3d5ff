/// Validation of growth specs: every field range-checked, with the field path in the message.

#include "core/scenes/growth/root_spec.hpp"

#include <cmath>
#include <limits>

#include "core/base/format.hpp"

namespace rhizo {

template <int D>
Status validateRootSeed(std::size_t index, const Vec<D>& seed, const Vec<D>& lo, const Vec<D>& hi) {
    for (int a = 0; a < D; ++a) {
        if (!std::isfinite(seed[a]) || seed[a] <= lo[a] || seed[a] >= hi[a]) {
            return invalidArgument("growth.roots[" + std::to_string(index) + "].seed[" +
                                   std::to_string(a) + "] = " + fmt(seed[a]) +
                                   " m: must lie inside the box (" + fmt(lo[a]) + ", " +
                                   fmt(hi[a]) + ")");
        }
    }
    return Status::ok();
}

template <int D>
Status validateGrowthSpec(const GrowthSpec<D>& spec, const Vec<D>& lo, const Vec<D>& hi) {
    if (spec.roots.empty()) return invalidArgument("growth.roots: at least one root is needed");
    if (!(spec.maxTimeStep > 0.0) || !std::isfinite(spec.maxTimeStep)) {
        return invalidArgument("growth.maxTimeStep = " + fmt(spec.maxTimeStep) +
                               " s: must be finite and > 0");
    }
    if (spec.maxSteps < 1) return invalidArgument("growth.maxSteps must be >= 1");
    if (!spec.gravitropismDirection.allFinite() || spec.gravitropismDirection.norm() == 0.0) {
        return invalidArgument("growth.gravitropismDirection: must be finite and non-zero");
    }
    if (!(spec.surcharge >= 0.0 && std::isfinite(spec.surcharge)))
        return invalidArgument("growth.surcharge = " + fmt(spec.surcharge) + " Pa: must be >= 0");
    for (std::size_t k = 0; k < spec.roots.size(); ++k) {
        const RootSpec<D>& r = spec.roots[k];
        const std::string p = "growth.roots[" + std::to_string(k) + "]";
        if (r.seed) RHIZO_RETURN_IF_ERROR(validateRootSeed(k, *r.seed, lo, hi));
        if (!r.direction.allFinite() || r.direction.norm() == 0.0) {
            return invalidArgument(p + ".direction: must be finite and non-zero");
        }
        double smallestSide = std::numeric_limits<double>::infinity();
        for (int a = 0; a < D; ++a) smallestSide = std::min(smallestSide, hi[a] - lo[a]);
        if (!std::isfinite(r.diameter) || r.diameter <= 0.0 || r.diameter >= smallestSide) {
            return invalidArgument(p + ".diameter = " + fmt(r.diameter) +
                                   " m: must be > 0 and below the box size " + fmt(smallestSide) +
                                   " m");
        }
        if (!std::isfinite(r.segmentLength) || r.segmentLength <= 0.0) {
            return invalidArgument(p + ".segmentLength = " + fmt(r.segmentLength) +
                                   " m: must be > 0");
        }
        if (!std::isfinite(r.totalLength) || r.totalLength <= 0.0) {
            return invalidArgument(p + ".totalLength = " + fmt(r.totalLength) + " m: must be > 0");
        }
        if (!std::isfinite(r.taper) || r.taper < 0.0 ||
            r.diameter - r.taper * r.totalLength <= 0.0) {
            return invalidArgument(p + ".taper = " + fmt(r.taper) +
                                   " m/m: must be >= 0 and leave a positive diameter at the tip "
                                   "(diameter - taper x totalLength = " +
                                   fmt(r.diameter - r.taper * r.totalLength) + " m)");
        }
        if (!(r.material.density > 0.0))
            return invalidArgument(p + ".material.density = " + fmt(r.material.density) +
                                   " kg/m^3: must be > 0");
        if (!(r.material.soilFriction >= 0.0))
            return invalidArgument(p + ".material.soilFriction must be >= 0");
        if (!(r.material.soilRollingFriction >= 0.0))
            return invalidArgument(p + ".material.soilRollingFriction must be >= 0");
        if (!(r.rule.maxTurn > 0.0 && r.rule.maxTurn <= M_PI / 2)) {
            return invalidArgument(p + ".rule.maxTurn = " + fmt(r.rule.maxTurn) +
                                   " rad: must be in (0, pi/2]");
        }
        if (!(r.rule.growthPressure > 0.0))
            return invalidArgument(p + ".rule.growthPressure = " + fmt(r.rule.growthPressure) +
                                   " Pa: must be > 0");
        if (!(r.rule.gravitropism >= 0.0))
            return invalidArgument(p + ".rule.gravitropism must be >= 0 rad/m");
        if (r.rule.candidates < 1 || r.rule.candidates > 32) {
            return invalidArgument(p + ".rule.candidates = " + std::to_string(r.rule.candidates) +
                                   ": must be in [1, 32]");
        }
        if (!(r.rule.growingZoneStiffness > 0.0 && std::isfinite(r.rule.growingZoneStiffness))) {
            return invalidArgument(p + ".rule.growingZoneStiffness = " +
                                   fmt(r.rule.growingZoneStiffness) + ": must be finite and > 0");
        }
        if (r.rule.deflectLimit < 1) {
            return invalidArgument(p + ".rule.deflectLimit = " +
                                   std::to_string(r.rule.deflectLimit) + ": must be >= 1");
        }
        if (!(r.rule.densityExponent >= 0.0 && r.rule.densityExponent <= 20.0)) {
            return invalidArgument(p + ".rule.densityExponent = " + fmt(r.rule.densityExponent) +
                                   ": must be in [0, 20]");
        }
        {
            const double loose = r.rule.loosestSolidFraction, dense = r.rule.densestSolidFraction;
            if (!(loose >= 0.0 && loose < 1.0 && dense >= 0.0 && dense < 1.0) ||
                ((loose > 0.0) != (dense > 0.0)) || (loose > 0.0 && !(loose < dense))) {
                return invalidArgument(
                    p + ".rule.loosestSolidFraction = " + fmt(loose) + ", densestSolidFraction = " +
                    fmt(dense) + ": must both be 0 (the default) or 0 < loosest < densest < 1");
            }
        }
        if (!(r.elongationRate > 0.0 && r.elongationRate <= 10.0))
            return invalidArgument(p + ".elongationRate = " + fmt(r.elongationRate) +
                                   " m/s: must be in (0, 10]");
        const ExpansionSchedule& e = r.expansion;
        if (!(e.initialFraction > 0.0 && e.initialFraction <= 1.0))
            return invalidArgument(p + ".expansion.initialFraction = " + fmt(e.initialFraction) +
                                   ": must be in (0, 1]");
        if (!(e.increment > 0.0 && e.increment <= 1.0))
            return invalidArgument(p + ".expansion.increment = " + fmt(e.increment) +
                                   ": must be in (0, 1]");
        if (e.relaxSteps < 0) return invalidArgument(p + ".expansion.relaxSteps must be >= 0");
        if (!(e.maxStrainPerStep > 0.0 && e.maxStrainPerStep <= 0.1))
            return invalidArgument(p + ".expansion.maxStrainPerStep = " + fmt(e.maxStrainPerStep) +
                                   ": must be in (0, 0.1]");
        const Branching& b = r.branching;
        if (b.enabled) {
            if (!(b.insertionAngle > 0.0 && b.insertionAngle < M_PI)) {
                return invalidArgument(p + ".branching.insertionAngle = " + fmt(b.insertionAngle) +
                                       " rad: must be in (0, pi) (0-180 degrees)");
            }
            if (!(b.spacing > 0.0))
                return invalidArgument(p + ".branching.spacing = " + fmt(b.spacing) +
                                       " m: must be > 0");
            if (!(b.basalZone >= 0.0) || !(b.apicalZone >= 0.0))
                return invalidArgument(p + ".branching.basalZone/apicalZone must be >= 0 m");
            if (!(b.diameterRatio > 0.0 && b.diameterRatio <= 1.0))
                return invalidArgument(p + ".branching.diameterRatio = " + fmt(b.diameterRatio) +
                                       ": must be in (0, 1]");
            if (!(b.lateralLength > 0.0))
                return invalidArgument(p + ".branching.lateralLength must be > 0 m");
            if (b.maxOrder < 1) return invalidArgument(p + ".branching.maxOrder must be >= 1");
        }
    }
    return Status::ok();
}

template Status validateRootSeed<2>(std::size_t, const Vec2&, const Vec2&, const Vec2&);
template Status validateRootSeed<3>(std::size_t, const Vec3&, const Vec3&, const Vec3&);
template Status validateGrowthSpec<2>(const GrowthSpec<2>&, const Vec2&, const Vec2&);
template Status validateGrowthSpec<3>(const GrowthSpec<3>&, const Vec3&, const Vec3&);

}  // namespace rhizo
