#include "core/world/world.hpp"

#include <cmath>

#include "core/base/format.hpp"
#include "core/bonds/bond_pass.hpp"
#include "core/contact/contact_pass.hpp"
#include "core/integrate/integrator.hpp"
#include "core/integrate/watchdog.hpp"
#include "core/neighbor/neighbor_list.hpp"
#include "core/observe/energy.hpp"
#include "core/walls/wall_motion.hpp"
#include "core/world/sleep.hpp"
#include "core/world/world_validation.hpp"

namespace rhizo {

namespace {

template <int D>
void deriveMass(WorldState<D>& w, std::size_t k) {
    auto& ps = w.particles;
    if (w.massFromDensity[k]) {
        ps.mass[k] = w.materials.density[ps.material[k]] * bodyVolume<D>(ps.radius[k]);
        ps.inertia[k] = kInertiaFactor<D> * ps.mass[k] * ps.radius[k] * ps.radius[k];
    }
    ps.refreshInverse(k);
}

template <int D>
void appendParticle(WorldState<D>& w, const ParticleSpec<D>& p) {
    auto& ps = w.particles;
    const auto id = static_cast<ParticleId>(ps.indexOfId.size());
    ps.position.push_back(p.position);
    ps.velocity.push_back(p.velocity);
    ps.spin.push_back(p.spin);
    ps.force.push_back(Vec<D>::Zero());
    ps.torque.push_back(zeroSpin<D>());
    ps.radius.push_back(p.radius);
    // Mass and inertia follow the radius unless either is given explicitly.
    const bool derived = p.mass == 0.0 && p.inertia == 0.0;
    const double mass =
        p.mass > 0.0 ? p.mass : w.materials.density[p.material] * bodyVolume<D>(p.radius);
    ps.mass.push_back(mass);
    ps.inertia.push_back(p.inertia > 0.0 ? p.inertia
                                         : kInertiaFactor<D> * mass * p.radius * p.radius);
    ps.invMass.push_back(0.0);
    ps.invInertia.push_back(0.0);
    ps.material.push_back(p.material);
    ps.motion.push_back(p.motion);
    ps.prescribedVelocity.push_back(p.velocity);
    ps.prescribedSpin.push_back(p.spin);
    ps.externalForce.push_back(Vec<D>::Zero());
    ps.id.push_back(id);
    ps.referencePosition.push_back(p.position);
    ps.referenceRadius.push_back(p.radius);
    ps.indexOfId.push_back(static_cast<std::int32_t>(ps.size() - 1));
    w.massFromDensity.push_back(derived ? 1 : 0);
    deriveMass(w, ps.size() - 1);
}

}  // namespace

template <int D>
World<D>::World(WorldState<D> state, int threads)
    : state_(std::move(state)), exec_(std::make_unique<Exec>(threads)) {}

template <int D>
Result<World<D>> World<D>::create(WorldSpec<D> spec, int threads) {
    RHIZO_RETURN_IF_ERROR(validateSettings(spec.settings));
    RHIZO_RETURN_IF_ERROR(validateMaterials<D>(spec.materials, spec.settings.contactModel));
    WorldState<D> w;
    w.settings = spec.settings;
    w.materials = spec.materials;
    w.timeStep = spec.settings.timeStep;
    w.rng.reseed(spec.settings.seed);
    for (std::size_t k = 0; k < spec.walls.size(); ++k) {
        WallSpec<D> wall = spec.walls[k];
        RHIZO_RETURN_IF_ERROR(
            validateWall(wall, "walls[" + std::to_string(k) + "]", w.materials.count()));
        wall.normal.normalize();
        w.walls.spec.push_back(wall);
        w.walls.force.push_back(Vec<D>::Zero());
        w.walls.contactStiffness.push_back(0.0);
        w.walls.displacementSinceBuild.push_back(Vec<D>::Zero());
    }
    for (std::size_t k = 0; k < spec.particles.size(); ++k) {
        const std::string path = "particles[" + std::to_string(k) + "]";
        RHIZO_RETURN_IF_ERROR(validateParticle(spec.particles[k], path, w.materials.count()));
        RHIZO_RETURN_IF_ERROR(validateInside<D>(spec.particles[k].position, path, w.walls));
        appendParticle(w, spec.particles[k]);
    }
    World world(std::move(w), threads);
    for (std::size_t k = 0; k < spec.bonds.size(); ++k) {
        auto added = world.addBond(spec.bonds[k]);
        if (!added) {
            return invalidArgument("bonds[" + std::to_string(k) + "]: " + added.status().message());
        }
    }
    rebuildNeighbors(world.state_, *world.exec_);
    RHIZO_RETURN_IF_ERROR(validateDistinctCentres(world.state_));
    RHIZO_RETURN_IF_ERROR(world.checkTimeStep());
    return world;
}

template <int D>
Status World<D>::checkTimeStep() {
    const CriticalStep crit = estimateCriticalStep(state_);
    state_.criticalStep = crit.timeStep;
    state_.criticalParticle = crit.particle;
    const double limit = state_.settings.safetyFactor * crit.timeStep;
    if (state_.settings.adaptiveTimeStep) {
        state_.timeStep = std::fmin(state_.settings.timeStep, limit);
        return Status::ok();
    }
    if (state_.timeStep > limit && !state_.settings.allowUnstableTimeStep) {
        const auto& ps = state_.particles;
        return unstable(
            "settings.timeStep " + fmt(state_.timeStep) + " s exceeds the stable limit " +
            fmt(limit) + " s (" + fmt(state_.settings.safetyFactor) + " x critical estimate " +
            fmt(crit.timeStep) + " s, bound by the " + crit.bindingSpring +
            " springs of particle id " + std::to_string(ps.id[crit.particle]) + ", radius " +
            fmt(ps.radius[crit.particle]) + " m, damping ratio up to " + fmt(crit.maxDampingRatio) +
            "); lower it or set allowUnstableTimeStep for a stability study");
    }
    return Status::ok();
}

template <int D>
Status World<D>::updateNeighbors() {
    if (!neighborsStale(state_)) return Status::ok();
    // A blown-up state must not reach the grid (non-finite extents never converge there).
    RHIZO_RETURN_IF_ERROR(checkFiniteBeforeRebuild(state_));
    rebuildNeighbors(state_, *exec_);
    return checkTimeStep();
}

template <int D>
Status World<D>::step() {
    RHIZO_RETURN_IF_ERROR(updateNeighbors());
    computeContactForces(state_, *exec_);
    computeWallForces(state_, *exec_);
    computeBondForces(state_, *exec_);
    gatherForces(state_, *exec_);
    const IntegrationReport moved = integrate(state_, *exec_);
    sumWallForces(state_);
    const double wallWork = moveWalls(state_);
    finishStep(state_, moved, wallWork);
    sleepPass(state_);
    return watchdogPass(state_, [this] { return energy(); });
}

template <int D>
Status World<D>::run(std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) RHIZO_RETURN_IF_ERROR(step());
    return Status::ok();
}

