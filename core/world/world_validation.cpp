#include "core/world/world_validation.hpp"

#include <cmath>

#include "core/base/format.hpp"
#include "core/contact/contact_validation.hpp"

namespace rhizo {

namespace {

bool finite(double v) { return std::isfinite(v); }
template <int D>
bool finite(const Vec<D>& v) {
    return v.allFinite();
}
bool finite3(const Vec3& v) { return v.allFinite(); }

template <int D>
std::string fmtVec(const Vec<D>& v) {
    std::string s = "(";
    for (int k = 0; k < D; ++k) s += (k ? ", " : "") + fmt(v[k]);
    return s + ")";
}

Status bad(const std::string& path, double value, const char* unit, const char* rule) {
    return invalidArgument(path + " = " + fmt(value) + (unit[0] ? " " : "") + unit + ": " + rule);
}

Status positive(const std::string& path, double v, const char* unit) {
    if (!finite(v) || v <= 0.0) return bad(path, v, unit, "must be finite and > 0");
    return Status::ok();
}
Status nonNegative(const std::string& path, double v, const char* unit) {
    if (!finite(v) || v < 0.0) return bad(path, v, unit, "must be finite and >= 0");
    return Status::ok();
}

bool sameContact(const ContactParams& x, const ContactParams& y) {
    return x.effectiveModulus == y.effectiveModulus && x.stiffnessRatio == y.stiffnessRatio &&
           x.normalStiffness == y.normalStiffness && x.shearStiffness == y.shearStiffness &&
           x.friction == y.friction && x.rollingFriction == y.rollingFriction &&
           x.normalDampingRatio == y.normalDampingRatio &&
           x.shearDampingRatio == y.shearDampingRatio &&
           x.normalDampingCoeff == y.normalDampingCoeff &&
           x.shearDampingCoeff == y.shearDampingCoeff && x.noTension == y.noTension &&
           x.shearDashpotWhileSliding == y.shearDashpotWhileSliding && x.inert == y.inert;
}

Status validateBond(const BondParams& b, const std::string& path) {
    RHIZO_RETURN_IF_ERROR(positive(path + ".modulus", b.modulus, "Pa"));
    RHIZO_RETURN_IF_ERROR(positive(path + ".stiffnessRatio", b.stiffnessRatio, ""));
    RHIZO_RETURN_IF_ERROR(positive(path + ".tensileStrength", b.tensileStrength, "Pa"));
    RHIZO_RETURN_IF_ERROR(positive(path + ".cohesion", b.cohesion, "Pa"));
    if (!finite(b.frictionAngle) || b.frictionAngle < 0.0 || b.frictionAngle >= M_PI / 2) {
        return bad(path + ".frictionAngle", b.frictionAngle, "rad", "must be in [0, pi/2)");
    }
    RHIZO_RETURN_IF_ERROR(positive(path + ".radiusMultiplier", b.radiusMultiplier, ""));
    if (!finite(b.momentFactor) || b.momentFactor < 0.0 || b.momentFactor > 1.0) {
        return bad(path + ".momentFactor", b.momentFactor, "", "must be in [0, 1]");
    }
    return Status::ok();
}

}  // namespace

namespace {

Status validateSleep(const SleepSettings& s) {
    if (s.checkEvery < 1) {
        return bad("settings.sleep.checkEvery", static_cast<double>(s.checkEvery), "steps",
                   "must be >= 1");
    }
    if (s.calmChecks < 1) {
        return bad("settings.sleep.calmChecks", s.calmChecks, "", "must be >= 1");
    }
    RHIZO_RETURN_IF_ERROR(positive("settings.sleep.sleepSpeedRatio", s.sleepSpeedRatio, ""));
    RHIZO_RETURN_IF_ERROR(positive("settings.sleep.sleepForceRatio", s.sleepForceRatio, ""));
    if (!finite(s.wakeSpeedRatio) || s.wakeSpeedRatio < s.sleepSpeedRatio) {
        return bad("settings.sleep.wakeSpeedRatio", s.wakeSpeedRatio, "",
                   "must be finite and >= sleepSpeedRatio (hysteresis)");
    }
    if (!finite(s.wakeForceRatio) || s.wakeForceRatio < s.sleepForceRatio) {
        return bad("settings.sleep.wakeForceRatio", s.wakeForceRatio, "",
                   "must be finite and >= sleepForceRatio (hysteresis)");
    }
    return nonNegative("settings.sleep.rootMargin", s.rootMargin, "m");
}

}  // namespace

template <int D>
Status validateSettings(const WorldSettings<D>& s) {
    RHIZO_RETURN_IF_ERROR(positive("settings.timeStep", s.timeStep, "s"));
    if (!finite(s.safetyFactor) || s.safetyFactor <= 0.0 || s.safetyFactor > 1.0) {
        return bad("settings.safetyFactor", s.safetyFactor, "", "must be in (0, 1]");
    }
    if (!finite<D>(s.gravity)) {
        return invalidArgument("settings.gravity = " + fmtVec<D>(s.gravity) +
                               " m/s^2: must be finite");
    }
    RHIZO_RETURN_IF_ERROR(nonNegative("settings.skin", s.skin, "m"));
    if (!finite(s.localDamping) || s.localDamping < 0.0 || s.localDamping >= 1.0) {
        return bad("settings.localDamping", s.localDamping, "", "must be in [0, 1)");
    }
    RHIZO_RETURN_IF_ERROR(validateContactModel<D>(s.contactModel, "settings.contactModel"));
    if (s.reorderEvery < 0) return bad("settings.reorderEvery", s.reorderEvery, "", "must be >= 0");
    if (s.watchdog.checkEvery < 1) {
        return bad("settings.watchdog.checkEvery", static_cast<double>(s.watchdog.checkEvery),
                   "steps", "must be >= 1");
    }
    RHIZO_RETURN_IF_ERROR(
        positive("settings.watchdog.maxOverlapRatio", s.watchdog.maxOverlapRatio, ""));
    RHIZO_RETURN_IF_ERROR(
        positive("settings.watchdog.energyGrowthRatio", s.watchdog.energyGrowthRatio, ""));
    return validateSleep(s.sleep);
}

template <int D>
Status validateMaterials(const MaterialTable& m, ContactModel model) {
    const std::size_t n = m.count();
    if (n == 0 || n > 255) {
        return bad("materials.density.size", static_cast<double>(n), "", "must be in [1, 255]");
    }
    for (std::size_t a = 0; a < n; ++a) {
        RHIZO_RETURN_IF_ERROR(
            positive("materials.density[" + std::to_string(a) + "]", m.density[a], "kg/m^3"));
    }
    if (m.contact.size() != n * n) {
        return invalidArgument("materials.contact has " + std::to_string(m.contact.size()) +
                               " entries: must be materials^2 = " + std::to_string(n * n));
    }
    for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t b = 0; b < n; ++b) {
            const std::string path =
                "materials.contact[" + std::to_string(a) + "][" + std::to_string(b) + "]";
            RHIZO_RETURN_IF_ERROR(validateContactParams(m.contact[a * n + b], path));
            if (isContactModel(model)) {
                RHIZO_RETURN_IF_ERROR(validateLawParams<D>(m.contact[a * n + b], path, model));
            }
        }
    }
    // A pair's law must not depend on which body comes first: the order changes with every
    // spatial re-sort, so an asymmetric table would make results depend on the sort.
    for (std::size_t a = 0; a < n; ++a) {
        for (std::size_t b = a + 1; b < n; ++b) {
            if (!sameContact(m.contact[a * n + b], m.contact[b * n + a])) {
                return invalidArgument("materials.contact[" + std::to_string(a) + "][" +
                                       std::to_string(b) + "] differs from materials.contact[" +
                                       std::to_string(b) + "][" + std::to_string(a) +
                                       "]: the contact table must be symmetric");
            }
        }
    }
    if (m.bond.size() > 255)
        return bad("materials.bond.size", double(m.bond.size()), "", "must be <= 255");
    for (std::size_t b = 0; b < m.bond.size(); ++b) {
        RHIZO_RETURN_IF_ERROR(validateBond(m.bond[b], "materials.bond[" + std::to_string(b) + "]"));
    }
    return Status::ok();
}

