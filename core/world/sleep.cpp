#include "core/world/sleep.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "core/integrate/watchdog.hpp"
#include "core/observe/soil_metrics.hpp"

namespace rhizo {

namespace {

/// One check's sums and decisions, by dense index.
template <int D>
struct Check {
    std::vector<double> contactSum;      ///< Σ|F_c| over pairs and wall pairs [N]
    std::vector<Vec<D>> loadOld;         ///< sleeper: load through contacts listed before [N]
    std::vector<Vec<D>> loadNew;         ///< sleeper: load through contacts new since [N]
    std::vector<std::uint8_t> shaken;    ///< sleeper touched by a body faster than v_wake
    std::vector<std::uint8_t> excluded;  ///< bonded, or touching a moving wall
    std::vector<std::uint8_t> nearRoot;  ///< inside the root's margin
    std::vector<std::uint8_t> falling;   ///< falls asleep now
    std::vector<std::uint8_t> waking;    ///< wakes now

    explicit Check(std::size_t n)
        : contactSum(n, 0.0),
          loadOld(n, Vec<D>::Zero()),
          loadNew(n, Vec<D>::Zero()),
          shaken(n, 0),
          excluded(n, 0),
          nearRoot(n, 0),
          falling(n, 0),
          waking(n, 0) {}
};

template <int D>
bool isSleeper(const WorldState<D>& w, std::size_t p) noexcept {
    const auto& ps = w.particles;
    return ps.motion[p] == Motion::kFrozen && w.sleep.asleep[ps.id[p]] != 0;
}

/// max(|v|, |ω|·R) of dense index p [m/s].
template <int D>
double speedOf(const ParticleStore<D>& ps, std::size_t p) noexcept {
    return std::fmax(ps.velocity[p].norm(), std::sqrt(spinNorm2(ps.spin[p])) * ps.radius[p]);
}

/// √(|g|·d) of dense index p [m/s], d = 2R.
template <int D>
double rearrangementSpeed(const WorldState<D>& w, std::size_t p) noexcept {
    return std::sqrt(w.settings.gravity.norm() * 2.0 * w.particles.radius[p]);
}

/// Σ|F_c| of p, or its weight m|g| [N] when it touches nothing: the force scale of its balance.
template <int D>
double forceScale(const WorldState<D>& w, const Check<D>& c, std::size_t p) noexcept {
    const double sum = c.contactSum[p];
    return sum > 0.0 ? sum : w.particles.mass[p] * w.settings.gravity.norm();
}

template <int D>
void growColumns(SleepState<D>& s, std::size_t ids) {
    s.calm.resize(ids, 0);
    s.asleep.resize(ids, 0);
    s.liveAtCheck.resize(ids, 0);
    s.load.resize(ids, Vec<D>::Zero());
    s.loadScale.resize(ids, 0.0);
}

/// Marks the grains inside the box around every non-soil or prescribed body (its surface), the
/// box widened by rootMargin on every side.
template <int D>
void markNearRoot(const WorldState<D>& w, Check<D>& c) {
    const auto& ps = w.particles;
    std::optional<AxisBox<D>> box;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.material[p] == w.settings.sleep.soil && ps.motion[p] != Motion::kPrescribed)
            continue;
        const Vec<D> r = Vec<D>::Constant(ps.radius[p] + w.settings.sleep.rootMargin);
        const AxisBox<D> own{ps.position[p] - r, ps.position[p] + r};
        box = box ? AxisBox<D>{box->lo.cwiseMin(own.lo), box->hi.cwiseMax(own.hi)} : own;
    }
    if (!box) return;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const auto& x = ps.position[p];
        c.nearRoot[p] =
            (x.array() >= box->lo.array()).all() && (x.array() <= box->hi.array()).all();
    }
}

/// A sleeper s and a live body q of one pair; `onS` the pair's force on s [N].
template <int D>
void sleeperContact(const WorldState<D>& w, Check<D>& c, std::size_t s, std::size_t q,
                    const Vec<D>& onS) {
    const auto& ps = w.particles;
    (w.sleep.liveAtCheck[ps.id[q]] != 0 ? c.loadOld[s] : c.loadNew[s]) += onS;
    const double touch = ps.radius[s] + ps.radius[q];
    const bool touching = (ps.position[q] - ps.position[s]).squaredNorm() < touch * touch;
    const double wake = w.settings.sleep.wakeSpeedRatio * rearrangementSpeed(w, s);
    if (touching && speedOf(ps, q) > wake) c.shaken[s] = 1;
}

