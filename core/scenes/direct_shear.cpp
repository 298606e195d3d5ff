// Validation and the shear phase of the direct shear test (direct_shear.hpp). The box is built
// in direct_shear_box.cpp.

#include "core/scenes/direct_shear.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/format.hpp"
#include "core/scenes/direct_shear_layout.hpp"

namespace rhizo {

namespace {

Status badField(const std::string& field, double value, const std::string& unit,
                const std::string& rule) {
    return invalidArgument("shear." + field + " = " + fmt(value) +
                           (unit.empty() ? "" : " " + unit) + ": " + rule);
}

template <int D>
Status validateNumbers(const DirectShearSpec<D>& s) {
    if (!std::isfinite(s.normalStress) || s.normalStress < 0.0) {
        return badField("normalStress", s.normalStress, "Pa", "must be finite and >= 0");
    }
    if (!std::isfinite(s.shearVelocity) || s.shearVelocity <= 0.0) {
        return badField("shearVelocity", s.shearVelocity, "m/s", "must be finite and > 0");
    }
    if (!std::isfinite(s.maxDisplacement) || s.maxDisplacement <= 0.0) {
        return badField("maxDisplacement", s.maxDisplacement, "m", "must be finite and > 0");
    }
    if (!std::isfinite(s.sampleInterval) || s.sampleInterval <= 0.0 ||
        s.sampleInterval > s.maxDisplacement) {
        return badField("sampleInterval", s.sampleInterval, "m", "must be in (0, maxDisplacement]");
    }
    if (!std::isfinite(s.frameRadius) || s.frameRadius < 0.0) {
        return badField("frameRadius", s.frameRadius, "m", "must be >= 0 (0 = automatic)");
    }
    if (!std::isfinite(s.platenFriction) || s.platenFriction < 0.0) {
        return badField("platenFriction", s.platenFriction, "", "must be >= 0");
    }
    if (!(s.servoRelaxation > 0.0 && s.servoRelaxation <= 1.0)) {
        return badField("servoRelaxation", s.servoRelaxation, "", "must be in (0, 1]");
    }
    if (!std::isfinite(s.servoMaxSpeed) || s.servoMaxSpeed < 0.0) {
        return badField("servoMaxSpeed", s.servoMaxSpeed, "m/s", "must be finite and >= 0");
    }
    if (s.consolidationSteps < 0) {
        return badField("consolidationSteps", static_cast<double>(s.consolidationSteps), "",
                        "must be >= 0");
    }
    if (!(s.consolidationDamping >= 0.0 && s.consolidationDamping < 1.0)) {
        return badField("consolidationDamping", s.consolidationDamping, "", "must be in [0, 1)");
    }
    if (s.maxSteps < 1)
        return badField("maxSteps", static_cast<double>(s.maxSteps), "", "must be >= 1");
    if (s.threads < 1) return badField("threads", s.threads, "", "must be >= 1");
    return Status::ok();
}

}  // namespace

template <int D>
Status validateDirectShearSpec(const World<D>& specimen, const DirectShearSpec<D>& spec) {
    RHIZO_RETURN_IF_ERROR(validateNumbers(spec));
    const ShearLayout<D> l = shearLayout(specimen.state(), spec);
    if (l.bottom < 0 || l.top < 0) {
        return invalidArgument(
            "shear.specimen: the specimen needs a bottom and a top wall (normals ±axis " +
            std::to_string(D - 1) + ") to split; it has " +
            std::to_string(specimen.state().walls.size()) + " walls");
    }
    const double lo = l.box.lo[D - 1] + 2.0 * l.frameRadius;
    const double hi = l.box.hi[D - 1] - 2.0 * l.frameRadius;
    if (!std::isfinite(spec.splitHeight) || spec.splitHeight <= lo || spec.splitHeight >= hi) {
        return badField("splitHeight", spec.splitHeight, "m",
                        "must lie inside the box, in (" + fmt(lo) + ", " + fmt(hi) + ")");
    }
    const double width = l.box.hi[0] - l.box.lo[0];
    if (spec.maxDisplacement >= 0.5 * width) {
        return badField("maxDisplacement", spec.maxDisplacement, "m",
                        "must be below half the box width " + fmt(width) + " m");
    }
    return Status::ok();
}

namespace {

/// Intact bonds crossing the shear plane and their Σ σ̄_c·Ā [N] (2D: N/m).
template <int D>
void crossingBonds(const WorldState<D>& w, double split, std::int32_t& count, double& capacity) {
    const auto& ps = w.particles;
    const auto& bs = w.bonds;
    count = 0;
    capacity = 0.0;
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (bs.broken[b]) continue;
        const std::int32_t ia = ps.indexOf(bs.a[b]), ib = ps.indexOf(bs.b[b]);
        const double ya = ps.position[ia][D - 1] - split, yb = ps.position[ib][D - 1] - split;
        if (!((ya < 0.0) != (yb < 0.0))) continue;
        const BondParams& p = w.materials.bond[bs.param[b]];
        capacity += p.tensileStrength * bondSection<D>(p, ps.radius[ia], ps.radius[ib]).area;
        ++count;
    }
}

double meanOfLastTenth(const std::vector<ShearSample>& series) {
    if (series.empty()) return 0.0;
    const double from = 0.9 * series.back().displacement;
    double sum = 0.0;
    int n = 0;
    for (const ShearSample& s : series) {
        if (s.displacement < from) continue;
        sum += s.shearStress;
        ++n;
    }
    return sum / n;
}

}  // namespace

