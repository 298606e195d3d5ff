#include "core/contact/contact_pass.hpp"

#include <limits>

#include "core/contact/laws/linear_law.hpp"
#include "core/contact/laws/rolling_resistance_law.hpp"

namespace rhizo {

namespace {

constexpr std::size_t kPairGrain = 4096;
/// First bodies per chunk of the pair pass (~4.7 pairs each in a dense 3D bed).
constexpr std::size_t kFirstBodyGrain = 512;

/// Parallel over first bodies i: the pairs of i are the contiguous run [iBegin[i], iBegin[i+1]).
/// Each pair writes its history and its slots for body j (forceOnJ, torqueOnJ); the force and
/// torque on i are summed here, in pair order, and stored as i's partial total in
/// ps.force/ps.torque, so the gather only adds the j-side slots and the walls (the same sums in
/// the same order as summing the slots there). torqueOnI is left to bonded pairs.
///
/// `flatten` inlines the law and the geometry helpers into the loop (GCC otherwise keeps the
/// 3D law out of line and passes its arguments through memory).
template <int D, class Law>
[[gnu::flatten]] void pairChunk(WorldState<D>& w, std::size_t begin, std::size_t end) {
    auto& ps = w.particles;
    auto& pl = w.pairs;
    const MaterialTable& mt = w.materials;
    const double dt = w.timeStep;
    for (std::size_t i = begin; i < end; ++i) {
        Vec<D> forceOnI = Vec<D>::Zero();
        Spin<D> torqueOnI = zeroSpin<D>();
        const std::int32_t first = pl.iBegin[i];
        const std::int32_t last = pl.iBegin[i + 1];
        if (first == last) {
            ps.force[i] = forceOnI;
            ps.torque[i] = torqueOnI;
            continue;
        }
        const Vec<D> xi = ps.position[i];
        const Vec<D> vi = ps.velocity[i];
        const Spin<D> wi = ps.spin[i];
        const double ri = ps.radius[i];
        const double invMassI = ps.invMass[i];
        const MaterialId materialI = ps.material[i];
        for (std::int32_t c = first; c < last; ++c) {
            if (pl.bond[c] >= 0) continue;
            const std::int32_t j = pl.j[c];
            const double rj = ps.radius[j];
            const Vec<D> xj = ps.position[j];
            const Vec<D> d = xj - xi;
            const double touch = ri + rj;
            if (d.squaredNorm() >= touch * touch) {  // apart: no force, history reset
                pl.history[c] = ContactHistory<D>::zero();
                pl.forceOnJ[c].setZero();
                pl.torqueOnJ[c] = zeroSpin<D>();
                continue;
            }
            const ContactGeometry<D> g = ballBallGeometry<D>(xi, xj, ri, rj);
            const ContactMotion<D> m = relativeMotion<D>(g, vi, wi, ps.velocity[j], ps.spin[j]);
            const ContactParams& p = mt.pair(materialI, ps.material[j]);
            const ContactSprings s = resolveSprings<D>(p, ri, rj, invMassI, ps.invMass[j]);
            const ContactForce<D> f = Law::evaluate(s, p, g, m, pl.history[c], dt);
            pl.forceOnJ[c] = f.forceOnJ;
            pl.torqueOnJ[c] = f.torqueOnJ;
            forceOnI -= f.forceOnJ;
            torqueOnI += f.torqueOnI;
        }
        ps.force[i] = forceOnI;
        ps.torque[i] = torqueOnI;
    }
}

template <int D, class Law>
void pairPass(WorldState<D>& w, Exec& exec) {
    exec.forRange(w.particles.size(), kFirstBodyGrain,
                  [&](std::size_t begin, std::size_t end) { pairChunk<D, Law>(w, begin, end); });
}

template <int D, class Law>
void wallPass(WorldState<D>& w, Exec& exec) {
    const auto& ps = w.particles;
    auto& wp = w.wallPairs;
    const MaterialTable& mt = w.materials;
    const double dt = w.timeStep;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    exec.forRange(wp.size(), kPairGrain, [&](std::size_t begin, std::size_t end) {
        for (std::size_t c = begin; c < end; ++c) {
            const std::int32_t p = wp.particle[c];
            const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
            const double r = ps.radius[p];
            const double dist = (ps.position[p] - wall.point).dot(wall.normal);
            if (dist >= r) {
                wp.history[c] = ContactHistory<D>::zero();
                wp.forceOnWall[c].setZero();
                wp.torqueOnParticle[c] = zeroSpin<D>();
                wp.normalStiffness[c] = 0.0;
                continue;
            }
            ContactGeometry<D> g;
            g.normal = -wall.normal;
            g.overlap = r - dist;
            g.armI = r - 0.5 * g.overlap;
            g.armJ = 0.0;
            g.effRadius = r;
            const ContactMotion<D> m =
                relativeMotion<D>(g, ps.velocity[p], ps.spin[p], wall.velocity, zeroSpin<D>());
            const ContactParams& prm = mt.pair(ps.material[p], wall.material);
            const ContactSprings s = resolveSprings<D>(prm, r, kInf, ps.invMass[p], 0.0);
            const ContactForce<D> f = Law::evaluate(s, prm, g, m, wp.history[c], dt);
            wp.forceOnWall[c] = f.forceOnJ;
            wp.torqueOnParticle[c] = f.torqueOnI;
            wp.normalStiffness[c] = s.kn;
        }
    });
}

}  // namespace

template <int D>
void computeContactForces(WorldState<D>& w, Exec& exec) {
    switch (w.settings.contactModel) {
        case ContactModel::kLinear:
            pairPass<D, LinearLaw<D>>(w, exec);
            break;
        case ContactModel::kRollingResistance:
            pairPass<D, RollingResistanceLaw<D>>(w, exec);
            break;
    }
}

template <int D>
void computeWallForces(WorldState<D>& w, Exec& exec) {
    switch (w.settings.contactModel) {
        case ContactModel::kLinear:
            wallPass<D, LinearLaw<D>>(w, exec);
            break;
        case ContactModel::kRollingResistance:
            wallPass<D, RollingResistanceLaw<D>>(w, exec);
            break;
    }
}

template void computeContactForces<2>(WorldState<2>&, Exec&);
template void computeContactForces<3>(WorldState<3>&, Exec&);
template void computeWallForces<2>(WorldState<2>&, Exec&);
template void computeWallForces<3>(WorldState<3>&, Exec&);

}  // namespace rhizo