/// The sums over the pair and wall-pair slots of the last step, in list order.
template <int D>
void sumContacts(const WorldState<D>& w, Check<D>& c) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    for (std::size_t k = 0; k < pl.size(); ++k) {
        const auto i = static_cast<std::size_t>(pl.i[k]);
        const auto j = static_cast<std::size_t>(pl.j[k]);
        const Vec<D>& f = pl.forceOnJ[k];
        const double magnitude = f.norm();
        c.contactSum[i] += magnitude;
        c.contactSum[j] += magnitude;
        const bool liveI = ps.motion[i] != Motion::kFrozen;
        const bool liveJ = ps.motion[j] != Motion::kFrozen;
        if (liveI && isSleeper(w, j)) sleeperContact(w, c, j, i, f);
        if (liveJ && isSleeper(w, i)) sleeperContact(w, c, i, j, Vec<D>(-f));
    }
    const auto& wp = w.wallPairs;
    for (std::size_t k = 0; k < wp.size(); ++k) {
        const auto p = static_cast<std::size_t>(wp.particle[k]);
        const Vec<D>& f = wp.forceOnWall[k];
        c.contactSum[p] += f.norm();
        if (isSleeper(w, p)) c.loadOld[p] -= f;  // a wall's force grows from 0 as it comes
        const auto& wall = w.walls.spec[static_cast<std::size_t>(wp.wall[k])];
        const bool moving = wall.servo.enabled || wall.velocity.squaredNorm() > 0.0;
        if (moving && f.squaredNorm() > 0.0) c.excluded[p] = 1;
    }
    for (std::size_t b = 0; b < w.bonds.size(); ++b) {
        if (w.bonds.broken[b]) continue;
        c.excluded[static_cast<std::size_t>(ps.indexOf(w.bonds.a[b]))] = 1;
        c.excluded[static_cast<std::size_t>(ps.indexOf(w.bonds.b[b]))] = 1;
    }
}

/// Which sleepers wake; the others take their new contacts into their reference load. A body
/// woken since the last check by someone else (World::setMotion) is no longer a sleeper.
template <int D>
void decideWakes(WorldState<D>& w, Check<D>& c) {
    const auto& ps = w.particles;
    auto& s = w.sleep;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const ParticleId id = ps.id[p];
        if (s.asleep[id] != 0 && ps.motion[p] != Motion::kFrozen) s.asleep[id] = 0;
        if (!isSleeper(w, p)) continue;
        const Vec<D> change = c.loadOld[p] + ps.externalForce[p] - s.load[id];
        const bool loaded = change.norm() > w.settings.sleep.wakeForceRatio * s.loadScale[id];
        if (c.nearRoot[p] || c.shaken[p] || loaded) {
            c.waking[p] = 1;
        } else {
            s.load[id] += c.loadNew[p];
        }
    }
}

/// Counts the calm checks of the grains that may sleep, and marks those that fall asleep.
template <int D>
void decideSleeps(WorldState<D>& w, Check<D>& c) {
    const auto& ps = w.particles;
    const SleepSettings& set = w.settings.sleep;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const ParticleId id = ps.id[p];
        const bool candidate = ps.motion[p] == Motion::kFree && ps.material[p] == set.soil &&
                               !c.excluded[p] && !c.nearRoot[p];
        if (!candidate) {
            w.sleep.calm[id] = 0;
            continue;
        }
        const double slow = set.sleepSpeedRatio * rearrangementSpeed(w, p);
        const Vec<D> net = ps.force[p] + ps.mass[p] * w.settings.gravity + ps.externalForce[p];
        const bool calm =
            speedOf(ps, p) < slow && net.norm() <= set.sleepForceRatio * forceScale(w, c, p);
        w.sleep.calm[id] = calm ? w.sleep.calm[id] + 1 : 0;
        c.falling[p] = w.sleep.calm[id] >= set.calmChecks;
    }
}

