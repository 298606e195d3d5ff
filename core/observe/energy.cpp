/// World<D>::energy(): kinetic, elastic (contacts and bonds) and gravitational energy, summed
/// with deterministic reductions (fixed split points, fixed combine order).

#include "core/observe/energy.hpp"

#include <limits>

#include "core/bonds/parallel_bond_law.hpp"
#include "core/world/world.hpp"

namespace rhizo {

namespace {

template <int D>
double contactEnergy(const ContactSprings& s, double overlap, const ContactHistory<D>& h,
                     double effRadius, bool rolling) {
    if (overlap <= 0.0 || s.ks <= 0.0) return 0.0;  // apart, or an inert pair (no springs)
    double e = 0.5 * s.kn * overlap * overlap;
    if constexpr (D == 2) {
        e += 0.5 * h.shearForce * h.shearForce / s.ks;
    } else {
        e += 0.5 * h.shearForce.squaredNorm() / s.ks;
    }
    const double kr = s.ks * effRadius * effRadius;
    if (rolling && kr > 0.0) e += 0.5 * spinNorm2(h.rollingMoment) / kr;
    return e;
}

}  // namespace

template <int D>
EnergyReport World<D>::energy() const {
    const auto& w = state_;
    const auto& ps = w.particles;
    const bool rolling = w.settings.contactModel == ContactModel::kRollingResistance;
    auto plus = [](EnergyReport a, const EnergyReport& b) {
        a.kinetic += b.kinetic;
        a.contactElastic += b.contactElastic;
        a.bondElastic += b.bondElastic;
        a.gravitational += b.gravitational;
        return a;
    };
    EnergyReport out = exec_->reduce(
        ps.size(), 4096, EnergyReport{},
        [&](std::size_t b, std::size_t e) {
            EnergyReport r;
            for (std::size_t p = b; p < e; ++p) {
                r.kinetic += 0.5 * ps.mass[p] * ps.velocity[p].squaredNorm() +
                             0.5 * ps.inertia[p] * spinNorm2(ps.spin[p]);
                r.gravitational -= ps.mass[p] * w.settings.gravity.dot(ps.position[p]);
            }
            return r;
        },
        plus);
    const auto& pl = w.pairs;
    out = plus(out, exec_->reduce(
                        pl.size(), 4096, EnergyReport{},
                        [&](std::size_t b, std::size_t e) {
                            EnergyReport r;
                            for (std::size_t c = b; c < e; ++c) {
                                if (pl.bond[c] >= 0) continue;
                                const std::int32_t i = pl.i[c], j = pl.j[c];
                                const double ri = ps.radius[i], rj = ps.radius[j];
                                const double overlap = ri + rj -
                                                       (ps.position[j] - ps.position[i]).norm() -
                                                       pl.history[c].referenceOverlap;
                                if (overlap <= 0.0) continue;
                                const ContactSprings s = resolveSprings<D>(
                                    w.materials.pair(ps.material[i], ps.material[j]), ri, rj,
                                    ps.invMass[i], ps.invMass[j]);
                                r.contactElastic += contactEnergy<D>(s, overlap, pl.history[c],
                                                                     ri * rj / (ri + rj), rolling);
                            }
                            return r;
                        },
                        plus));
    const auto& wp = w.wallPairs;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < wp.size(); ++c) {
        const std::int32_t p = wp.particle[c];
        const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
        const double r = ps.radius[p];
        const double overlap = r - (ps.position[p] - wall.point).dot(wall.normal);
        if (overlap <= 0.0) continue;
        const ContactSprings s = resolveSprings<D>(w.materials.pair(ps.material[p], wall.material),
                                                   r, kInf, ps.invMass[p], 0.0);
        out.contactElastic += contactEnergy<D>(s, overlap, wp.history[c], r, rolling);
    }
    const auto& bs = w.bonds;
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (bs.broken[b]) continue;
        const double ra = ps.radius[ps.indexOf(bs.a[b])], rb = ps.radius[ps.indexOf(bs.b[b])];
        const BondSection<D> s = bondSection<D>(w.materials.bond[bs.param[b]], ra, rb);
        out.bondElastic += ParallelBondLaw<D>::strainEnergy(s, bs.history[b]);
    }
    return out;
}

template <int D>
double normalEnergyOfParticle(const WorldState<D>& w, std::int32_t k) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    if (k < 0 || static_cast<std::size_t>(k) + 1 >= pl.iBegin.size()) return 0.0;
    double e = 0.0;
    auto pairEnergy = [&](std::int32_t c) {
        if (pl.bond[c] >= 0) return 0.0;
        const std::int32_t i = pl.i[c], j = pl.j[c];
        const double ri = ps.radius[i], rj = ps.radius[j];
        const double overlap =
            ri + rj - (ps.position[j] - ps.position[i]).norm() - pl.history[c].referenceOverlap;
        if (overlap <= 0.0) return 0.0;
        const ContactSprings s = resolveSprings<D>(w.materials.pair(ps.material[i], ps.material[j]),
                                                   ri, rj, ps.invMass[i], ps.invMass[j]);
        return 0.5 * s.kn * overlap * overlap;
    };
    for (std::int32_t c = pl.iBegin[k]; c < pl.iBegin[k + 1]; ++c) e += pairEnergy(c);
    for (std::int32_t n = pl.jBegin[k]; n < pl.jBegin[k + 1]; ++n) e += pairEnergy(pl.jPairs[n]);
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (std::int32_t c = wp.begin[k]; c < wp.begin[k + 1]; ++c) {
        const WallSpec<D>& wall = w.walls.spec[wp.wall[c]];
        const double r = ps.radius[k];
        const double overlap = r - (ps.position[k] - wall.point).dot(wall.normal);
        if (overlap <= 0.0) continue;
        const ContactSprings s = resolveSprings<D>(w.materials.pair(ps.material[k], wall.material),
                                                   r, kInf, ps.invMass[k], 0.0);
        e += 0.5 * s.kn * overlap * overlap;
    }
    return e;
}

template double normalEnergyOfParticle<2>(const WorldState<2>&, std::int32_t);
template double normalEnergyOfParticle<3>(const WorldState<3>&, std::int32_t);
template EnergyReport World<2>::energy() const;
template EnergyReport World<3>::energy() const;

}  // namespace rhizo
