// The fidelity knobs of a quasi-static stage (stage_fidelity.hpp).

#include "core/scenes/fidelity/stage_fidelity.hpp"

#include <cmath>

#include "core/base/format.hpp"
#include "core/scenes/specimen/dormant_soil.hpp"

namespace rhizo {

namespace {

Status knobRange(const std::string& path, const char* name, double value, double lo, double hi,
                 bool openLow, const char* range) {
    const bool low = openLow ? value > lo : value >= lo;
    if (std::isfinite(value) && low && value <= hi) return Status::ok();
    return invalidArgument(path + "." + name + " = " + fmt(value) + ": must be in " + range);
}

/// Every contact pair's stiffnesses × s, its explicit dashpots × √s (the ratios kept).
template <int D>
Status scaleContactStiffness(World<D>& world, double s) {
    const std::size_t n = world.state().materials.count();
    for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t b = a; b < n; ++b) {
            ContactParams c = world.state().materials.pair(static_cast<MaterialId>(a),
                                                           static_cast<MaterialId>(b));
            if (c.inert) continue;
            c.effectiveModulus *= s;
            c.normalStiffness *= s;
            c.shearStiffness *= s;
            c.normalDampingCoeff *= std::sqrt(s);
            c.shearDampingCoeff *= std::sqrt(s);
            RHIZO_RETURN_IF_ERROR(
                world.setContactParams(static_cast<MaterialId>(a), static_cast<MaterialId>(b), c));
        }
    }
    return Status::ok();
}

/// Δt (and an adaptive Δt's cap) × `factor`, the safety factor × `safety`; a fixed Δt is kept
/// within the new stable limit.
template <int D>
Status scaleTimeStep(World<D>& world, double factor, double safety) {
    const auto& st = world.state();
    if (safety != 1.0)
        RHIZO_RETURN_IF_ERROR(world.setSafetyFactor(st.settings.safetyFactor * safety));
    if (factor == 1.0) return Status::ok();
    if (st.settings.adaptiveTimeStep)
        return world.setAdaptiveTimeStep(st.settings.timeStep * factor);
    const double limit = st.settings.safetyFactor * world.criticalStep().timeStep;
    return world.setTimeStep(std::fmin(st.timeStep * factor, limit));
}

/// The same scaling as applyStageFidelity (s_m, s_k, f), or its inverse.
template <int D>
Status scaleWorld(World<D>& world, const StageFidelity& k, bool inverse) {
    const double sm = inverse ? 1.0 / k.massScale : k.massScale;
    const double sk = inverse ? 1.0 / k.stiffnessScale : k.stiffnessScale;
    const double f = inverse ? 1.0 / k.timeStepFraction : k.timeStepFraction;
    // Undoing, Δt comes down first, so that a fixed Δt stays below the stable limit throughout.
    if (inverse) RHIZO_RETURN_IF_ERROR(scaleTimeStep(world, f * std::sqrt(sm / sk), f));
    if (sm != 1.0) {
        RHIZO_RETURN_IF_ERROR(world.scaleMasses(sm));
        RHIZO_RETURN_IF_ERROR(world.setGravity(world.state().settings.gravity / sm));
    }
    if (sk != 1.0) RHIZO_RETURN_IF_ERROR(scaleContactStiffness(world, sk));
    return inverse ? Status::ok() : scaleTimeStep(world, f * std::sqrt(sm / sk), f);
}

}  // namespace

bool isNeutral(const StageFidelity& k) noexcept {
    return k.timeStepFraction == 1.0 && k.massScale == 1.0 && k.stiffnessScale == 1.0 &&
           k.dormantMargin == 0.0 && k.skin == 0.0;
}

Status validateStageFidelity(const StageFidelity& k, const std::string& path) {
    RHIZO_RETURN_IF_ERROR(
        knobRange(path, "timeStepFraction", k.timeStepFraction, 0.0, 1.0, true, "(0, 1]"));
    RHIZO_RETURN_IF_ERROR(knobRange(path, "massScale", k.massScale, 1.0, 1e6, false, "[1, 1e6]"));
    RHIZO_RETURN_IF_ERROR(
        knobRange(path, "stiffnessScale", k.stiffnessScale, 1e-4, 1.0, false, "[1e-4, 1]"));
    RHIZO_RETURN_IF_ERROR(
        knobRange(path, "dormantMargin", k.dormantMargin, 0.0, 1e3, false, "[0, 1e3] m"));
    return knobRange(path, "skin", k.skin, 0.0, 1.0, false, "[0, 1] m");
}

template <int D>
Result<FidelityReport> applyStageFidelity(World<D>& world, const StageFidelity& knobs,
                                          const AxisBox<D>& region, MaterialId soil) {
    RHIZO_RETURN_IF_ERROR(validateStageFidelity(knobs, "fidelity"));
    FidelityReport r;
    r.timeStepBefore = world.state().timeStep;
    if (knobs.dormantMargin > 0.0) {
        const Vec<D> m = Vec<D>::Constant(knobs.dormantMargin);
        auto frozen = freezeOutside(world, AxisBox<D>{region.lo - m, region.hi + m}, soil);
        if (!frozen) return frozen.status();
        r.frozen = *frozen;
    }
    if (knobs.skin > 0.0) RHIZO_RETURN_IF_ERROR(world.setSkin(knobs.skin));
    RHIZO_RETURN_IF_ERROR(scaleWorld(world, knobs, false));
    r.timeStepAfter = world.state().timeStep;
    r.activeBodies = world.state().particles.size() - frozenCount(world.state());
    return r;
}

template <int D>
Status undoStageFidelity(World<D>& world, const StageFidelity& knobs, MaterialId soil) {
    RHIZO_RETURN_IF_ERROR(validateStageFidelity(knobs, "fidelity"));
    RHIZO_RETURN_IF_ERROR(scaleWorld(world, knobs, true));
    if (knobs.dormantMargin > 0.0 && frozenCount(world.state()) > 0) {
        const Vec<D> huge = Vec<D>::Constant(1e300);
        auto woken = wakeInside(world, AxisBox<D>{-huge, huge}, soil);
        if (!woken) return woken.status();
    }
    return Status::ok();
}

template <int D>
AxisBox<D> pullRegion(const World<D>& world, const std::vector<ParticleId>& nodes, double rise) {
    const auto& ps = world.state().particles;
    AxisBox<D> box{Vec<D>::Constant(INFINITY), Vec<D>::Constant(-INFINITY)};
    for (ParticleId id : nodes) {
        const std::int32_t k = world.indexOf(id);
        if (k < 0) continue;
        box.lo = box.lo.cwiseMin(ps.position[k]);
        box.hi = box.hi.cwiseMax(ps.position[k]);
    }
    box.hi[D - 1] += rise;
    return box;
}

template Result<FidelityReport> applyStageFidelity<2>(World<2>&, const StageFidelity&,
                                                      const AxisBox<2>&, MaterialId);
template Result<FidelityReport> applyStageFidelity<3>(World<3>&, const StageFidelity&,
                                                      const AxisBox<3>&, MaterialId);
template Status undoStageFidelity<2>(World<2>&, const StageFidelity&, MaterialId);
template Status undoStageFidelity<3>(World<3>&, const StageFidelity&, MaterialId);
template AxisBox<2> pullRegion<2>(const World<2>&, const std::vector<ParticleId>&, double);
template AxisBox<3> pullRegion<3>(const World<3>&, const std::vector<ParticleId>&, double);

}  // namespace rhizo
