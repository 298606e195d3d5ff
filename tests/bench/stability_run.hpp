#pragma once
/// One point of the stability map (issue 17 §2): a small dense bed with a bonded chain in it
/// (tests/core/dense_box.hpp: 2D 20 × 15 = 300 disks, 3D 7 × 7 × 6 = 294 spheres, a chain of
/// 8 (2D) or 7 (3D) bonded grains along x in the middle row), one knob set away from its baseline,
/// settled, then run at Δt = fraction × Δt_bound for a bounded number of steps and measured for the
/// ground truth of stability_class.hpp.
///
/// Δt_bound is the engine's critical estimate (core/integrate/time_step.hpp) of the settled bed;
/// the world refuses more than safetyFactor (0.8) × it unless `allowUnstableTimeStep` (for
/// stability studies; no spec reaches it) is set, which every world here sets.
///
/// Settling: no initial speed, Cundall damping 0.3, 36 rounds of 100 steps each at 0.5 × the
/// estimate of the moment (contacts form as the bed falls together) but at most the dense box's
/// own step, then damping off. The
/// settled world is a checkpoint, so every Δt of one knob value starts from the same state,
/// watchdog sums included (as a job that loads its specimen's checkpoint does).
/// Thread-safety: one world per call; runs on one thread.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/observe/soil_metrics.hpp"
#include "tests/bench/stability_class.hpp"
#include "tests/core/dense_box.hpp"

