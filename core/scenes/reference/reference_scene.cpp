// The reference pullout scene (reference_scene.hpp): the study's numbers and rhizo's choices
// for the rest, in one place.

#include "core/scenes/reference/reference_scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/base/format.hpp"
#include "core/scenes/stage_boundary.hpp"

namespace rhizo {

namespace {

constexpr double kStudyWidth = 0.6;        // [m]
constexpr double kStudyHeight = 0.4;       // [m]
constexpr double kRootDiameter = 0.01;     // [m]
constexpr double kTensileStrength = 10e6;  // [Pa]
constexpr double kMargin = 10.0;           // grain diameters around the root (validation)
constexpr double kBudgetLength = 0.04;     // root length the growth's default budget is for [m]
constexpr double kBudgetRate = 0.02;       // elongation rate the default budget is for [m/s]
constexpr double kLidSpeed = 0.1;          // the lid servo's speed cap [m/s]

Status badField(const std::string& field, double value, const std::string& unit,
                const std::string& rule) {
    return invalidArgument("reference." + field + " = " + fmt(value) +
                           (unit.empty() ? "" : " " + unit) + ": " + rule);
}

}  // namespace

ReferenceScene referenceScene(const ReferenceSceneOptions& o) {
    ReferenceScene s;
    s.specimen = referenceSpecimenSpec();  // 1.5–2.5 mm, 1800 kg/m³, porosity 0.20
    s.specimen.box = Vec2(o.width > 0.0 ? o.width : o.scale * kStudyWidth, o.scale * kStudyHeight);
    s.specimen.threads = o.threads;
    s.specimen.seed = o.seed;
    s.specimen.confiningStress = o.confiningStress;

    RootSpec<2> root;
    root.diameter = kRootDiameter;
    root.segmentLength = 0.6 * kRootDiameter;
    root.totalLength = o.rootLength;
    // Just below the lid, at mid-width, growing straight down.
    root.seed = Vec2(0.5 * s.specimen.box.x(), s.specimen.box.y() - 0.5 * root.diameter - 1e-4);
    root.direction = Vec2(0.0, -1.0);
    root.material.bond.tensileStrength = kTensileStrength;
    root.material.bond.cohesion = kTensileStrength;
    root.rule.growthPressure = o.growthPressure;
    root.elongationRate = o.elongationRate;
    s.growth.roots = {root};
    // The step budget grows with the growth's simulated time: the default's 2 M steps per 40 mm
    // at 0.02 m/s (the 40 mm root grows in well under it; a 0.2 m root at p_g 3 MPa spent the
    // flat 2 M steps unfinished).
    const double budgetScale = (o.rootLength / kBudgetLength) * (kBudgetRate / o.elongationRate);
    s.growth.maxSteps = std::max<std::int64_t>(
        s.growth.maxSteps, static_cast<std::int64_t>(std::ceil(s.growth.maxSteps * budgetScale)));

    s.pullout.directionMode = PullDirection::kVertical;
    s.pullout.velocity = o.pullVelocity;  // quasi-static (see the table in reference_scene.hpp)
    s.pullout.maxDisplacement = o.pullDistance;
    s.pullout.sampleInterval = 1e-4;

    // The lid's speed cap: fast enough to follow a node's radial expansion (r · maxStrainPerStep
    // / Δt ≈ 0.03 m/s) when a grain is caught between the first node and the lid; with 0.01 m/s
    // such a grain was crushed to half its radius in the 0.24 m box under a 5 kPa surcharge
    // (watchdog).
    s.lid = stressServo(o.surcharge, s.specimen.box.x(), kLidSpeed);
    s.pullLid = s.lid;
    s.pullLid.maxSpeed = pullLidSpeed(s.lid.maxSpeed, s.pullout.velocity);
    // A confined preparation keeps its side servo: a constant-stress side boundary makes the
    // stress around the root independent of the box width (a rigid wall adds the root's volume
    // to a width-dependent horizontal stress).
    s.side.enabled = o.confiningStress > 0.0;
    s.side.targetStress = o.confiningStress;
    s.side.area = s.specimen.box.y();
    s.side.maxSpeed = s.lid.maxSpeed;
    return s;
}

Status validateReferenceScene(const ReferenceSceneOptions& o) {
    if (!(o.scale > 0.0 && o.scale <= 1.0)) {
        return badField("scale", o.scale, "", "must be in (0, 1]");
    }
    if (!std::isfinite(o.width) || o.width < 0.0) {
        return badField("width", o.width, "m", "must be >= 0 (0 = scale x 0.6 m)");
    }
    if (!std::isfinite(o.rootLength) || o.rootLength <= 0.0) {
        return badField("rootLength", o.rootLength, "m", "must be > 0");
    }
    if (!std::isfinite(o.growthPressure) || o.growthPressure <= 0.0) {
        return badField("growthPressure", o.growthPressure, "Pa", "must be > 0");
    }
    if (!std::isfinite(o.elongationRate) || o.elongationRate <= 0.0) {
        return badField("elongationRate", o.elongationRate, "m/s", "must be > 0");
    }
    if (!std::isfinite(o.pullVelocity) || o.pullVelocity <= 0.0) {
        return badField("pullVelocity", o.pullVelocity, "m/s", "must be > 0");
    }
    if (!std::isfinite(o.pullDistance) || o.pullDistance <= 0.0) {
        return badField("pullDistance", o.pullDistance, "m", "must be > 0");
    }
    if (o.threads < 1) return badField("threads", o.threads, "", "must be >= 1");
    if (!std::isfinite(o.surcharge) || o.surcharge < 0.0) {
        return badField("surcharge", o.surcharge, "Pa", "must be >= 0 (0 = a free surface)");
    }
    if (!std::isfinite(o.confiningStress) || o.confiningStress < 0.0) {
        return badField("confiningStress", o.confiningStress, "Pa",
                        "must be >= 0 (0 = prepared in the rigid box)");
    }
    const ReferenceScene s = referenceScene(o);
    RHIZO_RETURN_IF_ERROR(validateSpecimenSpec(s.specimen));
    RHIZO_RETURN_IF_ERROR(validateGrowthSpec(s.growth, Vec2(0.0, 0.0), s.specimen.box));
    RHIZO_RETURN_IF_ERROR(validatePulloutNumbers(s.pullout));
    const double grain = s.specimen.sizes.maxDiameter;
    const double minWidth = kRootDiameter + 2.0 * kMargin * grain;
    if (s.specimen.box.x() < minWidth) {
        return badField(o.width > 0.0 ? "width" : "scale", o.width > 0.0 ? o.width : o.scale,
                        o.width > 0.0 ? "m" : "",
                        "the box is " + fmt(s.specimen.box.x()) + " m wide; it must be at least " +
                            fmt(minWidth) + " m (the root and " + fmt(kMargin) +
                            " grain diameters on each side)");
    }
    const double minHeight = o.rootLength + kRootDiameter + kMargin * grain;
    if (s.specimen.box.y() < minHeight) {
        return badField("scale", o.scale, "",
                        "the box is " + fmt(s.specimen.box.y()) + " m high; it must be at least " +
                            fmt(minHeight) + " m (the root and " + fmt(kMargin) +
                            " grain diameters below its tip)");
    }
    return Status::ok();
}

}  // namespace rhizo