template <int D>
Status validateParticle(const ParticleSpec<D>& p, const std::string& path, std::size_t materials) {
    RHIZO_RETURN_IF_ERROR(positive(path + ".radius", p.radius, "m"));
    if (!finite<D>(p.position)) {
        return invalidArgument(path + ".position = " + fmtVec<D>(p.position) +
                               " m: must be finite");
    }
    if (!finite<D>(p.velocity)) {
        return invalidArgument(path + ".velocity = " + fmtVec<D>(p.velocity) +
                               " m/s: must be finite");
    }
    if constexpr (D == 2) {
        if (!finite(p.spin)) return bad(path + ".spin", p.spin, "rad/s", "must be finite");
    } else {
        if (!finite3(p.spin)) {
            return invalidArgument(path + ".spin = " + fmtVec<3>(p.spin) +
                                   " rad/s: must be finite");
        }
    }
    if (p.material >= materials) {
        return bad(path + ".material", p.material, "",
                   ("must name a material in [0, " + std::to_string(materials) + ")").c_str());
    }
    if (p.motion != Motion::kFree && p.motion != Motion::kPrescribed &&
        p.motion != Motion::kFrozen) {
        return bad(path + ".motion", static_cast<double>(p.motion), "",
                   "must be kFree (0), kPrescribed (1) or kFrozen (2)");
    }
    if (p.motion == Motion::kFrozen &&
        (p.velocity.squaredNorm() != 0.0 || spinNorm2(p.spin) != 0.0)) {
        return invalidArgument(path + ".velocity and .spin: must be 0 for a frozen body");
    }
    RHIZO_RETURN_IF_ERROR(nonNegative(path + ".mass", p.mass, "kg"));
    RHIZO_RETURN_IF_ERROR(nonNegative(path + ".inertia", p.inertia, "kg*m^2"));
    return Status::ok();
}