/// A body whose contacts with sleepers stay listed after this check: live, not falling asleep
/// (a sleeper woken now is still frozen: its contacts come back at the next build, as new ones).
template <int D>
bool staysLive(const WorldState<D>& w, const Check<D>& c, std::size_t p) noexcept {
    return w.particles.motion[p] != Motion::kFrozen && !c.falling[p];
}

/// A sleeper that stays asleep after this check.
template <int D>
bool staysAsleep(const WorldState<D>& w, const Check<D>& c, std::size_t p) noexcept {
    return isSleeper(w, p) && !c.waking[p];
}

/// The reference loads after the check: a grain falling asleep takes the load of its contacts
/// with bodies that stay live, its walls and its external force; a sleeper loses the contact
/// with a neighbour falling asleep (no longer listed) from its reference.
template <int D>
void referenceLoads(WorldState<D>& w, const Check<D>& c) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    auto& load = w.sleep.load;
    auto onBody = [&](std::size_t s, std::size_t q, const Vec<D>& onS) {
        if (c.falling[s] && staysLive(w, c, q)) load[ps.id[s]] += onS;
        if (staysAsleep(w, c, s) && c.falling[q]) load[ps.id[s]] -= onS;
    };
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!c.falling[p]) continue;
        load[ps.id[p]] = ps.externalForce[p];
        w.sleep.loadScale[ps.id[p]] = forceScale(w, c, p);
    }
    for (std::size_t k = 0; k < pl.size(); ++k) {
        const auto i = static_cast<std::size_t>(pl.i[k]);
        const auto j = static_cast<std::size_t>(pl.j[k]);
        onBody(j, i, pl.forceOnJ[k]);
        onBody(i, j, Vec<D>(-pl.forceOnJ[k]));
    }
    const auto& wp = w.wallPairs;
    for (std::size_t k = 0; k < wp.size(); ++k) {
        const auto p = static_cast<std::size_t>(wp.particle[k]);
        if (c.falling[p]) load[ps.id[p]] -= wp.forceOnWall[k];
    }
}

/// Freezes the falling grains and frees the waking ones, with World::setMotion's bookkeeping.
template <int D>
SleepReport applyTransitions(WorldState<D>& w, const Check<D>& c) {
    auto& ps = w.particles;
    auto& s = w.sleep;
    SleepReport report;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const ParticleId id = ps.id[p];
        s.liveAtCheck[id] = staysLive(w, c, p) ? 1 : 0;
        if (!c.falling[p] && !c.waking[p]) continue;
        const auto k = static_cast<std::int32_t>(p);
        const double before = bodyEnergy(w, k);
        ps.motion[p] = c.falling[p] ? Motion::kFrozen : Motion::kFree;
        ps.velocity[p] = Vec<D>::Zero();
        ps.spin[p] = zeroSpin<D>();
        ps.prescribedVelocity[p] = Vec<D>::Zero();
        ps.prescribedSpin[p] = zeroSpin<D>();
        ps.refreshInverse(p);
        w.watchdog.externalWork += bodyEnergy(w, k) - before;  // the kinetic energy taken away
        s.asleep[id] = c.falling[p] ? 1 : 0;
        s.calm[id] = 0;
        report.fellAsleep += c.falling[p];
        report.woke += c.waking[p];
    }
    if (report.fellAsleep + report.woke > 0) {
        w.needReorder = true;    // frozen bodies last, as setMotion regroups them
        w.frozen.valid = false;  // the frozen bodies' grid is built again
        w.needRebuild = true;
    }
    s.fellAsleep += static_cast<std::int64_t>(report.fellAsleep);
    s.wokeUp += static_cast<std::int64_t>(report.woke);
    return report;
}