template <int D>
std::int32_t World<D>::indexOf(ParticleId id) const noexcept {
    const auto& ps = state_.particles;
    if (id < 0 || static_cast<std::size_t>(id) >= ps.indexOfId.size()) return -1;
    return ps.indexOfId[id];
}

template <int D>
Result<ParticleId> World<D>::addParticle(const ParticleSpec<D>& spec) {
    const std::string path = "particle";
    RHIZO_RETURN_IF_ERROR(validateParticle(spec, path, state_.materials.count()));
    RHIZO_RETURN_IF_ERROR(validateInside<D>(spec.position, path, state_.walls));
    appendParticle(state_, spec);
    // The body's kinetic and gravitational energy enter the balance as work done by the caller;
    // its overlaps with what is already there create no force (insertedSinceBuild).
    state_.watchdog.externalWork +=
        bodyEnergy(state_, static_cast<std::int32_t>(state_.particles.size() - 1));
    state_.insertedSinceBuild.push_back(state_.particles.id.back());
    state_.needRebuild = true;
    return state_.particles.id.back();
}

template <int D>
Status World<D>::setRadius(ParticleId id, double radius) {
    const std::int32_t k = indexOf(id);
    if (k < 0) return invalidArgument("particle id " + std::to_string(id) + " does not exist");
    if (!std::isfinite(radius) || radius <= 0.0) {
        return invalidArgument("radius = " + fmt(radius) + " m of particle id " +
                               std::to_string(id) + ": must be finite and > 0");
    }
    auto& ps = state_.particles;
    // The elastic energy the growth puts into the contacts is work done on the system.
    const double before = normalEnergyOfParticle(state_, k);
    ps.radius[k] = radius;
    deriveMass(state_, static_cast<std::size_t>(k));
    state_.watchdog.externalWork += normalEnergyOfParticle(state_, k) - before;
    // Growth beyond the reference radius counts towards the neighbour-list trigger.
    // A frozen body's radius is cached by the build (ActiveSet::outsideMinRadius).
    if (ps.motion[k] == Motion::kFrozen) {
        state_.needRebuild = true;
        state_.frozen.valid = false;  // the kept frozen grid holds the old radius
    }
    const double grown = (ps.position[k] - ps.referencePosition[k]).norm() +
                         std::fmax(0.0, radius - ps.referenceRadius[k]);
    state_.maxDisplacement = std::fmax(state_.maxDisplacement, grown);
    return Status::ok();
}

template <int D>
Status World<D>::setMass(ParticleId id, double mass, double inertia) {
    const std::int32_t k = indexOf(id);
    if (k < 0) return invalidArgument("particle id " + std::to_string(id) + " does not exist");
    if (!std::isfinite(mass) || mass <= 0.0 || !std::isfinite(inertia) || inertia <= 0.0) {
        return invalidArgument("mass = " + fmt(mass) + " kg, inertia = " + fmt(inertia) +
                               " kg*m^2 of particle id " + std::to_string(id) +
                               ": both must be finite and > 0");
    }
    auto& ps = state_.particles;
    const double before = bodyEnergy(state_, k);
    ps.mass[k] = mass;
    ps.inertia[k] = inertia;
    state_.massFromDensity[k] = 0;
    ps.refreshInverse(static_cast<std::size_t>(k));
    state_.watchdog.externalWork += bodyEnergy(state_, k) - before;  // the caller's doing
    return Status::ok();
}

