#pragma once
/// The persistent fields of a WorldState, visited in one fixed order. The checkpoint writer,
/// the checkpoint reader and the state hash all walk this list, so a field added here is saved,
/// restored and hashed at once. Structs with padding are visited field by field (padding bytes
/// are indeterminate and must not reach a hash). Derived data (gather tables, force slots,
/// critical-step cache) is not visited: it is rebuilt from these fields.
///
/// A visitor provides `scalar(T&)` for plain values and `column(C&)` for Column/std::vector of
/// padding-free plain data; `count(std::size_t&)` precedes vectors of structs;
/// `scalarSince(version, T&)` and `columnSince(version, C&)` a field added in that format
/// version (a reader of an older payload leaves it as it is);
/// `section(present, f)` visits an optional group of fields through f when it is present (the
/// writer stores a presence byte, the reader reads it, the hash sees nothing of an absent one).

#include "core/world/world_state.hpp"

namespace rhizo {

template <class V, class S>
void visitServo(V& v, S& s) {
    v.scalar(s.enabled);
    v.scalar(s.targetForce);
    v.scalar(s.targetStress);
    v.scalar(s.area);
    v.scalar(s.relaxation);
    v.scalar(s.maxSpeed);
}

template <class V, class C>
void visitContactParams(V& v, C& c) {
    v.scalar(c.effectiveModulus);
    v.scalar(c.stiffnessRatio);
    v.scalar(c.normalStiffness);
    v.scalar(c.shearStiffness);
    v.scalar(c.friction);
    v.scalar(c.rollingFriction);
    v.scalar(c.normalDampingRatio);
    v.scalar(c.shearDampingRatio);
    v.scalar(c.normalDampingCoeff);
    v.scalar(c.shearDampingCoeff);
    v.scalar(c.noTension);
    v.scalar(c.shearDashpotWhileSliding);
    v.scalar(c.inert);
}

template <class V, class B>
void visitBondParams(V& v, B& b) {
    v.scalar(b.modulus);
    v.scalar(b.stiffnessRatio);
    v.scalar(b.tensileStrength);
    v.scalar(b.cohesion);
    v.scalar(b.frictionAngle);
    v.scalar(b.radiusMultiplier);
    v.scalar(b.momentFactor);
}

/// Visits a std::vector of structs: its size, then `each(v, element)` per element.
template <class V, class Vector, class Each>
void visitVector(V& v, Vector& vec, const Each& each) {
    std::size_t n = vec.size();
    v.count(n);
    if constexpr (!std::is_const_v<Vector>) vec.resize(n);
    for (auto& e : vec) each(v, e);
}

/// Whether a world has ever had sleeping grains set up: settings.sleep not the default, or
/// sleep state recorded. Without it the sleep section is absent, so a world that never sleeps
/// hashes (and its checkpoint holds) exactly what it did before sleeping existed.
template <class W>
bool sleepInUse(const W& w) noexcept {
    const auto& s = w.sleep;
    return !(w.settings.sleep == SleepSettings{}) || !s.calm.empty() || !s.asleep.empty() ||
           !s.liveAtCheck.empty() || !s.load.empty() || !s.loadScale.empty() || s.fellAsleep != 0 ||
           s.wokeUp != 0 || s.kept.size() != 0;
}

/// settings.sleep and the sleeping grains' state (core/world/sleep.hpp).
template <class V, class W>
void visitSleep(V& v, W& w) {
    auto& s = w.settings.sleep;
    v.scalar(s.enabled);
    v.scalar(s.checkEvery);
    v.scalar(s.calmChecks);
    v.scalar(s.sleepSpeedRatio);
    v.scalar(s.wakeSpeedRatio);
    v.scalar(s.sleepForceRatio);
    v.scalar(s.wakeForceRatio);
    v.scalar(s.soil);
    v.scalar(s.rootMargin);
    v.column(w.sleep.calm);
    v.column(w.sleep.asleep);
    v.column(w.sleep.liveAtCheck);
    v.column(w.sleep.load);
    v.column(w.sleep.loadScale);
    v.scalar(w.sleep.fellAsleep);
    v.scalar(w.sleep.wokeUp);
    // Version 7: the sleepers' kept contacts (core/neighbor/kept_contacts.hpp).
    v.columnSince(7, w.sleep.kept.a);
    v.columnSince(7, w.sleep.kept.b);
    v.columnSince(7, w.sleep.kept.history);
}

template <class V, class W>
void visitState(V& v, W& w) {
    auto& s = w.settings;
    v.scalar(s.timeStep);
    v.scalar(s.safetyFactor);
    v.scalar(s.allowUnstableTimeStep);
    v.scalar(s.adaptiveTimeStep);
    v.scalar(s.gravity);
    v.scalar(s.skin);
    v.scalar(s.localDamping);
    v.scalar(s.contactModel);
    v.scalar(s.reorderEvery);
    v.scalar(s.watchdog.enabled);
    v.scalar(s.watchdog.checkEvery);
    v.scalar(s.watchdog.maxOverlapRatio);
    v.scalar(s.watchdog.energyGrowthRatio);
    v.scalar(s.seed);

    auto& m = w.materials;
    v.column(m.density);
    visitVector(v, m.contact, [](V& vv, auto& c) { visitContactParams(vv, c); });
    visitVector(v, m.bond, [](V& vv, auto& b) { visitBondParams(vv, b); });

    auto& ps = w.particles;
    v.column(ps.position);
    v.column(ps.velocity);
    v.column(ps.spin);
    v.column(ps.force);
    v.column(ps.torque);
    v.column(ps.radius);
    v.column(ps.mass);
    v.column(ps.invMass);
    v.column(ps.invInertia);
    v.column(ps.inertia);
    v.column(ps.material);
    v.column(ps.motion);
    v.column(ps.prescribedVelocity);
    v.column(ps.prescribedSpin);
    v.column(ps.externalForce);
    v.column(ps.id);
    v.column(ps.referencePosition);
    v.column(ps.referenceRadius);
    v.column(ps.indexOfId);
    v.column(w.massFromDensity);

    auto& pl = w.pairs;
    v.column(pl.i);
    v.column(pl.j);
    v.column(pl.history);
    v.column(pl.bond);
    // The slots of the last step: scenes read them between steps (a growing root's radial
    // pressure and tip resistance), so a resumed run must see the same values.
    v.column(pl.forceOnJ);

    visitVector(v, w.walls.spec, [](V& vv, auto& wall) {
        vv.scalar(wall.point);
        vv.scalar(wall.normal);
        vv.scalar(wall.velocity);
        vv.scalar(wall.material);
        visitServo(vv, wall.servo);
    });
    v.column(w.walls.force);
    v.column(w.walls.contactStiffness);
    v.column(w.walls.displacementSinceBuild);
    v.column(w.wallPairs.particle);
    v.column(w.wallPairs.wall);
    v.column(w.wallPairs.history);
    v.column(w.wallPairs.forceOnWall);

    auto& bs = w.bonds;
    v.column(bs.a);
    v.column(bs.b);
    v.column(bs.param);
    v.column(bs.broken);
    v.column(bs.history);
    v.column(bs.pair);
    visitVector(v, bs.breaks, [](V& vv, auto& br) {
        vv.scalar(br.bond);
        vv.scalar(br.a);
        vv.scalar(br.b);
        vv.scalar(br.step);
        vv.scalar(br.time);
        vv.scalar(br.position);
        vv.scalar(br.mode);
        vv.scalar(br.normalForce);
        vv.scalar(br.shearForce);
        vv.scalar(br.maxNormalStress);
        vv.scalar(br.maxShearStress);
    });

    v.scalar(w.time);
    v.scalar(w.timeStep);
    v.scalar(w.step);
    v.scalar(w.rebuilds);
    v.scalar(w.needRebuild);
    v.column(w.insertedSinceBuild);
    v.scalar(w.needReorder);
    v.scalar(w.maxDisplacement);
    v.scalar(w.watchdog.externalWork);
    v.scalar(w.watchdog.energyScale);
    v.scalarSince(6, w.watchdog.springScale);
    v.scalar(w.watchdog.minHamiltonian);
    v.scalar(w.watchdog.referenceGravity);
    v.scalar(w.watchdog.primed);
    v.section(sleepInUse(w), [&] { visitSleep(v, w); });
    auto rng = w.rng.state();
    v.scalar(rng);
    if constexpr (!std::is_const_v<W>) w.rng.setState(rng);
}

}  // namespace rhizo
