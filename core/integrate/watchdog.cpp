/// The stability watchdog (DESIGN §3). Every `checkEvery` steps:
///  1. non-finite position, velocity or spin → which particle, where;
///  2. an overlap beyond `maxOverlapRatio` of the smaller radius → which pair;
///  3. energy growth without work: H = E_kin + E_elastic + E_grav − W_ext must not rise above
///     its lowest value by more than `energyGrowthRatio` × the energy scale seen at earlier
///     checks (largest E_kin + E_elastic + |E_grav − E_grav,0| + |W_ext|). Dissipation only
///     lowers H; a stable explicit scheme keeps it within O(Δt²); an unstable one multiplies it.
/// Each failure is a kUnstable status naming the likely cause: the time step against the
/// critical estimate, or sudden radius growth / prescribed motion when the step is below it.

#include <cmath>

#include "core/base/format.hpp"
#include "core/integrate/time_step.hpp"
#include "core/world/world.hpp"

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
bool finiteSpin(const Spin<D>& s) {
    if constexpr (D == 2) {
        return std::isfinite(s);
    } else {
        return s.allFinite();
    }
}

}  // namespace

template <int D>
Status World<D>::watchdogCheck() {
    const WatchdogSettings& cfg = state_.settings.watchdog;
    if (!cfg.enabled || state_.step % cfg.checkEvery != 0) return Status::ok();
    const auto& ps = state_.particles;
    const std::string when =
        " at step " + std::to_string(state_.step) + " (t = " + fmt(state_.time) + " s)";
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!ps.position[p].allFinite() || !ps.velocity[p].allFinite() ||
            !finiteSpin<D>(ps.spin[p])) {
            return unstable("non-finite state of " + where(state_, static_cast<std::int32_t>(p)) +
                            when + "; " + likelyCause(state_));
        }
    }
    const auto& pl = state_.pairs;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        if (pl.bond[c] >= 0) continue;
        const std::int32_t i = pl.i[c], j = pl.j[c];
        if (state_.materials.pair(ps.material[i], ps.material[j]).inert) continue;
        const double overlap = ps.radius[i] + ps.radius[j] -
                               (ps.position[j] - ps.position[i]).norm() -
                               pl.history[c].referenceOverlap;
        const double ratio = overlap / std::fmin(ps.radius[i], ps.radius[j]);
        if (ratio > cfg.maxOverlapRatio) {
            return unstable("overlap " + fmt(overlap) + " m = " + fmt(ratio) +
                            " x the smaller radius between " + where(state_, i) + " and " +
                            where(state_, j) + when + " exceeds the limit " +
                            fmt(cfg.maxOverlapRatio) + "; " + likelyCause(state_));
        }
    }
    const EnergyReport e = energy();
    auto& wd = state_.watchdog;
    const double h =
        e.kinetic + e.contactElastic + e.bondElastic + e.gravitational - wd.externalWork;
    const bool first = !wd.primed;
    if (first) {
        wd.primed = true;
        wd.minHamiltonian = h;
        wd.referenceGravity = e.gravitational;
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
                        " x the energy scale " + fmt(scale) + " J" + when + "; fastest " +
                        where(state_, fastest) + "; " + likelyCause(state_));
    }
    wd.minHamiltonian = std::fmin(wd.minHamiltonian, h);
    wd.energyScale =
        std::fmax(wd.energyScale, e.kinetic + e.contactElastic + e.bondElastic +
                                      std::fabs(e.gravitational - wd.referenceGravity) +
                                      std::fabs(wd.externalWork));
    return Status::ok();
}

template <int D>
double World<D>::bodyEnergy(std::int32_t k) const {
    const auto& ps = state_.particles;
    return 0.5 * ps.mass[k] * ps.velocity[k].squaredNorm() +
           0.5 * ps.inertia[k] * spinNorm2(ps.spin[k]) -
           ps.mass[k] * state_.settings.gravity.dot(ps.position[k]);
}

template double World<2>::bodyEnergy(std::int32_t) const;
template double World<3>::bodyEnergy(std::int32_t) const;
template Status World<2>::watchdogCheck();
template Status World<3>::watchdogCheck();

}  // namespace rhizo
