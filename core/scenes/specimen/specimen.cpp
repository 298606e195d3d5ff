/// Specimen preparation.
///
/// Radius expansion (the default). The target porosity n fixes the solid volume (1 − n)·V of
/// the box, so the final radii R_i are drawn from the size distribution until their volume
/// reaches it, then scaled by one common factor to hit it exactly: at full size the box porosity
/// *is* the target (less a few 1e-5 for the caps the wall overlaps push outside the box, which
/// the porosity measurement subtracts). The bodies are first placed at random without overlap at
/// a reduced scale s₀ (solid fraction 0.40 in 2D, 0.25 in 3D — random sequential addition jams
/// near 0.55 and 0.38), then all radii grow together, R_i·s, s → 1.
///
/// Growth is stress controlled, like a servo on the radius multiplier: every 50 steps the mean
/// stress p of the box (σ_ij = (1/V) Σ f_i l_j, compression positive) is measured and s grows by
/// ε = ½·(σ₀ − p)/M, with M = dp/dε the packing's modulus estimated from the coordination
/// number Z (2D: Z·φ·E*/π, 3D: Z·φ·E*/4, from summing k·L²·ε over the contacts), and ε capped at
/// a radial strain of 2e-5 per step (the growth then moves the surfaces at ~1 % of any contact
/// wave speed, so new overlaps stay far below the equilibrium overlaps). While the packing is
/// loose (p ≪ σ₀) it grows at the cap; once it jams, p → σ₀ (the preparation stress) and growth
/// stops at the densest state this friction allows. Homogeneous growth raises every overlap at
/// once, so p responds without waiting for stress waves and the servo does not overshoot.
///
/// Jamming before the target is the usual case for dense targets (2D polydisperse frictional
/// packings jam at porosity 0.18–0.24, frictionless at ≈ 0.16). The standard remedy is to lower
/// the friction during preparation (Chareyre's and PFC's practice): when the packing sits at σ₀
/// and s grows by less than 2 % of the remaining way over a window of ~2,000 steps, μ and μ_r are
/// multiplied by the next factor of {1, 0.5, 0.25, 0.1, 0.03, 0}; sliding lets the grains
/// rearrange into a denser state. If even the frictionless packing jams short of the target, the
/// target cannot be reached: kFailedPrecondition with the densest porosity reached and advice.
/// Once s = 1 the soil's friction is restored (World::setContactParams keeps the contact
/// history, and a raised friction only widens the Coulomb cone), gravity is switched on, the
/// optional confining servos are engaged, and the specimen is cycled with local damping 0.7
/// until the mean unbalanced-force ratio is below the tolerance. Local damping is then set to 0.
///
/// A target looser than the packing jams at full friction leaves the grains unjammed at s = 1;
/// under gravity they settle and the bed no longer fills the box. That is reported as well
/// (kFailedPrecondition, with the bed's porosity), since the box porosity would be a fiction.
///
/// Layered deposition: the same number of bodies is generated in horizontal layers (random,
/// non-overlapping, solid fraction 0.35, ≈ 6 maximum diameters thick) just above the bed, each
/// dropped under gravity and settled with local damping before the next; the high wall then
/// comes down as a servo at σ₀ and the porosity is what the friction gave. It is checked against
/// the target (±0.01).
///
/// Time step: Δt = timeStepFraction × the world's stable limit (safety factor × the Gershgorin
/// critical estimate of the current contacts), re-evaluated every control interval because
/// mass and stiffness grow with the radii, and capped by 0.25·√(m_min/k_max) for the contacts
/// that have not formed yet. Determinism: all decisions use deterministic reductions of the
/// state; the wall time is measured but never feeds back.

#include "core/scenes/specimen/specimen.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/base/format.hpp"
#include "core/contact/contact_validation.hpp"
#include "core/scenes/specimen/preparation.hpp"

