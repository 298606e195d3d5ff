#include "core/observe/energy.hpp"

#include <type_traits>
#include <utility>

#include "core/bonds/parallel_bond_law.hpp"
#include "core/contact/contact_law.hpp"

namespace rhizo {

namespace {

EnergyReport plus(EnergyReport a, const EnergyReport& b) {
    a.kinetic += b.kinetic;
    a.contactElastic += b.contactElastic;
    a.bondElastic += b.bondElastic;
    a.gravitational += b.gravitational;
    return a;
}

template <int D>
EnergyReport bodyEnergies(const WorldState<D>& w, Exec& exec) {
    const auto& ps = w.particles;
    return exec.reduce(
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
}

/// Overlap δ − δ_ref of the unbonded pair c [m]; ≤ 0 when apart.
template <int D>
double pairOverlap(const WorldState<D>& w, std::int32_t c) {
    const auto& ps = w.particles;
    const std::int32_t i = w.pairs.i[c], j = w.pairs.j[c];
    return ps.radius[i] + ps.radius[j] - (ps.position[j] - ps.position[i]).norm() -
           w.pairs.history[c].referenceOverlap;
}

template <int D, class Law>
ContactSprings pairSprings(const WorldState<D>& w, std::int32_t c) {
    const auto& ps = w.particles;
    const std::int32_t i = w.pairs.i[c], j = w.pairs.j[c];
    return Law::springs(w.materials.pair(ps.material[i], ps.material[j]), ps.radius[i],
                        ps.radius[j], ps.invMass[i], ps.invMass[j]);
}

/// Overlap of wall pair c [m] and its springs.
template <int D, class Law>
std::pair<double, ContactSprings> wallContact(const WorldState<D>& w, std::int32_t c) {
    const auto& ps = w.particles;
    const std::int32_t p = w.wallPairs.particle[c];
    const WallSpec<D>& wall = w.walls.spec[w.wallPairs.wall[c]];
    const double r = ps.radius[p];
    const double overlap = ballWallFrame<D>(ps.position[p], r, wall.point, wall.normal).overlap;
    if (overlap <= 0.0) return {overlap, ContactSprings{}};
    return {overlap,
            wallSprings<Law>(w.materials.pair(ps.material[p], wall.material), r, ps.invMass[p])};
}

template <int D, class Law>
double contactEnergies(const WorldState<D>& w, Exec& exec) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    auto pairs = [&](std::size_t b, std::size_t e) {
        EnergyReport r;
        for (std::size_t c = b; c < e; ++c) {
            if (pl.bond[c] >= 0) continue;
            const double overlap = pairOverlap(w, c);
            if (overlap <= 0.0) continue;
            const double ri = ps.radius[pl.i[c]], rj = ps.radius[pl.j[c]];
            r.contactElastic += Law::elasticEnergy(pairSprings<D, Law>(w, c), overlap,
                                                   pl.history[c], ri * rj / (ri + rj));
        }
        return r;
    };
    double out = exec.reduce(pl.size(), 4096, EnergyReport{}, pairs, plus).contactElastic;
    const auto& wp = w.wallPairs;
    for (std::size_t c = 0; c < wp.size(); ++c) {
        const auto [overlap, s] = wallContact<D, Law>(w, c);
        if (overlap <= 0.0) continue;
        out += Law::elasticEnergy(s, overlap, wp.history[c], ps.radius[wp.particle[c]]);
    }
    return out;
}

template <int D>
double bondEnergies(const WorldState<D>& w) {
    const auto& ps = w.particles;
    const auto& bs = w.bonds;
    double out = 0.0;
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (bs.broken[b]) continue;
        const double ra = ps.radius[ps.indexOf(bs.a[b])], rb = ps.radius[ps.indexOf(bs.b[b])];
        const BondSection<D> s = bondSection<D>(w.materials.bond[bs.param[b]], ra, rb);
        out += ParallelBondLaw<D>::strainEnergy(s, bs.history[b]);
    }
    return out;
}

}  // namespace

template <int D>
EnergyReport energyOf(const WorldState<D>& w, Exec& exec) {
    EnergyReport out = bodyEnergies(w, exec);
    withLaw<D>(w.settings.contactModel, [&]<class Law>(std::type_identity<Law>) {
        out.contactElastic += contactEnergies<D, Law>(w, exec);
    });
    out.bondElastic += bondEnergies(w);
    return out;
}

template <int D>
double normalEnergyOfParticle(const WorldState<D>& w, std::int32_t k) {
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    if (k < 0 || static_cast<std::size_t>(k) + 1 >= pl.iBegin.size()) return 0.0;
    return withLaw<D>(w.settings.contactModel, [&]<class Law>(std::type_identity<Law>) {
        auto pairEnergy = [&](std::int32_t c) {
            if (pl.bond[c] >= 0) return 0.0;
            const double overlap = pairOverlap(w, c);
            if (overlap <= 0.0) return 0.0;
            return Law::normalEnergy(pairSprings<D, Law>(w, c), overlap);
        };
        double e = 0.0;
        for (std::int32_t c = pl.iBegin[k]; c < pl.iBegin[k + 1]; ++c) e += pairEnergy(c);
        for (std::int32_t n = pl.jBegin[k]; n < pl.jBegin[k + 1]; ++n) {
            e += pairEnergy(pl.jPairs[n]);
        }
        for (std::int32_t c = wp.begin[k]; c < wp.begin[k + 1]; ++c) {
            const auto [overlap, s] = wallContact<D, Law>(w, c);
            if (overlap > 0.0) e += Law::normalEnergy(s, overlap);
        }
        return e;
    });
}

template EnergyReport energyOf<2>(const WorldState<2>&, Exec&);
template EnergyReport energyOf<3>(const WorldState<3>&, Exec&);
template double normalEnergyOfParticle<2>(const WorldState<2>&, std::int32_t);
template double normalEnergyOfParticle<3>(const WorldState<3>&, std::int32_t);

}  // namespace rhizo