/// The wake test of the steps between checks: a sleeper touched by a live body faster than
/// v_wake wakes now (an impact lasts a few contact times, far less than checkEvery steps). Only
/// the listed pairs are visited: a sleeper pairs with live bodies alone.
template <int D>
SleepReport wakeShaken(WorldState<D>& w) {
    auto& ps = w.particles;
    const auto& pl = w.pairs;
    std::vector<std::int32_t> waking;
    auto sleeping = [&](std::size_t p) {
        const auto id = static_cast<std::size_t>(ps.id[p]);
        return ps.motion[p] == Motion::kFrozen && id < w.sleep.asleep.size() &&
               w.sleep.asleep[id] != 0;
    };
    auto shakes = [&](std::size_t s, std::size_t q) {
        if (!sleeping(s) || ps.motion[q] == Motion::kFrozen) return false;
        const double touch = ps.radius[s] + ps.radius[q];
        const double wake = w.settings.sleep.wakeSpeedRatio * rearrangementSpeed(w, s);
        return (ps.position[q] - ps.position[s]).squaredNorm() < touch * touch &&
               speedOf(ps, q) > wake;
    };
    for (std::size_t k = 0; k < pl.size(); ++k) {
        const auto i = static_cast<std::size_t>(pl.i[k]);
        const auto j = static_cast<std::size_t>(pl.j[k]);
        if (shakes(i, j)) waking.push_back(static_cast<std::int32_t>(i));
        if (shakes(j, i)) waking.push_back(static_cast<std::int32_t>(j));
    }
    SleepReport report;
    for (std::int32_t k : waking) {
        const auto p = static_cast<std::size_t>(k);
        const ParticleId id = ps.id[p];
        if (w.sleep.asleep[id] == 0) continue;  // listed twice
        ps.motion[p] = Motion::kFree;           // at rest, as it slept: no energy changes
        ps.refreshInverse(p);
        w.sleep.asleep[id] = 0;
        w.sleep.calm[id] = 0;
        w.sleep.liveAtCheck[id] = 0;  // its contacts with sleepers return as new ones
        ++report.woke;
    }
    if (report.woke > 0) {
        w.needReorder = true;
        w.frozen.valid = false;
        w.needRebuild = true;
        w.sleep.wokeUp += static_cast<std::int64_t>(report.woke);
    }
    return report;
}

}  // namespace

template <int D>
SleepReport sleepPass(WorldState<D>& w) {
    const SleepSettings& set = w.settings.sleep;
    if (!set.enabled) return {};
    if (w.step % set.checkEvery != 0) {
        // Nobody frozen at the last build and nobody frozen or woken since: no sleeper to shake
        // (the test visits every listed pair, a cost of O(pairs) per step otherwise).
        const bool noneFrozen = w.frozen.valid && w.frozen.frozenCount() == 0;
        return noneFrozen ? SleepReport{} : wakeShaken(w);
    }
    growColumns(w.sleep, w.particles.indexOfId.size());
    Check<D> c(w.particles.size());
    markNearRoot(w, c);
    sumContacts(w, c);
    decideWakes(w, c);
    decideSleeps(w, c);
    referenceLoads(w, c);
    return applyTransitions(w, c);
}

template <int D>
std::size_t wakeAllSleepers(WorldState<D>& w) {
    auto& ps = w.particles;
    std::size_t woke = 0;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const auto id = static_cast<std::size_t>(ps.id[p]);
        if (ps.motion[p] != Motion::kFrozen || id >= w.sleep.asleep.size() ||
            w.sleep.asleep[id] == 0) {
            continue;
        }
        ps.motion[p] = Motion::kFree;
        ps.refreshInverse(p);
        w.sleep.asleep[id] = 0;
        w.sleep.calm[id] = 0;
        w.sleep.liveAtCheck[id] = 0;
        ++woke;
    }
    if (woke > 0) {
        w.needReorder = true;
        w.frozen.valid = false;
        w.needRebuild = true;
        w.sleep.wokeUp += static_cast<std::int64_t>(woke);
    }
    return woke;
}

template <int D>
std::size_t sleeperCount(const WorldState<D>& w) noexcept {
    std::size_t n = 0;
    for (std::size_t p = 0; p < w.particles.size(); ++p) {
        const auto id = static_cast<std::size_t>(w.particles.id[p]);
        n += w.particles.motion[p] == Motion::kFrozen && id < w.sleep.asleep.size() &&
             w.sleep.asleep[id] != 0;
    }
    return n;
}

template SleepReport sleepPass<2>(WorldState<2>&);
template SleepReport sleepPass<3>(WorldState<3>&);
template std::size_t sleeperCount<2>(const WorldState<2>&) noexcept;
template std::size_t sleeperCount<3>(const WorldState<3>&) noexcept;
template std::size_t wakeAllSleepers<2>(WorldState<2>&);
template std::size_t wakeAllSleepers<3>(WorldState<3>&);

}  // namespace rhizo
