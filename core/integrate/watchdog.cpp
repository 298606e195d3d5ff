/// The stability watchdog: see watchdog.hpp.

#include "core/integrate/watchdog.hpp"

#include <cmath>

#include "core/base/format.hpp"
#include "core/integrate/time_step.hpp"

namespace rhizo {

namespace {

template <int D>
std::string where(const WorldState<D>& w, std::int32_t p) {
    const auto& ps = w.particles;
    std::string s = "particle id " + std::to_string(ps.id[p]) + " at (";
    for (int k = 0; k < D; ++k) s += (k ? ", " : "") + fmt(ps.position[p][k]);
    return s + ") m";
}

template <int D>
std::string likelyCause(const WorldState<D>& w) {
    const CriticalStep crit = estimateCriticalStep(w);
    const double ratio = w.timeStep / crit.timeStep;
    if (ratio > 1.0) {
        return "likely cause: time step " + fmt(w.timeStep) + " s is " + fmt(ratio) +
               " x the critical estimate " + fmt(crit.timeStep) + " s (" + crit.bindingSpring +
               " springs)";
    }
    return "time step " + fmt(w.timeStep) + " s is " + fmt(ratio) +
           " x the critical estimate; likely cause: sudden radius growth or overlap creation, "
           "or a prescribed/wall velocity too fast for the contact stiffness";
}

template <int D>
std::string whenOf(const WorldState<D>& w) {
    return " at step " + std::to_string(w.step) + " (t = " + fmt(w.time) + " s)";
}

template <int D>
bool finiteSpin(const Spin<D>& s) {
    if constexpr (D == 2) {
        return std::isfinite(s);
    } else {
        return s.allFinite();
    }
}

}  // namespace

template <int D>
bool watchdogDue(const WorldState<D>& w) noexcept {
    const WatchdogSettings& cfg = w.settings.watchdog;
    return cfg.enabled && w.step % cfg.checkEvery == 0;
}

template <int D>
Status watchdogStateCheck(const WorldState<D>& w) {
    const WatchdogSettings& cfg = w.settings.watchdog;
    const auto& ps = w.particles;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!ps.position[p].allFinite() || !ps.velocity[p].allFinite() ||
            !finiteSpin<D>(ps.spin[p])) {
            return unstable("non-finite state of " + where(w, static_cast<std::int32_t>(p)) +
                            whenOf(w) + "; " + likelyCause(w));
        }
    }
    const auto& pl = w.pairs;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        if (pl.bond[c] >= 0) continue;
        const std::int32_t i = pl.i[c], j = pl.j[c];
        if (w.materials.pair(ps.material[i], ps.material[j]).inert) continue;
        const double overlap = ps.radius[i] + ps.radius[j] -
                               (ps.position[j] - ps.position[i]).norm() -
                               pl.history[c].referenceOverlap;
        const double ratio = overlap / std::fmin(ps.radius[i], ps.radius[j]);
        if (ratio > cfg.maxOverlapRatio) {
            return unstable("overlap " + fmt(overlap) + " m = " + fmt(ratio) +
                            " x the smaller radius between " + where(w, i) + " and " + where(w, j) +
                            whenOf(w) + " exceeds the limit " + fmt(cfg.maxOverlapRatio) + "; " +
                            likelyCause(w));
        }
    }
    return Status::ok();
}

template <int D>
Status watchdogEnergyCheck(WorldState<D>& w, double mechanical, double gravitational) {
    const WatchdogSettings& cfg = w.settings.watchdog;
    const auto& ps = w.particles;
    auto& wd = w.watchdog;
    const double h = mechanical + gravitational - wd.externalWork;
    const bool first = !wd.primed;
    if (first) {
        wd.primed = true;
        wd.minHamiltonian = h;
        wd.referenceGravity = gravitational;
    }
    // Work done since the last check counts in the scale at once: energy a prescribed body or a
    // wall has just put in is not "growth without work" (the balance lags it by ½·F·Δx).
    const double scale = std::fmax(wd.energyScale, std::fabs(wd.externalWork));
    if (!first && h - wd.minHamiltonian > cfg.energyGrowthRatio * scale && scale > 0.0) {
        std::int32_t fastest = 0;
        for (std::size_t p = 1; p < ps.size(); ++p) {
            if (ps.velocity[p].squaredNorm() > ps.velocity[fastest].squaredNorm())
                fastest = static_cast<std::int32_t>(p);
        }
        return unstable("energy grew without work: " + fmt(h - wd.minHamiltonian) +
                        " J above its minimum, " + fmt((h - wd.minHamiltonian) / scale) +
                        " x the energy scale " + fmt(scale) + " J" + whenOf(w) + "; fastest " +
                        where(w, fastest) + "; " + likelyCause(w));
    }
    wd.minHamiltonian = std::fmin(wd.minHamiltonian, h);
    wd.energyScale =
        std::fmax(wd.energyScale, mechanical + std::fabs(gravitational - wd.referenceGravity) +
                                      std::fabs(wd.externalWork));
    return Status::ok();
}

template <int D>
double bodyEnergy(const WorldState<D>& w, std::int32_t k) noexcept {
    const auto& ps = w.particles;
    return 0.5 * ps.mass[k] * ps.velocity[k].squaredNorm() +
           0.5 * ps.inertia[k] * spinNorm2(ps.spin[k]) -
           ps.mass[k] * w.settings.gravity.dot(ps.position[k]);
}

template bool watchdogDue<2>(const WorldState<2>&) noexcept;
template bool watchdogDue<3>(const WorldState<3>&) noexcept;
template Status watchdogStateCheck<2>(const WorldState<2>&);
template Status watchdogStateCheck<3>(const WorldState<3>&);
template Status watchdogEnergyCheck<2>(WorldState<2>&, double, double);
template Status watchdogEnergyCheck<3>(WorldState<3>&, double, double);
template double bodyEnergy<2>(const WorldState<2>&, std::int32_t) noexcept;
template double bodyEnergy<3>(const WorldState<3>&, std::int32_t) noexcept;

}  // namespace rhizo