namespace rhizo {

ContactParams defaultSoilContact() {
    ContactParams c;
    c.effectiveModulus = 100e6;
    c.stiffnessRatio = 2.0;
    c.friction = 0.5;
    c.rollingFriction = 0.2;
    c.normalDampingRatio = 0.15;
    c.shearDampingRatio = 0.15;
    return c;
}

namespace {

Status badField(const std::string& field, double value, const std::string& unit,
                const std::string& rule) {
    return invalidArgument("spec." + field + " = " + fmt(value) + (unit.empty() ? "" : " " + unit) +
                           ": " + rule);
}

}  // namespace

template <int D>
Status validateSpecimenSpec(const SpecimenSpec<D>& spec) {
    const SizeDistribution& sz = spec.sizes;
    double dmin = sz.minDiameter, dmax = sz.maxDiameter;
    if (sz.fractions.empty()) {
        if (!std::isfinite(dmin) || dmin <= 0.0) {
            return badField("sizes.minDiameter", dmin, "m", "must be finite and > 0");
        }
        if (!std::isfinite(dmax) || dmax < dmin) {
            return badField("sizes.maxDiameter", dmax, "m",
                            "must be finite and ≥ sizes.minDiameter = " + fmt(dmin) + " m");
        }
    } else {
        dmin = INFINITY;
        dmax = 0.0;
        for (std::size_t k = 0; k < sz.fractions.size(); ++k) {
            const SieveFraction& f = sz.fractions[k];
            const std::string path = "sizes.fractions[" + std::to_string(k) + "]";
            if (!std::isfinite(f.minDiameter) || f.minDiameter <= 0.0) {
                return badField(path + ".minDiameter", f.minDiameter, "m",
                                "must be finite and > 0");
            }
            if (!std::isfinite(f.maxDiameter) || f.maxDiameter < f.minDiameter) {
                return badField(
                    path + ".maxDiameter", f.maxDiameter, "m",
                    "must be finite and ≥ its minDiameter = " + fmt(f.minDiameter) + " m");
            }
            if (!std::isfinite(f.massFraction) || f.massFraction <= 0.0) {
                return badField(path + ".massFraction", f.massFraction, "", "must be > 0");
            }
            dmin = std::fmin(dmin, f.minDiameter);
            dmax = std::fmax(dmax, f.maxDiameter);
        }
    }
    for (int a = 0; a < D; ++a) {
        const std::string field = "box[" + std::to_string(a) + "]";
        if (!std::isfinite(spec.box[a]) || spec.box[a] < 5.0 * dmax) {
            return badField(field, spec.box[a], "m",
                            "must be ≥ 5 maximum particle diameters (" + fmt(5.0 * dmax) + " m)");
        }
    }
    if (!std::isfinite(spec.density) || spec.density <= 0.0) {
        return badField("density", spec.density, "kg/m³", "must be finite and > 0");
    }
    if (!std::isfinite(spec.porosity) || spec.porosity <= 0.0 || spec.porosity >= 1.0) {
        return badField("porosity", spec.porosity, "", "must be in (0, 1)");
    }
    RHIZO_RETURN_IF_ERROR(validateContactParams(spec.soil, "spec.soil"));
    RHIZO_RETURN_IF_ERROR(validateContactParams(spec.wall, "spec.wall"));
    RHIZO_RETURN_IF_ERROR(validateContactModel<D>(spec.contactModel, "spec.contactModel"));
    RHIZO_RETURN_IF_ERROR(validateLawParams<D>(spec.soil, "spec.soil", spec.contactModel));
    RHIZO_RETURN_IF_ERROR(validateLawParams<D>(spec.wall, "spec.wall", spec.contactModel));
    if (!std::isfinite(spec.equilibriumRatio) || spec.equilibriumRatio <= 0.0 ||
        spec.equilibriumRatio >= 1.0) {
        return badField("equilibriumRatio", spec.equilibriumRatio, "", "must be in (0, 1)");
    }
    if (!std::isfinite(spec.preparationStress) || spec.preparationStress <= 0.0) {
        return badField("preparationStress", spec.preparationStress, "Pa", "must be > 0");
    }
    if (!std::isfinite(spec.localDamping) || spec.localDamping < 0.0 || spec.localDamping >= 1.0) {
        return badField("localDamping", spec.localDamping, "", "must be in [0, 1)");
    }
    if (!std::isfinite(spec.gravityAcceleration) || spec.gravityAcceleration < 0.0) {
        return badField("gravityAcceleration", spec.gravityAcceleration, "m/s²", "must be ≥ 0");
    }
    if (!std::isfinite(spec.confiningStress) || spec.confiningStress < 0.0) {
        return badField("confiningStress", spec.confiningStress, "Pa", "must be ≥ 0");
    }
    if (spec.threads < 1) {
        return badField("threads", spec.threads, "", "must be ≥ 1");
    }
    if (spec.maxSteps < 1) {
        return badField("maxSteps", static_cast<double>(spec.maxSteps), "", "must be ≥ 1");
    }
    if (!std::isfinite(spec.timeStepFraction) || spec.timeStepFraction <= 0.0 ||
        spec.timeStepFraction > 1.0) {
        return badField("timeStepFraction", spec.timeStepFraction, "", "must be in (0, 1]");
    }
    const double meanVolume = bodyVolume<D>(0.25 * (dmin + dmax));
    const double count = (1.0 - spec.porosity) * spec.box.prod() / meanVolume;
    if (count > static_cast<double>(kMaxSpecimenParticles)) {
        return badField("box", spec.box.prod(), D == 2 ? "m²" : "m³",
                        "needs ≈ " + fmt(count) + " particles, above the limit " +
                            std::to_string(kMaxSpecimenParticles));
    }
    return Status::ok();
}

template <int D>
SpecimenSummary<D> summarizePreparation(const Preparation<D>& run,
                                        std::chrono::steady_clock::time_point start) {
    const WorldState<D>& s = run.world.state();
    const SoilMetrics m = measureSoil(s, wallBox(s));
    SpecimenSummary<D> out;
    out.porosity = m.porosity;
    out.coordination = m.coordination;
    out.meanStress = m.meanStress;
    out.unbalancedRatio = m.unbalancedRatio;
    out.maxOverlapRatio = m.maxOverlapRatio;
    out.preparationFriction = run.preparationFriction;
    out.particles = static_cast<std::int64_t>(s.particles.size());
    out.steps = s.step;
    out.box = wallBox(s);
    out.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

namespace {

/// Runs the machine to the end and hands over the settled world with its measurements; `start`
/// is when this process began (the wall time of a resumed preparation counts from its
/// resumption).
template <int D>
Result<SpecimenResult<D>> finish(Preparation<D>& run, std::chrono::steady_clock::time_point start) {
    while (run.prep.phase != PreparationState::kDone) {
        RHIZO_RETURN_IF_ERROR(preparationInterval(run));
    }
    const SpecimenSummary<D> summary = summarizePreparation(run, start);
    return SpecimenResult<D>(std::move(run.world), summary);
}

}  // namespace

template <int D>
Result<SpecimenResult<D>> prepareSpecimen(const SpecimenSpec<D>& spec,
                                          const SpecimenControl& control) {
    const auto start = std::chrono::steady_clock::now();
    RHIZO_RETURN_IF_ERROR(validateSpecimenSpec(spec));
    Result<Preparation<D>> made = startPreparation(spec, control);
    if (!made) return made.status();
    // The run's control points at `control`, which outlives it (the caller's).
    return finish(made.value(), start);
}

template <int D>
Result<SpecimenResult<D>> resumeSpecimen(const SpecimenSpec<D>& spec,
                                         std::span<const std::byte> world,
                                         std::span<const std::byte> state,
                                         const SpecimenControl& control) {
    const auto start = std::chrono::steady_clock::now();
    RHIZO_RETURN_IF_ERROR(validateSpecimenSpec(spec));
    Result<Preparation<D>> made = resumeRun(spec, world, state, control);
    if (!made) return made.status();
    return finish(made.value(), start);
}

SpecimenSpec<2> smallSpecimenSpec() {
    SpecimenSpec<2> spec;
    spec.box = Vec2(0.1, 0.08);
    return spec;
}

SpecimenSpec<2> referenceSpecimenSpec() {
    SpecimenSpec<2> spec;
    spec.box = Vec2(0.6, 0.4);
    return spec;
}

SpecimenSpec<3> smallSpecimenSpec3() {
    SpecimenSpec<3> spec;
    spec.box = Vec3::Constant(0.025);
    spec.porosity = 0.44;  // a cube of 12 grain diameters jams at ≈ 0.43 even frictionless
    return spec;
}

template SpecimenSummary<2> summarizePreparation<2>(const Preparation<2>&,
                                                    std::chrono::steady_clock::time_point);
template SpecimenSummary<3> summarizePreparation<3>(const Preparation<3>&,
                                                    std::chrono::steady_clock::time_point);
template Status validateSpecimenSpec<2>(const SpecimenSpec<2>&);
template Status validateSpecimenSpec<3>(const SpecimenSpec<3>&);
template Result<SpecimenResult<2>> prepareSpecimen<2>(const SpecimenSpec<2>&,
                                                      const SpecimenControl&);
template Result<SpecimenResult<3>> prepareSpecimen<3>(const SpecimenSpec<3>&,
                                                      const SpecimenControl&);
template Result<SpecimenResult<2>> resumeSpecimen<2>(const SpecimenSpec<2>&,
                                                     std::span<const std::byte>,
                                                     std::span<const std::byte>,
                                                     const SpecimenControl&);
template Result<SpecimenResult<3>> resumeSpecimen<3>(const SpecimenSpec<3>&,
                                                     std::span<const std::byte>,
                                                     std::span<const std::byte>,
                                                     const SpecimenControl&);

}  // namespace rhizo
