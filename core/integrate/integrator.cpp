#include "core/integrate/integrator.hpp"

#include <algorithm>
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

template <int D>
void gatherForces(WorldState<D>& w, Exec& exec) {
    auto& ps = w.particles;
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    const bool bonds = w.bonds.size() > 0;
    exec.forRange(ps.size(), kParticleGrain, [&](std::size_t begin, std::size_t end) {
        for (std::size_t p = begin; p < end; ++p) {
            // The contact pass left the sum over p's unbonded pairs as first body here.
            Vec<D> f = ps.force[p];
            Spin<D> t = ps.torque[p];
            if (bonds) {
                for (std::int32_t c = pl.iBegin[p]; c < pl.iBegin[p + 1]; ++c) {
                    if (pl.bond[c] < 0) continue;
                    f -= pl.forceOnJ[c];
                    t += pl.torqueOnI[c];
                }
            }
            for (std::int32_t k = pl.jBegin[p]; k < pl.jBegin[p + 1]; ++k) {
                const std::int32_t c = pl.jPairs[k];
                f += pl.forceOnJ[c];
                t += pl.torqueOnJ[c];
            }
            for (std::int32_t c = wp.begin[p]; c < wp.begin[p + 1]; ++c) {
                f -= wp.forceOnWall[c];
                t += wp.torqueOnParticle[c];
            }
            ps.force[p] = f;
            ps.torque[p] = t;
        }
    });
}

template <int D>
IntegrationReport integrate(WorldState<D>& w, Exec& exec) {
    auto& ps = w.particles;
    const double dt = w.timeStep;
    const double alpha = w.settings.localDamping;
    const Vec<D> g = w.settings.gravity;
    auto chunk = [&](std::size_t begin, std::size_t end) {
        IntegrationReport r{0.0, 0.0};
        double maxMoved2 = 0.0;  // [m²], bodies that have not grown
        for (std::size_t p = begin; p < end; ++p) {
            if (ps.motion[p] == Motion::kPrescribed) {
                ps.velocity[p] = ps.prescribedVelocity[p];
                ps.spin[p] = ps.prescribedSpin[p];
                double power = ps.force[p].dot(ps.velocity[p]);
                if constexpr (D == 2) {
                    power += ps.torque[p] * ps.spin[p];
                } else {
                    power += ps.torque[p].dot(ps.spin[p]);
                }
                // `power` is what the contacts deliver TO the prescribed body; the work it does
                // on the rest of the system is the opposite (sign fixed: it used to be added,
                // so a clamp stretching a bond counted its strain energy twice).
                r.workOnBodies -= power * dt;
            } else {
                Vec<D> f = ps.force[p] + ps.mass[p] * g + ps.externalForce[p];
                Spin<D> t = ps.torque[p];
                if (alpha > 0.0) {
                    f = localDamping<D>(f, ps.velocity[p], alpha);
                    t = localDampingSpin(t, ps.spin[p], alpha);
                }
                ps.velocity[p] += (dt * ps.invMass[p]) * f;
                ps.spin[p] += (dt * ps.invInertia[p]) * t;
                // Work of the external load over this step's displacement Δt·v(t+Δt/2).
                r.workOnBodies += ps.externalForce[p].dot(ps.velocity[p]) * dt;
            }
            ps.position[p] += dt * ps.velocity[p];
            // max |x − x_ref| + max(0, R − R_ref), without a square root per particle: when a
            // body has not grown the term is |x − x_ref| + 0 = |x − x_ref| exactly, and since the
            // correctly rounded √ is monotone, the max of the roots is the root of the max.
            // Comparisons instead of std::fmax (a libm call) give the same results, NaN included.
            const double grown = ps.radius[p] - ps.referenceRadius[p];
            const double moved2 = (ps.position[p] - ps.referencePosition[p]).squaredNorm();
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
    };
    auto combine = [](IntegrationReport a, IntegrationReport b) {
        return IntegrationReport{std::fmax(a.maxDisplacement, b.maxDisplacement),
                                 a.workOnBodies + b.workOnBodies};
    };
    return exec.reduce(ps.size(), kParticleGrain, IntegrationReport{0.0, 0.0}, chunk, combine);
}

template <int D>
double advanceWalls(WorldState<D>& w) {
    auto& walls = w.walls;
    const auto& wp = w.wallPairs;
    const std::size_t nw = walls.size();
    for (std::size_t k = 0; k < nw; ++k) {
        walls.force[k].setZero();
        walls.contactStiffness[k] = 0.0;
    }
    for (std::size_t c = 0; c < wp.size(); ++c) {
        walls.force[wp.wall[c]] += wp.forceOnWall[c];
        walls.contactStiffness[wp.wall[c]] += wp.normalStiffness[c];
    }
    double work = 0.0;
    const double dt = w.timeStep;
    for (std::size_t k = 0; k < nw; ++k) {
        WallSpec<D>& wall = walls.spec[k];
        if (wall.servo.enabled) {
            const ServoSettings& s = wall.servo;
            const double pressing = -walls.force[k].dot(wall.normal);  // compressive, ≥ 0 usually
            const double error = pressing - s.target();
            const double stiffness = walls.contactStiffness[k];
            double speed = stiffness > 0.0 ? s.relaxation * error / (stiffness * dt)
                                           : (error > 0.0 ? s.maxSpeed : -s.maxSpeed);
            speed = std::clamp(speed, -s.maxSpeed, s.maxSpeed);
            wall.velocity = -speed * wall.normal;  // positive speed retreats from the particles
        }
        // The particles receive −force; the wall moves by v·Δt.
        work += -walls.force[k].dot(wall.velocity) * dt;
        const Vec<D> step = dt * wall.velocity;
        wall.point += step;
        walls.displacementSinceBuild[k] += step;
    }
    return work;
}

template void gatherForces<2>(WorldState<2>&, Exec&);
template void gatherForces<3>(WorldState<3>&, Exec&);
template IntegrationReport integrate<2>(WorldState<2>&, Exec&);
template IntegrationReport integrate<3>(WorldState<3>&, Exec&);
template double advanceWalls<2>(WorldState<2>&);
template double advanceWalls<3>(WorldState<3>&);

}  // namespace rhizo
