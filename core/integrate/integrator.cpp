#include "core/integrate/integrator.hpp"

#include <cmath>

namespace rhizo {

namespace {

constexpr std::size_t kParticleGrain = 2048;

inline double sign(double v) { return (v > 0.0) - (v < 0.0); }

template <int D>
Vec<D> localDamping(const Vec<D>& f, const Vec<D>& v, double alpha) {
    Vec<D> out = f;
    for (int k = 0; k < D; ++k) out[k] -= alpha * std::fabs(f[k]) * sign(v[k]);
    return out;
}
inline double localDampingSpin(double t, double w, double alpha) {
    return t - alpha * std::fabs(t) * sign(w);
}
inline Vec3 localDampingSpin(const Vec3& t, const Vec3& w, double alpha) {
    return localDamping<3>(t, w, alpha);
}

}  // namespace

/// Adds to each particle p of [begin, end), after the partial total the contact pass left, first
/// the i-side slots of its bonded pairs, then the j-side slots of every pair with p as the second
/// body, then its wall slots — per particle in the fixed order of the CSR tables. Each is one flat
/// loop over the chunk's table entries (in particle order) adding in place: a loop per particle
/// mispredicted its exit for nearly every particle (2–3 entries each).
template <int D>
void gatherChunk(WorldState<D>& w, std::size_t begin, std::size_t end) {
    auto& ps = w.particles;
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    Vec<D>* const force = ps.force.data();
    Spin<D>* const torque = ps.torque.data();
    const std::int32_t* const pi = pl.i.data();
    const std::int32_t* const pj = pl.j.data();
    const Vec<D>* const forceOnJ = pl.forceOnJ.data();
    if (w.bonds.size() > 0) {
        const Spin<D>* const torqueOnI = pl.torqueOnI.data();
        for (std::int32_t c = pl.iBegin[begin]; c < pl.iBegin[end]; ++c) {
            if (pl.bond[c] < 0) continue;
            force[pi[c]] -= forceOnJ[c];
            torque[pi[c]] += torqueOnI[c];
        }
    }
    const std::int32_t* const jPairs = pl.jPairs.data();
    const Spin<D>* const torqueOnJ = pl.torqueOnJ.data();
    for (std::int32_t k = pl.jBegin[begin]; k < pl.jBegin[end]; ++k) {
        const std::int32_t c = jPairs[k];
        const std::int32_t p = pj[c];
        force[p] += forceOnJ[c];
        torque[p] += torqueOnJ[c];
    }
    const std::int32_t* const wallParticle = wp.particle.data();
    const Vec<D>* const forceOnWall = wp.forceOnWall.data();
    const Spin<D>* const torqueOnParticle = wp.torqueOnParticle.data();
    for (std::int32_t c = wp.begin[begin]; c < wp.begin[end]; ++c) {
        const std::int32_t p = wallParticle[c];
        force[p] -= forceOnWall[c];
        torque[p] += torqueOnParticle[c];
    }
}

template <int D>
void gatherForces(WorldState<D>& w, Exec& exec) {
    exec.forRange(w.active.count(), kParticleGrain, [&](std::size_t begin, std::size_t end) {
        w.active.forEachRun(begin, end,
                            [&](std::size_t b, std::size_t e) { gatherChunk(w, b, e); });
    });
}

/// The columns integration reads and writes, as raw pointers: Eigen's packet stores may alias
/// anything, so a loop over the store's vectors reloads every data pointer after each store.
template <int D>
struct MotionColumns {
    Vec<D>* position;
    Vec<D>* velocity;
    Spin<D>* spin;
    const Vec<D>* force;
    const Spin<D>* torque;
    const double* mass;
    const double* invMass;
    const double* invInertia;
    const double* radius;
    const Motion* motion;
    const Vec<D>* prescribedVelocity;
    const Spin<D>* prescribedSpin;
    const Vec<D>* externalForce;
    const Vec<D>* referencePosition;
    const double* referenceRadius;
};

template <int D>
MotionColumns<D> motionColumns(ParticleStore<D>& ps) {
    return {ps.position.data(),
            ps.velocity.data(),
            ps.spin.data(),
            ps.force.data(),
            ps.torque.data(),
            ps.mass.data(),
            ps.invMass.data(),
            ps.invInertia.data(),
            ps.radius.data(),
            ps.motion.data(),
            ps.prescribedVelocity.data(),
            ps.prescribedSpin.data(),
            ps.externalForce.data(),
            ps.referencePosition.data(),
            ps.referenceRadius.data()};
}

/// `k` by value: a local copy whose address never escapes, so stores through its pointers
/// cannot be taken to change them.
template <int D>
IntegrationReport integrateChunk(const MotionColumns<D> k, double dt, double alpha, const Vec<D> g,
                                 std::size_t begin, std::size_t end) {
    IntegrationReport r{0.0, 0.0};
    double maxMoved2 = 0.0;  // [m²], bodies that have not grown
    for (std::size_t p = begin; p < end; ++p) {
        if (k.motion[p] != Motion::kFree) {  // prescribed, or frozen (prescribed 0)
            k.velocity[p] = k.prescribedVelocity[p];
            k.spin[p] = k.prescribedSpin[p];
            double power = k.force[p].dot(k.velocity[p]);
            if constexpr (D == 2) {
                power += k.torque[p] * k.spin[p];
            } else {
                power += k.torque[p].dot(k.spin[p]);
            }
            // `power` is what the contacts deliver TO the prescribed body; the work it does
            // on the rest of the system is the opposite (sign fixed: it used to be added,
            // so a clamp stretching a bond counted its strain energy twice).
            r.workOnBodies -= power * dt;
        } else {
            Vec<D> f = k.force[p] + k.mass[p] * g + k.externalForce[p];
            Spin<D> t = k.torque[p];
            if (alpha > 0.0) {
                f = localDamping<D>(f, k.velocity[p], alpha);
                t = localDampingSpin(t, k.spin[p], alpha);
            }
            k.velocity[p] += (dt * k.invMass[p]) * f;
            k.spin[p] += (dt * k.invInertia[p]) * t;
            // Work of the external load over this step's displacement Δt·v(t+Δt/2).
            r.workOnBodies += k.externalForce[p].dot(k.velocity[p]) * dt;
        }
        k.position[p] += dt * k.velocity[p];
        // max |x − x_ref| + max(0, R − R_ref), without a square root per particle: when a
        // body has not grown the term is |x − x_ref| + 0 = |x − x_ref| exactly, and since the
        // correctly rounded √ is monotone, the max of the roots is the root of the max.
        // Comparisons instead of std::fmax (a libm call) give the same results, NaN included.
        const double grown = k.radius[p] - k.referenceRadius[p];
        const double moved2 = (k.position[p] - k.referencePosition[p]).squaredNorm();
        if (grown > 0.0) {
            const double moved = std::sqrt(moved2) + grown;
            if (moved > r.maxDisplacement) r.maxDisplacement = moved;
        } else if (moved2 > maxMoved2) {
            maxMoved2 = moved2;
        }
    }
    const double unGrown = std::sqrt(maxMoved2);
    if (unGrown > r.maxDisplacement) r.maxDisplacement = unGrown;
    return r;
}

template <int D>
IntegrationReport integrate(WorldState<D>& w, Exec& exec) {
    const MotionColumns<D> k = motionColumns(w.particles);
    const double dt = w.timeStep;
    const double alpha = w.settings.localDamping;
    const Vec<D> g = w.settings.gravity;
    auto combine = [](IntegrationReport a, IntegrationReport b) {
        return IntegrationReport{std::fmax(a.maxDisplacement, b.maxDisplacement),
                                 a.workOnBodies + b.workOnBodies};
    };
    // Over the active set: a chunk spanning two runs combines their reports in run order.
    auto chunk = [&](std::size_t begin, std::size_t end) {
        IntegrationReport r{0.0, 0.0};
        bool first = true;
        w.active.forEachRun(begin, end, [&](std::size_t b, std::size_t e) {
            const IntegrationReport part = integrateChunk<D>(k, dt, alpha, g, b, e);
            r = first ? part : combine(r, part);
            first = false;
        });
        return r;
    };
    return exec.reduce(w.active.count(), kParticleGrain, IntegrationReport{0.0, 0.0}, chunk,
                       combine);
}

template <int D>
void finishStep(WorldState<D>& w, const IntegrationReport& moved, double wallWork) noexcept {
    w.watchdog.externalWork += moved.workOnBodies + wallWork;
    w.maxDisplacement = moved.maxDisplacement;
    ++w.step;
    w.time += w.timeStep;
}

template void gatherForces<2>(WorldState<2>&, Exec&);
template void gatherForces<3>(WorldState<3>&, Exec&);
template IntegrationReport integrate<2>(WorldState<2>&, Exec&);
template IntegrationReport integrate<3>(WorldState<3>&, Exec&);
template void finishStep<2>(WorldState<2>&, const IntegrationReport&, double) noexcept;
template void finishStep<3>(WorldState<3>&, const IntegrationReport&, double) noexcept;

}  // namespace rhizo