namespace rhizo::bench {

/// The knobs swept against Δt, one at a time (the others at their baseline).
enum class Knob {
    kDamping,          ///< contact normal damping ratio β_n [-]; baseline 0.2
    kStiffnessRatio,   ///< k_s/k_n [-]; baseline 0.4
    kRollingFriction,  ///< μ_r [-]; baseline 0.1
    kBondStiffness,    ///< bond modulus Ē* over the contact-matched one [-]; baseline 1
};

inline const char* knobName(Knob k) noexcept {
    switch (k) {
        case Knob::kDamping:
            return "damping ratio";
        case Knob::kStiffnessRatio:
            return "k_t/k_n";
        case Knob::kRollingFriction:
            return "rolling friction";
        case Knob::kBondStiffness:
            return "bond stiffness x";
    }
    return "?";
}

/// The bed's options: small, no initial speed, the chain one row long at most.
template <int D>
testing::DenseBoxOptions<D> mapBox() {
    testing::DenseBoxOptions<D> o;
    if constexpr (D == 2) {
        o.perAxis = {20, 15};
    } else {
        o.perAxis = {7, 7, 6};
    }
    o.initialSpeed = 0.0;
    // The chain stays in its row: a longer one would bond the row's last grain to the next
    // row's first, across the box (a bond far longer than R_i + R_j; see README.md).
    o.chainLength = D == 2 ? 8 : 7;
    return o;
}

/// The bed's spec with `knob` at `value`, unstable steps allowed.
template <int D>
WorldSpec<D> mapSpec(Knob knob, double value) {
    WorldSpec<D> spec = testing::denseBox<D>(mapBox<D>());
    spec.settings.allowUnstableTimeStep = true;
    ContactParams& c = spec.materials.contact[0];
    switch (knob) {
        case Knob::kDamping:
            c.normalDampingRatio = value;
            break;
        case Knob::kStiffnessRatio:
            c.shearStiffness = value * c.normalStiffness;
            break;
        case Knob::kRollingFriction:
            c.rollingFriction = value;
            break;
        case Knob::kBondStiffness:
            spec.materials.bond[0].modulus *= value;
            break;
    }
    return spec;
}

struct SettledBed {
    std::vector<std::byte> checkpoint;
    double bound = 0.0;   ///< Δt_bound, the critical estimate of the settled bed [s]
    std::string binding;  ///< the springs that bind it
    std::string error;    ///< non-empty when settling itself failed
};

inline constexpr int kSettleRounds = 36;
inline constexpr std::int64_t kSettleStepsPerRound = 100;

template <int D>
SettledBed settleBed(Knob knob, double value) {
    SettledBed out;
    auto world = World<D>::create(mapSpec<D>(knob, value));
    if (!world) {
        out.error = world.status().toString();
        return out;
    }
    // The dense box's own step (0.15·τ_min) caps the settling step: the loose lattice's estimate
    // counts few contacts, and the bed forms its contacts within a round.
    const double cap = world->state().settings.timeStep;
    Status s = world->setLocalDamping(0.3);
    for (int r = 0; r < kSettleRounds && s; ++r) {
        s = world->setTimeStep(std::fmin(cap, 0.5 * world->criticalStep().timeStep));
        if (s) s = world->run(kSettleStepsPerRound);
    }
    if (s) s = world->setLocalDamping(0.0);
    if (!s) {
        out.error = s.toString();
        return out;
    }
    const CriticalStep crit = world->criticalStep();
    out.bound = crit.timeStep;
    out.binding = crit.bindingSpring;
    out.checkpoint = world->saveCheckpoint();
    return out;
}

/// Samples of the ground truth's quantities.
template <int D>
struct BedSample {
    double energy = 0.0;  ///< E_kin + E_el + E_grav [J] (2D: J/m)
    double maxSpeed = 0.0;
    std::int64_t outOfBox = 0;
    bool finite = true;
};

template <int D>
BedSample<D> sampleBed(const World<D>& world) {
    BedSample<D> s;
    const auto& ps = world.state().particles;
    const AxisBox<D> box = wallBox(world.state());
    for (std::size_t p = 0; p < ps.size(); ++p) {
        const bool spinFinite = std::isfinite(spinNorm2(ps.spin[p]));
        if (!ps.position[p].allFinite() || !ps.velocity[p].allFinite() || !spinFinite) {
            s.finite = false;
            return s;
        }
        s.maxSpeed = std::fmax(s.maxSpeed, ps.velocity[p].norm());
        const Vec<D> r = Vec<D>::Constant(ps.radius[p]);
        const bool inside = (ps.position[p].array() >= (box.lo - r).array()).all() &&
                            (ps.position[p].array() <= (box.hi + r).array()).all();
        s.outOfBox += inside ? 0 : 1;
    }
    const EnergyReport e = world.energy();
    s.energy = e.kinetic + e.contactElastic + e.bondElastic + e.gravitational;
    s.finite = std::isfinite(s.energy);
    return s;
}

/// The ground truth's starting values: E_0, the scale S = E_kin + E_el + M·g·R̄, the speed
/// bound √(2·g·H) + v_max,0.
template <int D>
void startRecord(const World<D>& world, RunRecord& r) {
    const auto& w = world.state();
    const EnergyReport e = world.energy();
    const BedSample<D> s = sampleBed(world);
    double mass = 0.0, radii = 0.0;
    for (std::size_t p = 0; p < w.particles.size(); ++p) {
        mass += w.particles.mass[p];
        radii += w.particles.radius[p];
    }
    const double g = w.settings.gravity.norm();
    const AxisBox<D> box = wallBox(w);
    r.energyStart = s.energy;
    r.energyMax = s.energy;
    r.energyScale = e.kinetic + e.contactElastic + e.bondElastic +
                    mass * g * radii / static_cast<double>(w.particles.size());
    r.speedBound = std::sqrt(2.0 * g * (box.hi[D - 1] - box.lo[D - 1])) + s.maxSpeed;
}

inline constexpr std::int64_t kSampleEvery = 10;

/// Runs the settled bed at Δt = fraction × bound for `steps` steps, going on after a watchdog
/// alarm (recorded once) until the budget, a non-finite state, or both the alarm and a
/// ground-truth breach are in.
template <int D>
RunRecord runPoint(const SettledBed& bed, double fraction, std::int64_t steps) {
    RunRecord r;
    r.stepsAsked = steps;
    auto world = World<D>::loadCheckpoint(bed.checkpoint, 1);
    if (!world || !world->setTimeStep(fraction * bed.bound)) {
        r.finite = false;
        r.watchdogMessage = "could not start the run";
        return r;
    }
    startRecord(*world, r);
    const std::int64_t start = world->state().step;
    for (std::int64_t k = 1; k <= steps; ++k) {
        const Status s = world->step();
        if (!s && !r.watchdogStopped) {
            r.watchdogStopped = true;
            r.watchdogStep = world->state().step - start;
            r.watchdogMessage = s.message();
        }
        if (k % kSampleEvery != 0 && k != steps && s) continue;
        const BedSample<D> b = sampleBed(*world);
        r.stepsRun = world->state().step - start;
        r.finite = r.finite && b.finite;
        if (b.finite) {
            r.energyMax = std::fmax(r.energyMax, b.energy);
            r.maxSpeed = std::fmax(r.maxSpeed, b.maxSpeed);
            r.outOfBox = std::max(r.outOfBox, b.outOfBox);
        }
        if (r.breachStep < 0 && groundTruthUnstable(r)) r.breachStep = r.stepsRun;
        if (!r.finite || (r.watchdogStopped && r.breachStep >= 0)) break;
    }
    return r;
}

}  // namespace rhizo::bench