template <int D>
Status validateWall(const WallSpec<D>& w, const std::string& path, std::size_t materials) {
    if (!finite<D>(w.point))
        return invalidArgument(path + ".point = " + fmtVec<D>(w.point) + " m: must be finite");
    if (!finite<D>(w.normal) || w.normal.norm() == 0.0) {
        return invalidArgument(path + ".normal = " + fmtVec<D>(w.normal) +
                               ": must be finite and non-zero");
    }
    if (!finite<D>(w.velocity)) {
        return invalidArgument(path + ".velocity = " + fmtVec<D>(w.velocity) +
                               " m/s: must be finite");
    }
    if (w.material >= materials) {
        return bad(path + ".material", w.material, "",
                   ("must name a material in [0, " + std::to_string(materials) + ")").c_str());
    }
    if (w.servo.enabled) {
        const ServoSettings& s = w.servo;
        RHIZO_RETURN_IF_ERROR(nonNegative(path + ".servo.targetForce", s.targetForce, "N"));
        RHIZO_RETURN_IF_ERROR(nonNegative(path + ".servo.targetStress", s.targetStress, "Pa"));
        if (s.targetStress > 0.0)
            RHIZO_RETURN_IF_ERROR(positive(path + ".servo.area", s.area, "m^2"));
        if (!finite(s.relaxation) || s.relaxation <= 0.0 || s.relaxation > 1.0) {
            return bad(path + ".servo.relaxation", s.relaxation, "", "must be in (0, 1]");
        }
        RHIZO_RETURN_IF_ERROR(positive(path + ".servo.maxSpeed", s.maxSpeed, "m/s"));
    }
    return Status::ok();
}

template <int D>
Status validateInside(const Vec<D>& x, const std::string& path, const WallStore<D>& walls) {
    for (std::size_t k = 0; k < walls.size(); ++k) {
        const auto& w = walls.spec[k];
        const double d = (x - w.point).dot(w.normal);
        if (!(d > 0.0)) {
            return invalidArgument(
                path + ".position = " + fmtVec<D>(x) + " m lies outside wall " + std::to_string(k) +
                " (distance " + fmt(d) +
                " m on its outer side): every particle must start inside the walls");
        }
    }
    return Status::ok();
}

template <int D>
Status validateDistinctCentres(const WorldState<D>& w) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const Vec<D>& xi = ps.position[pl.i[c]];
        if (xi == ps.position[pl.j[c]]) {
            return invalidArgument("particles[" + std::to_string(ps.id[pl.i[c]]) +
                                   "].position = particles[" + std::to_string(ps.id[pl.j[c]]) +
                                   "].position = " + fmtVec<D>(xi) +
                                   " m: two centres coincide, so their contact has no normal");
        }
    }
    return Status::ok();
}

template <int D>
Status checkFiniteBeforeRebuild(const WorldState<D>& w) {
    const auto& ps = w.particles;
    // With the frozen grid kept, the frozen bodies are as a previous check passed them (they do
    // not move, and a radius change clears the grid): the live ones and those added are enough.
    const auto& fg = w.frozen;
    const bool kept = fg.valid && fg.bodies <= ps.size();
    const std::size_t count = kept ? fg.live.size() + (ps.size() - fg.bodies) : ps.size();
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t p = !kept                ? k
                              : k < fg.live.size() ? static_cast<std::size_t>(fg.live[k])
                                                   : fg.bodies + (k - fg.live.size());
        if (!finite<D>(ps.position[p]) || !finite(ps.radius[p])) {
            return unstable("particle id " + std::to_string(ps.id[p]) + " has position " +
                            fmtVec<D>(ps.position[p]) + " m and radius " + fmt(ps.radius[p]) +
                            " m at step " + std::to_string(w.step) + " (t = " + fmt(w.time) +
                            " s): the state blew up before the neighbour-list build; lower the "
                            "time step, or let the watchdog (settings.watchdog) check more often");
        }
    }
    return Status::ok();
}

template Status validateSettings<2>(const WorldSettings<2>&);
template Status validateSettings<3>(const WorldSettings<3>&);
template Status validateMaterials<2>(const MaterialTable&, ContactModel);
template Status validateMaterials<3>(const MaterialTable&, ContactModel);
template Status validateParticle<2>(const ParticleSpec<2>&, const std::string&, std::size_t);
template Status validateParticle<3>(const ParticleSpec<3>&, const std::string&, std::size_t);
template Status validateWall<2>(const WallSpec<2>&, const std::string&, std::size_t);
template Status validateWall<3>(const WallSpec<3>&, const std::string&, std::size_t);
template Status validateInside<2>(const Vec2&, const std::string&, const WallStore<2>&);
template Status validateInside<3>(const Vec3&, const std::string&, const WallStore<3>&);
template Status validateDistinctCentres<2>(const WorldState<2>&);
template Status validateDistinctCentres<3>(const WorldState<3>&);
template Status checkFiniteBeforeRebuild<2>(const WorldState<2>&);
template Status checkFiniteBeforeRebuild<3>(const WorldState<3>&);

}  // namespace rhizo