template <int D>
Status World<D>::setMotion(ParticleId id, Motion motion, const Vec<D>& velocity,
                           const Spin<D>& spin) {
    const std::int32_t k = indexOf(id);
    if (k < 0) return invalidArgument("particle id " + std::to_string(id) + " does not exist");
    if (!velocity.allFinite()) return invalidArgument("prescribed velocity must be finite");
    if (motion == Motion::kFrozen && (velocity.squaredNorm() != 0.0 || spinNorm2(spin) != 0.0)) {
        return invalidArgument("a frozen body's velocity and spin must be 0");
    }
    auto& ps = state_.particles;
    // Freezing or waking regroups the bodies (frozen last) at the next build.
    if ((ps.motion[k] == Motion::kFrozen) != (motion == Motion::kFrozen)) {
        state_.needReorder = true;
        state_.frozen.valid = false;  // the frozen bodies' grid is built again
    }
    ps.motion[k] = motion;
    ps.prescribedVelocity[k] = velocity;
    ps.prescribedSpin[k] = spin;
    if (motion != Motion::kFree) {
        const double before = bodyEnergy(state_, k);
        ps.velocity[k] = velocity;
        ps.spin[k] = spin;
        state_.watchdog.externalWork += bodyEnergy(state_, k) - before;  // the caller's doing
    }
    ps.refreshInverse(static_cast<std::size_t>(k));
    state_.needRebuild = true;  // the time-step estimate depends on which bodies are free
    return Status::ok();
}

template <int D>
Status World<D>::setExternalForce(ParticleId id, const Vec<D>& force) {
    const std::int32_t k = indexOf(id);
    if (k < 0) return invalidArgument("particle id " + std::to_string(id) + " does not exist");
    if (!force.allFinite()) return invalidArgument("external force must be finite");
    state_.particles.externalForce[k] = force;
    return Status::ok();
}

template <int D>
Result<std::int32_t> World<D>::addBond(const BondSpec& bond) {
    const std::int32_t ia = indexOf(bond.a);
    const std::int32_t ib = indexOf(bond.b);
    if (ia < 0)
        return invalidArgument("bond.a = " + std::to_string(bond.a) + ": no such particle id");
    if (ib < 0)
        return invalidArgument("bond.b = " + std::to_string(bond.b) + ": no such particle id");
    if (bond.a == bond.b)
        return invalidArgument("bond.a = bond.b = " + std::to_string(bond.a) +
                               ": a bond needs two bodies");
    if (bond.param >= state_.materials.bond.size()) {
        return invalidArgument("bond.param = " + std::to_string(bond.param) +
                               ": must name a bond parameter set in [0, " +
                               std::to_string(state_.materials.bond.size()) + ")");
    }
    auto& bs = state_.bonds;
    const ParticleId a = std::min(bond.a, bond.b), b = std::max(bond.a, bond.b);
    for (std::size_t k = 0; k < bs.size(); ++k) {
        if (bs.a[k] == a && bs.b[k] == b && !bs.broken[k]) {
            return invalidArgument("bond between ids " + std::to_string(a) + " and " +
                                   std::to_string(b) + " already exists");
        }
    }
    bs.a.push_back(a);
    bs.b.push_back(b);
    bs.param.push_back(bond.param);
    bs.broken.push_back(0);
    bs.history.push_back(BondHistory<D>::zero());
    bs.pair.push_back(-1);
    bs.breakNow.push_back(BreakMode::kNone);
    bs.maxNormalStress.push_back(0.0);
    bs.maxShearStress.push_back(0.0);
    state_.needRebuild = true;
    return static_cast<std::int32_t>(bs.size() - 1);
}

template <int D>
Status World<D>::setTimeStep(double timeStep) {
    if (!std::isfinite(timeStep) || timeStep <= 0.0) {
        return invalidArgument("timeStep = " + fmt(timeStep) + " s: must be finite and > 0");
    }
    // A refused step leaves the world as it was.
    const double previous = state_.timeStep;
    const double previousSetting = state_.settings.timeStep;
    state_.timeStep = timeStep;
    state_.settings.timeStep = timeStep;
    Status checked = checkTimeStep();
    if (!checked) {
        state_.timeStep = previous;
        state_.settings.timeStep = previousSetting;
    }
    return checked;
}

template <int D>
Status World<D>::setGravity(const Vec<D>& gravity) {
    if (!gravity.allFinite()) return invalidArgument("gravity must be finite");
    state_.settings.gravity = gravity;
    return Status::ok();
}

template <int D>
CriticalStep World<D>::criticalStep() const {
    return estimateCriticalStep(state_);
}

template <int D>
EnergyReport World<D>::energy() const {
    return energyOf(state_, *exec_);
}

template class World<2>;
template class World<3>;

}  // namespace rhizo
