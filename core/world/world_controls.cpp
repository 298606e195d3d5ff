/// World<D> mutators for scene control between steps: contact parameters of a material pair,
/// local damping, wall servos. Specimen preparation lowers the friction while it grows the radii
/// and restores it, switches local damping off at the end, and engages confining servos.

#include <cmath>
#include <utility>

#include "core/base/format.hpp"
#include "core/world/sleep.hpp"
#include "core/world/world.hpp"
#include "core/world/world_validation.hpp"

namespace rhizo {

namespace {

/// Applies `change` to a copy of `settings` and keeps it only if the copy validates as creation
/// would (validateSettings): a refused setting leaves the world as it was.
template <int D, class F>
Status updateSettings(WorldSettings<D>& settings, F&& change) {
    WorldSettings<D> next = settings;
    change(next);
    RHIZO_RETURN_IF_ERROR(validateSettings(next));
    settings = std::move(next);
    return Status::ok();
}

}  // namespace

template <int D>
Status World<D>::setContactParams(MaterialId a, MaterialId b, const ContactParams& params) {
    MaterialTable table = state_.materials;
    const std::size_t n = table.count();
    if (a >= n || b >= n) {
        return invalidArgument("material pair (" + std::to_string(a) + ", " + std::to_string(b) +
                               "): materials must be in [0, " + std::to_string(n) + ")");
    }
    table.contact[static_cast<std::size_t>(a) * n + b] = params;
    table.contact[static_cast<std::size_t>(b) * n + a] = params;
    RHIZO_RETURN_IF_ERROR(validateMaterials<D>(table, state_.settings.contactModel));
    state_.materials = std::move(table);
    return checkTimeStep();  // stiffness or damping may have changed
}

template <int D>
Status World<D>::setLocalDamping(double alpha) {
    RHIZO_RETURN_IF_ERROR(
        updateSettings(state_.settings, [&](WorldSettings<D>& s) { s.localDamping = alpha; }));
    return Status::ok();
}

template <int D>
Status World<D>::setSleep(const SleepSettings& sleep) {
    RHIZO_RETURN_IF_ERROR(
        updateSettings(state_.settings, [&](WorldSettings<D>& s) { s.sleep = sleep; }));
    if (!sleep.enabled) wakeAllSleepers(state_);  // nothing would wake them any more
    return Status::ok();
}

template <int D>
Status World<D>::setWatchdog(const WatchdogSettings& watchdog) {
    RHIZO_RETURN_IF_ERROR(
        updateSettings(state_.settings, [&](WorldSettings<D>& s) { s.watchdog = watchdog; }));
    return Status::ok();
}

template <int D>
Status World<D>::setWallServo(std::size_t wall, const ServoSettings& servo) {
    if (wall >= state_.walls.size()) {
        return invalidArgument("wall = " + std::to_string(wall) + ": must be in [0, " +
                               std::to_string(state_.walls.size()) + ")");
    }
    WallSpec<D> spec = state_.walls.spec[wall];
    spec.servo = servo;
    RHIZO_RETURN_IF_ERROR(
        validateWall(spec, "walls[" + std::to_string(wall) + "]", state_.materials.count()));
    WallSpec<D>& target = state_.walls.spec[wall];
    if (target.servo.enabled && !servo.enabled) target.velocity.setZero();  // stops where it is
    target.servo = servo;
    return Status::ok();
}

template <int D>
Status World<D>::scaleMasses(double factor) {
    if (!std::isfinite(factor) || factor <= 0.0) {
        return invalidArgument("mass scale = " + fmt(factor) + ": must be finite and > 0");
    }
    // The kinetic energy grows with the masses at the same velocities: work done on the system.
    const double kinetic = energy().kinetic;
    for (double& density : state_.materials.density) density *= factor;
    auto& ps = state_.particles;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        ps.mass[k] *= factor;
        ps.inertia[k] *= factor;
        ps.refreshInverse(k);
    }
    state_.watchdog.externalWork += (factor - 1.0) * kinetic;
    return checkTimeStep();
}

template <int D>
Status World<D>::setSafetyFactor(double safetyFactor) {
    RHIZO_RETURN_IF_ERROR(updateSettings(
        state_.settings, [&](WorldSettings<D>& s) { s.safetyFactor = safetyFactor; }));
    return checkTimeStep();
}

template <int D>
Status World<D>::setSkin(double skin) {
    RHIZO_RETURN_IF_ERROR(
        updateSettings(state_.settings, [&](WorldSettings<D>& s) { s.skin = skin; }));
    state_.needRebuild = true;
    return Status::ok();
}

template Status World<2>::setContactParams(MaterialId, MaterialId, const ContactParams&);
template Status World<3>::setContactParams(MaterialId, MaterialId, const ContactParams&);
template Status World<2>::setLocalDamping(double);
template Status World<3>::setLocalDamping(double);
template Status World<2>::setWatchdog(const WatchdogSettings&);
template Status World<3>::setWatchdog(const WatchdogSettings&);
template Status World<2>::setWallServo(std::size_t, const ServoSettings&);
template Status World<3>::setWallServo(std::size_t, const ServoSettings&);
template Status World<2>::scaleMasses(double);
template Status World<3>::scaleMasses(double);
template Status World<2>::setSafetyFactor(double);
template Status World<3>::setSafetyFactor(double);
template Status World<2>::setSkin(double);
template Status World<3>::setSkin(double);
template Status World<2>::setSleep(const SleepSettings&);
template Status World<3>::setSleep(const SleepSettings&);

}  // namespace rhizo