template <int D>
Result<DirectShearResult> runDirectShear(ShearBox<D>& box, const DirectShearSpec<D>& spec,
                                         const ShearProgress& progress) {
    RHIZO_RETURN_IF_ERROR(validateNumbers(spec));
    World<D>& world = box.world;
    if (box.upperFrame.ids.empty() || box.platen >= world.state().walls.size()) {
        return invalidArgument("shear.box: no upper frame or platen; build it with buildShearBox");
    }
    DirectShearResult r;
    double capacity = 0.0;
    crossingBonds(world.state(), box.splitHeight, r.crossingBonds, capacity);
    r.area = box.area;
    r.wuWaldron = 1.2 * capacity / box.area;
    for (ParticleId id : box.upperFrame.ids) {
        RHIZO_RETURN_IF_ERROR(world.setMotion(id, Motion::kPrescribed,
                                              spec.shearVelocity * Vec<D>::Unit(0), zeroSpin<D>()));
    }
    const WorldState<D>& w = world.state();
    const ParticleId probe = box.upperFrame.ids.front();
    const double x0 = w.particles.position[w.particles.indexOf(probe)][0];
    const double y0 = w.walls.spec[box.platen].point[D - 1];
    double u = 0.0, sampleStart = 0.0, tauSum = 0.0, sigmaSum = 0.0;
    std::int64_t count = 0;
    PlatenIntegral integral(box, spec);
    while (u < spec.maxDisplacement) {
        if (r.steps >= spec.maxSteps) {
            r.stepBudgetSpent = true;
            break;
        }
        RHIZO_RETURN_IF_ERROR(world.run(1));
        ++r.steps;
        tauSum += -forceOnSet(w, box.upperFrame).x() / box.area;
        const double sigma = platenStress(box);
        sigmaSum += sigma;
        ++count;
        RHIZO_RETURN_IF_ERROR(integral.update(world, sigma));
        u = w.particles.position[w.particles.indexOf(probe)][0] - x0;
        if (u - sampleStart >= spec.sampleInterval || u >= spec.maxDisplacement) {
            const double n = static_cast<double>(count);
            r.series.push_back(
                {u, tauSum / n, sigmaSum / n, w.walls.spec[box.platen].point[D - 1] - y0});
            tauSum = sigmaSum = 0.0;
            count = 0;
            sampleStart = u;
            if (progress) progress(r.series.back(), std::min(1.0, u / spec.maxDisplacement));
        }
    }
    double sigmaAtPeak = 0.0;
    for (const ShearSample& s : r.series) {
        if (s.shearStress > r.peakShear) {
            r.peakShear = s.shearStress;
            r.displacementAtPeak = s.displacement;
            sigmaAtPeak = s.normalStress;
        }
        if (spec.normalStress > 0.0) {
            r.normalStressError =
                std::max(r.normalStressError,
                         std::fabs(s.normalStress - spec.normalStress) / spec.normalStress);
        }
    }
    r.residualShear = meanOfLastTenth(r.series);
    if (sigmaAtPeak > 0.0) {
        r.peakRatio = r.peakShear / sigmaAtPeak;
        r.frictionAngle = std::atan(r.peakRatio);
    }
    return r;
}

template Status validateDirectShearSpec<2>(const World<2>&, const DirectShearSpec<2>&);
template Status validateDirectShearSpec<3>(const World<3>&, const DirectShearSpec<3>&);
template Result<DirectShearResult> runDirectShear<2>(ShearBox<2>&, const DirectShearSpec<2>&,
                                                     const ShearProgress&);
template Result<DirectShearResult> runDirectShear<3>(ShearBox<3>&, const DirectShearSpec<3>&,
                                                     const ShearProgress&);

}  // namespace rhizo
