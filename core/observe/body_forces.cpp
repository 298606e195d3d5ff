#include "core/observe/body_forces.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace rhizo {

template <int D>
Vec<D> forceOnSet(const WorldState<D>& w, const BodySet& set, bool walls, const BodySet* onlyFrom) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    const auto& wp = w.wallPairs;
    assert(pl.iBegin.size() == ps.size() + 1 && "the pair list's gather tables are built");
    auto counts = [&](std::int32_t other) {
        const ParticleId id = ps.id[other];
        if (set.contains(id)) return false;
        return onlyFrom == nullptr || onlyFrom->contains(id);
    };
    Vec<D> total = Vec<D>::Zero();
    for (ParticleId id : set.ids) {
        const std::int32_t p = ps.indexOf(id);
        if (p < 0) continue;
        for (std::int32_t c = pl.iBegin[p]; c < pl.iBegin[p + 1]; ++c) {
            if (counts(pl.j[c])) total -= pl.forceOnJ[c];
        }
        for (std::int32_t k = pl.jBegin[p]; k < pl.jBegin[p + 1]; ++k) {
            const std::int32_t c = pl.jPairs[k];
            if (counts(pl.i[c])) total += pl.forceOnJ[c];
        }
        if (walls && onlyFrom == nullptr) {
            for (std::int32_t c = wp.begin[p]; c < wp.begin[p + 1]; ++c) total -= wp.forceOnWall[c];
        }
    }
    return total;
}

template <int D>
double normalForceOnSet(const WorldState<D>& w, const BodySet& set, const BodySet* onlyFrom) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    assert(pl.iBegin.size() == ps.size() + 1 && "the pair list's gather tables are built");
    auto counts = [&](std::int32_t other) {
        const ParticleId id = ps.id[other];
        return !set.contains(id) && (onlyFrom == nullptr || onlyFrom->contains(id));
    };
    // The repulsion along i → j of a touching pair c (its force on j there).
    auto normal = [&](std::int32_t c) {
        const std::int32_t i = pl.i[c], j = pl.j[c];
        const Vec<D> d = ps.position[j] - ps.position[i];
        const double dist = d.norm();
        if (dist == 0.0 || ps.radius[i] + ps.radius[j] - dist <= 0.0) return 0.0;
        return pl.forceOnJ[c].dot(d) / dist;
    };
    double total = 0.0;
    for (ParticleId id : set.ids) {
        const std::int32_t p = ps.indexOf(id);
        if (p < 0) continue;
        for (std::int32_t c = pl.iBegin[p]; c < pl.iBegin[p + 1]; ++c) {
            if (counts(pl.j[c])) total += normal(c);
        }
        for (std::int32_t k = pl.jBegin[p]; k < pl.jBegin[p + 1]; ++k) {
            const std::int32_t c = pl.jPairs[k];
            if (counts(pl.i[c])) total += normal(c);
        }
    }
    return total;
}

template Vec<2> forceOnSet<2>(const WorldState<2>&, const BodySet&, bool, const BodySet*);
template Vec<3> forceOnSet<3>(const WorldState<3>&, const BodySet&, bool, const BodySet*);
template <int D>
double lateralNormalForceOnChain(const WorldState<D>& w, std::span<const ParticleId> chain) {
    const auto& ps = w.particles;
    const auto& pl = w.pairs;
    assert(pl.iBegin.size() == ps.size() + 1 && "the pair list's gather tables are built");
    if (chain.size() < 2) return 0.0;
    const BodySet set = BodySet::of(chain);
    auto position = [&](std::size_t k) { return ps.position[ps.indexOf(chain[k])]; };
    // F_n times the lateral share of the unit normal, for pair c seen from chain node p.
    auto lateral = [&](std::int32_t c, const Vec<D>& axis) {
        const std::int32_t i = pl.i[c], j = pl.j[c];
        const Vec<D> d = ps.position[j] - ps.position[i];
        const double dist = d.norm();
        if (dist == 0.0 || ps.radius[i] + ps.radius[j] - dist <= 0.0) return 0.0;
        const Vec<D> n = d / dist;
        const double along = n.dot(axis);
        return pl.forceOnJ[c].dot(n) * std::sqrt(std::max(0.0, 1.0 - along * along));
    };
    double total = 0.0;
    for (std::size_t k = 0; k < chain.size(); ++k) {
        const std::int32_t p = ps.indexOf(chain[k]);
        if (p < 0) continue;
        const std::size_t before = k == 0 ? 0 : k - 1;
        const std::size_t after = k + 1 == chain.size() ? k : k + 1;
        const Vec<D> span = position(after) - position(before);
        if (span.squaredNorm() == 0.0) continue;
        const Vec<D> axis = span.normalized();
        for (std::int32_t c = pl.iBegin[p]; c < pl.iBegin[p + 1]; ++c) {
            if (!set.contains(ps.id[pl.j[c]])) total += lateral(c, axis);
        }
        for (std::int32_t q = pl.jBegin[p]; q < pl.jBegin[p + 1]; ++q) {
            const std::int32_t c = pl.jPairs[q];
            if (!set.contains(ps.id[pl.i[c]])) total += lateral(c, axis);
        }
    }
    return total;
}

template double normalForceOnSet<2>(const WorldState<2>&, const BodySet&, const BodySet*);
template double normalForceOnSet<3>(const WorldState<3>&, const BodySet&, const BodySet*);
template double lateralNormalForceOnChain<2>(const WorldState<2>&, std::span<const ParticleId>);
template double lateralNormalForceOnChain<3>(const WorldState<3>&, std::span<const ParticleId>);

}  // namespace rhizo
