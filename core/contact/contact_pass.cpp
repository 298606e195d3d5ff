#include "core/contact/contact_pass.hpp"

#include <limits>

#include "core/contact/laws/linear_law.hpp"
#include "core/contact/laws/rolling_resistance_law.hpp"

namespace rhizo {

namespace {

constexpr std::size_t kPairGrain = 4096;

template <int D>
void clearSlot(PairList<D>& pl, std::size_t c) {
    pl.forceOnJ[c].setZero();
    pl.torqueOnI[c] = zeroSpin<D>();
    pl.torqueOnJ[c] = zeroSpin<D>();
}

template <int D, class Law>
void pairPass(WorldState<D>& w, Exec& exec) {
    const auto& ps = w.particles;
    auto& pl = w.pairs;
    const MaterialTable& mt = w.materials;
    const double dt = w.timeStep;
    exec.forRange(pl.size(), kPairGrain, [&](std::size_t begin, std::size_t end) {
        for (std::size_t c = begin; c < end; ++c) {
            if (pl.bond[c] >= 0) continue;
            const std::int32_t i = pl.i[c];
            const std::int32_t j = pl.j[c];
            const double ri = ps.radius[i];
            const double rj = ps.radius[j];
            const Vec<D> d = ps.position[j] - ps.position[i];
            const double touch = ri + rj;
            if (d.squaredNorm() >= touch * touch) {  // apart: no force, history reset
                pl.history[c] = ContactHistory<D>::zero();
                clearSlot(pl, c);
                continue;
            }
            const ContactGeometry<D> g = ballBallGeometry<D>(ps.position[i], ps.position[j], ri, rj);
            const ContactMotion<D> m =
                relativeMotion<D>(g, ps.velocity[i], ps.spin[i], ps.velocity[j], ps.spin[j]);
            const ContactParams& p = mt.pair(ps.material[i], ps.material[j]);
            const ContactSprings s = resolveSprings<D>(p, ri, rj, ps.invMass[i], ps.invMass[j]);
            const ContactForce<D> f = Law::evaluate(s, p, g, m, pl.history[c], dt);
            pl.forceOnJ[c] = f.forceOnJ;
            pl.torqueOnI[c] = f.torqueOnI;
            pl.torqueOnJ[c] = f.torqueOnJ;
        }
    });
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
        case ContactModel::kLinear: pairPass<D, LinearLaw<D>>(w, exec); break;
        case ContactModel::kRollingResistance: pairPass<D, RollingResistanceLaw<D>>(w, exec); break;
    }
}

template <int D>
void computeWallForces(WorldState<D>& w, Exec& exec) {
    switch (w.settings.contactModel) {
        case ContactModel::kLinear: wallPass<D, LinearLaw<D>>(w, exec); break;
        case ContactModel::kRollingResistance: wallPass<D, RollingResistanceLaw<D>>(w, exec); break;
    }
}

template void computeContactForces<2>(WorldState<2>&, Exec&);
template void computeContactForces<3>(WorldState<3>&, Exec&);
template void computeWallForces<2>(WorldState<2>&, Exec&);
template void computeWallForces<3>(WorldState<3>&, Exec&);

}  // namespace rhizo
