/// The stability watchdog: see watchdog.hpp.

#include "core/integrate/watchdog.hpp"

#include <cmath>
#include <type_traits>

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

/// v(n−½) of one degree of freedom from v(n+½) = v(n−½) + c·(f − α·|f|·sign(v(n−½))), c = Δt/m
/// [s/kg]: the sign the damping term used is the one that makes the answer consistent.
double previousVelocity(double vPlus, double f, double c, double alpha) noexcept {
    if (alpha <= 0.0) return vPlus - c * f;
    const double ifPositive = vPlus - c * (f - alpha * std::fabs(f));
    if (ifPositive > 0.0) return ifPositive;
    const double ifNegative = vPlus - c * (f + alpha * std::fabs(f));
    return ifNegative < 0.0 ? ifNegative : 0.0;
}

/// m·v(n−½)·v(n+½) over the components of one body's velocity (or spin), `c` = Δt/m.
template <class V>
double kineticProduct(const V& vPlus, const V& f, double m, double c, double alpha) noexcept {
    if constexpr (std::is_same_v<V, double>) {
        return m * previousVelocity(vPlus, f, c, alpha) * vPlus;
    } else {
        double sum = 0.0;
        for (int k = 0; k < V::RowsAtCompileTime; ++k)
            sum += previousVelocity(vPlus[k], f[k], c, alpha) * vPlus[k];
        return m * sum;
    }
}

/// Check 4: the unexplained growth `growth` = H − H_min [J] is a period-2 oscillation.
template <int D>
Status periodTwoCheck(const WorldState<D>& w, double growth) {
    const auto& wd = w.watchdog;
    const double scale = std::fmax(wd.springScale, std::fabs(wd.externalWork));
    if (!(scale > 0.0) || growth <= w.settings.watchdog.energyGrowthRatio * scale)
        return Status::ok();
    const double reversal = reversalEnergy(w);
    if (reversal < kReversalShare * growth) return Status::ok();
    return unstable("period-2 oscillation: the energy rose " + fmt(growth) +
                    " J above its minimum without work, " + fmt(growth / scale) +
                    " x the largest kinetic + elastic energy " + fmt(scale) + " J, and " +
                    fmt(reversal) +
                    " J of it is in bodies whose velocity reversed over the last "
                    "step (the leapfrog's instability above its stable step)" +
                    whenOf(w) + "; " + likelyCause(w));
}

}  // namespace

template <int D>
double reversalEnergy(const WorldState<D>& w) noexcept {
    const auto& ps = w.particles;
    const double dt = w.timeStep, alpha = w.settings.localDamping;
    double sum = 0.0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.motion[p] != Motion::kFree) continue;
        const Vec<D> f = ps.force[p] + ps.mass[p] * w.settings.gravity + ps.externalForce[p];
        const double product =
            kineticProduct(ps.velocity[p], f, ps.mass[p], dt * ps.invMass[p], alpha) +
            kineticProduct(ps.spin[p], ps.torque[p], ps.inertia[p], dt * ps.invInertia[p], alpha);
        if (product < 0.0) sum -= 0.5 * product;
    }
    return sum;
}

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
    if (!first) RHIZO_RETURN_IF_ERROR(periodTwoCheck(w, h - wd.minHamiltonian));
    wd.minHamiltonian = std::fmin(wd.minHamiltonian, h);
    wd.springScale = std::fmax(wd.springScale, mechanical);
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
template double reversalEnergy<2>(const WorldState<2>&) noexcept;
template double reversalEnergy<3>(const WorldState<3>&) noexcept;
template double bodyEnergy<2>(const WorldState<2>&, std::int32_t) noexcept;
template double bodyEnergy<3>(const WorldState<3>&, std::int32_t) noexcept;

}  // namespace rhizo
