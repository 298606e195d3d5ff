#include "core/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/neighbor/frozen_grid.hpp"
#include "core/neighbor/kept_contacts.hpp"
#include "core/neighbor/neighbor_grid.hpp"

namespace rhizo {

namespace {

/// The automatic skin for smallest radius `rmin` [m]: half of it, or 1 mm with no body.
double automaticSkin(double rmin) noexcept { return std::isfinite(rmin) ? 0.5 * rmin : 1e-3; }

}  // namespace

template <int D>
double effectiveSkin(const WorldState<D>& w) noexcept {
    if (w.settings.skin > 0.0) return w.settings.skin;
    double rmin = std::numeric_limits<double>::infinity();
    for (double r : w.particles.radius) rmin = std::min(rmin, r);
    return automaticSkin(rmin);
}

namespace {

/// effectiveSkin between builds, when nothing structural has changed since the last one: the
/// active set's radii now, the others' as cached by the build (the same value, without a pass
/// over the dormant soil every step).
template <int D>
double skinSinceBuild(const WorldState<D>& w) noexcept {
    if (w.settings.skin > 0.0) return w.settings.skin;
    const double* const radius = w.particles.radius.data();
    double rmin = w.active.outsideMinRadius;
    w.active.forEachRun(0, w.active.count(), [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) rmin = std::min(rmin, radius[p]);
    });
    return automaticSkin(rmin);
}

/// effectiveSkin at a build, with the frozen grid current: the live bodies' radii now, the frozen
/// ones' as the grid holds them (the same value, without a pass over the dormant soil).
template <int D>
double skinAtBuild(const WorldState<D>& w) noexcept {
    if (w.settings.skin > 0.0) return w.settings.skin;
    const double* const radius = w.particles.radius.data();
    double rmin = w.frozen.minRadius;
    for (std::int32_t p : w.frozen.live) rmin = std::min(rmin, radius[p]);
    return automaticSkin(rmin);
}

}  // namespace

template <int D>
bool neighborsStale(const WorldState<D>& w) noexcept {
    if (w.needRebuild) return true;
    double wallMove = 0.0;
    for (const auto& d : w.walls.displacementSinceBuild) wallMove = std::max(wallMove, d.norm());
    const double skin = skinSinceBuild(w);
    return 2.0 * w.maxDisplacement > skin || w.maxDisplacement + wallMove > skin;
}

namespace {

/// Re-sorts particles along the cell order; maps the old pair lists and bonds' slots to the new
/// indices. Pairs whose order flips get their history converted. Returns nothing: w is updated.
template <int D>
void reorder(WorldState<D>& w, double cellSize) {
    auto& ps = w.particles;
    std::vector<std::int32_t> order = spatialOrder(ps, cellSize);
    // Frozen bodies last (stable: cell order within each group), so the active set is one run
    // of the free and prescribed bodies plus the ones added since.
    std::stable_partition(order.begin(), order.end(),
                          [&](std::int32_t p) { return ps.motion[p] != Motion::kFrozen; });
    std::vector<std::int32_t> newIndex(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        newIndex[order[k]] = static_cast<std::int32_t>(k);
    ps.permute(order);
    if (w.frozen.valid) remapFrozenGrid(w.frozen, newIndex);
    {
        Column<std::uint8_t> sorted(order.size());
        for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = w.massFromDensity[order[k]];
        w.massFromDensity.swap(sorted);
    }
    auto& pl = w.pairs;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        std::int32_t a = newIndex[pl.i[c]];
        std::int32_t b = newIndex[pl.j[c]];
        if (a > b) {
            std::swap(a, b);
            pl.history[c] = pl.history[c].swapped();
        }
        pl.i[c] = a;
        pl.j[c] = b;
    }
    for (std::size_t c = 0; c < w.wallPairs.size(); ++c) {
        w.wallPairs.particle[c] = newIndex[w.wallPairs.particle[c]];
    }
}

/// Old pairs sorted by key, as (key, history) for the merge join.
template <int D>
std::vector<std::pair<IndexPair, ContactHistory<D>>> sortedOldPairs(const PairList<D>& pl) {
    std::vector<std::pair<IndexPair, ContactHistory<D>>> old(pl.size());
    for (std::size_t c = 0; c < pl.size(); ++c) old[c] = {{pl.i[c], pl.j[c]}, pl.history[c]};
    std::sort(old.begin(), old.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    return old;
}

/// The pair list for `skin` [m], its history carried over from the old list by merge join and,
/// for the sleepers' contacts with frozen bodies, from the kept store (`frozenChanged`: a body
/// froze or woke since the last build; kept_contacts.hpp).
template <int D>
void buildPairs(WorldState<D>& w, Exec& exec, double skin, bool frozenChanged) {
    auto& ps = w.particles;
    const auto old = sortedOldPairs(w.pairs);
    std::vector<IndexPair> candidates;  // none of two frozen bodies
    if (w.frozen.frozenCount() > 0) {
        findDormantCandidatePairs(w.frozen, ps, skin, exec, candidates);
    } else {
        findCandidatePairs(ps, skin, exec, candidates);
    }
    // Intact bonds stay listed whatever their length (also between frozen bodies).
    std::vector<IndexPair> bonded;
    for (std::size_t b = 0; b < w.bonds.size(); ++b) {
        if (w.bonds.broken[b]) continue;
        const std::int32_t ia = ps.indexOf(w.bonds.a[b]);
        const std::int32_t ib = ps.indexOf(w.bonds.b[b]);
        bonded.emplace_back(std::min(ia, ib), std::max(ia, ib));
    }
    if (!bonded.empty()) {
        std::sort(bonded.begin(), bonded.end());
        std::vector<IndexPair> merged;
        std::set_union(candidates.begin(), candidates.end(), bonded.begin(), bonded.end(),
                       std::back_inserter(merged));
        candidates.swap(merged);
    }
    auto& pl = w.pairs;
    pl.resize(candidates.size());
    // The merge join; the old pairs of two frozen bodies not listed again and the new pairs go
    // to carryKeptContacts (the sleepers' contacts with frozen bodies).
    std::vector<DroppedPair<D>> dropped;
    std::vector<std::int32_t> fresh;
    auto drop = [&](const DroppedPair<D>& d) {
        if (ps.motion[d.first.first] == Motion::kFrozen &&
            ps.motion[d.first.second] == Motion::kFrozen)
            dropped.push_back(d);
    };
    std::size_t o = 0;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
        pl.i[c] = candidates[c].first;
        pl.j[c] = candidates[c].second;
        for (; o < old.size() && old[o].first < candidates[c]; ++o) drop(old[o]);
        if (o < old.size() && old[o].first == candidates[c]) {
            pl.history[c] = old[o++].second;
        } else {
            pl.history[c] = ContactHistory<D>::zero();
            fresh.push_back(static_cast<std::int32_t>(c));
        }
        pl.bond[c] = -1;
    }
    for (; o < old.size(); ++o) drop(old[o]);
    carryKeptContacts(w, dropped, fresh, frozenChanged);
    buildGatherTables(pl, ps.size());
    // Bonds find their pair slot.
    for (std::size_t b = 0; b < w.bonds.size(); ++b) {
        if (w.bonds.broken[b]) {
            w.bonds.pair[b] = -1;
            continue;
        }
        const std::int32_t ia = ps.indexOf(w.bonds.a[b]);
        const std::int32_t ib = ps.indexOf(w.bonds.b[b]);
        const std::int32_t c = pl.find(std::min(ia, ib), std::max(ia, ib));
        w.bonds.pair[b] = c;
        pl.bond[c] = static_cast<std::int32_t>(b);
    }
}

template <int D>
void buildWallPairs(WorldState<D>& w, double skin) {
    auto& ps = w.particles;
    auto& wp = w.wallPairs;
    std::vector<std::pair<IndexPair, ContactHistory<D>>> old(wp.size());
    for (std::size_t c = 0; c < wp.size(); ++c)
        old[c] = {{wp.particle[c], wp.wall[c]}, wp.history[c]};
    std::sort(old.begin(), old.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<IndexPair> found;
    if (w.frozen.frozenCount() > 0) {
        findDormantWallPairs(w.frozen, ps, w.walls, skin, found);
    } else {
        for (std::size_t p = 0; p < ps.size(); ++p) {
            for (std::size_t k = 0; k < w.walls.size(); ++k) {
                const auto& wall = w.walls.spec[k];
                const double dist = (ps.position[p] - wall.point).dot(wall.normal);
                if (dist < ps.radius[p] + skin) {
                    found.emplace_back(static_cast<std::int32_t>(p), static_cast<std::int32_t>(k));
                }
            }
        }
    }
    wp.resize(found.size());
    std::size_t o = 0;
    for (std::size_t c = 0; c < found.size(); ++c) {
        wp.particle[c] = found[c].first;
        wp.wall[c] = found[c].second;
        while (o < old.size() && old[o].first < found[c]) ++o;
        wp.history[c] = (o < old.size() && old[o].first == found[c]) ? old[o].second
                                                                     : ContactHistory<D>::zero();
    }
    buildWallGatherTable(wp, ps.size());
}

/// Force-free insertion: the contacts of the bodies added since the last build start from
/// their current overlap (ContactHistory::referenceOverlap), so that a body placed overlapping a
/// grain or a wall — a root node seeded inside a grain — pushes it only as it grows or moves.
template <int D>
void startInsertedContactsForceFree(WorldState<D>& w) {
    const auto& ps = w.particles;
    auto& pl = w.pairs;
    auto& wp = w.wallPairs;
    auto overlapOf = [&](std::int32_t i, std::int32_t j) {
        const double distance = (ps.position[j] - ps.position[i]).norm();
        return std::fmax(0.0, ps.radius[i] + ps.radius[j] - distance);
    };
    for (ParticleId id : w.insertedSinceBuild) {
        const std::int32_t p = ps.indexOf(id);
        for (std::int32_t c = pl.iBegin[p]; c < pl.iBegin[p + 1]; ++c) {
            pl.history[c].referenceOverlap = overlapOf(p, pl.j[c]);
        }
        for (std::int32_t m = pl.jBegin[p]; m < pl.jBegin[p + 1]; ++m) {
            const std::int32_t c = pl.jPairs[m];
            pl.history[c].referenceOverlap = overlapOf(pl.i[c], p);
        }
        for (std::int32_t c = wp.begin[p]; c < wp.begin[p + 1]; ++c) {
            const auto& wall = w.walls.spec[wp.wall[c]];
            const double dist = (ps.position[p] - wall.point).dot(wall.normal);
            wp.history[c].referenceOverlap = std::fmax(0.0, ps.radius[p] - dist);
        }
    }
    w.insertedSinceBuild.clear();
}

}  // namespace

template <int D>
void buildGatherTables(PairList<D>& pl, std::size_t particles) {
    const std::size_t n = particles;
    pl.iBegin.assign(n + 1, 0);
    pl.jBegin.assign(n + 1, 0);
    for (std::size_t c = 0; c < pl.size(); ++c) {
        ++pl.iBegin[pl.i[c] + 1];
        ++pl.jBegin[pl.j[c] + 1];
    }
    for (std::size_t p = 0; p < n; ++p) {
        pl.iBegin[p + 1] += pl.iBegin[p];
        pl.jBegin[p + 1] += pl.jBegin[p];
    }
    pl.jPairs.resize(pl.size());
    std::vector<std::int32_t> fill(pl.jBegin.begin(), pl.jBegin.end() - 1);
    for (std::size_t c = 0; c < pl.size(); ++c)
        pl.jPairs[fill[pl.j[c]]++] = static_cast<std::int32_t>(c);
}

template <int D>
void buildWallGatherTable(WallPairList<D>& wp, std::size_t particles) {
    wp.begin.assign(particles + 1, 0);
    for (std::size_t c = 0; c < wp.size(); ++c) ++wp.begin[wp.particle[c] + 1];
    for (std::size_t p = 0; p < particles; ++p) wp.begin[p + 1] += wp.begin[p];
}

template <int D>
void refreshActiveSet(WorldState<D>& w) {
    auto& ps = w.particles;
    const auto& pl = w.pairs;
    ActiveSet& set = w.active;
    set.runBegin.clear();
    set.offset.clear();
    const auto n = static_cast<std::int32_t>(ps.size());
    set.outsideMinRadius = std::numeric_limits<double>::infinity();
    auto& frozenMembers = w.frozen.frozenMembers;
    frozenMembers.clear();
    std::int32_t members = 0;
    bool inRun = false;
    for (std::int32_t p = 0; p < n; ++p) {
        const bool frozen = ps.motion[p] == Motion::kFrozen;
        const bool member = !frozen || pl.iBegin[p + 1] > pl.iBegin[p];
        if (member && !inRun) {
            set.runBegin.push_back(p);
            set.offset.push_back(members);
        }
        if (!member) {
            set.outsideMinRadius = std::min(set.outsideMinRadius, ps.radius[p]);
            ps.force[p] = Vec<D>::Zero();
            ps.torque[p] = zeroSpin<D>();
        } else if (frozen) {
            frozenMembers.push_back(p);
        }
        members += member;
        inRun = member;
    }
    set.offset.push_back(members);
}

namespace {

/// refreshActiveSet with the frozen grid kept since the last build, in O(live bodies + pairs):
/// the members are the live bodies and the frozen first bodies of pairs; the frozen bodies the
/// last build kept and this one leaves out get their force and torque zeroed (the others have
/// had 0 since they left). `outsideMinRadius` becomes the smallest frozen radius, at most the
/// smallest outside the set and at least the smallest of all, so the skin it gives is the same.
template <int D>
void refreshActiveSetKept(WorldState<D>& w) {
    auto& ps = w.particles;
    const auto& pl = w.pairs;
    auto& fg = w.frozen;
    std::vector<std::int32_t> frozenFirst;
    for (std::size_t c = 0; c < pl.size(); ++c) {
        const std::int32_t i = pl.i[c];
        if (ps.motion[i] == Motion::kFrozen && (frozenFirst.empty() || frozenFirst.back() != i))
            frozenFirst.push_back(i);
    }
    std::vector<std::int32_t> left;
    std::set_difference(fg.frozenMembers.begin(), fg.frozenMembers.end(), frozenFirst.begin(),
                        frozenFirst.end(), std::back_inserter(left));
    for (std::int32_t p : left) {
        ps.force[p] = Vec<D>::Zero();
        ps.torque[p] = zeroSpin<D>();
    }
    std::vector<std::int32_t> members;
    members.reserve(fg.live.size() + frozenFirst.size());
    std::merge(fg.live.begin(), fg.live.end(), frozenFirst.begin(), frozenFirst.end(),
               std::back_inserter(members));
    fg.frozenMembers.swap(frozenFirst);
    ActiveSet& set = w.active;
    set.runBegin.clear();
    set.offset.clear();
    for (std::size_t k = 0; k < members.size(); ++k) {
        if (k == 0 || members[k] != members[k - 1] + 1) {
            set.runBegin.push_back(members[k]);
            set.offset.push_back(static_cast<std::int32_t>(k));
        }
    }
    set.offset.push_back(static_cast<std::int32_t>(members.size()));
    set.outsideMinRadius = fg.minRadius;
}

}  // namespace

template <int D>
void rebuildNeighbors(WorldState<D>& w, Exec& exec) {
    // The frozen bodies' references are current when the grid was kept: they were set at a
    // build since which no frozen body changed (a change clears the grid's flag).
    const bool kept = refreshFrozenGrid(w.frozen, w.particles);
    const double skin = skinAtBuild(w);
    const bool cadence = w.settings.reorderEvery > 0 && w.rebuilds % w.settings.reorderEvery == 0;
    if (w.needReorder || cadence) {
        double rmax = 0.0;
        for (double r : w.particles.radius) rmax = std::max(rmax, r);
        reorder(w, 2.0 * rmax + skin);
        w.needReorder = false;
    }
    buildPairs(w, exec, skin, !kept);
    buildWallPairs(w, skin);
    startInsertedContactsForceFree(w);
    if (kept) {
        refreshActiveSetKept(w);
    } else {
        refreshActiveSet(w);
    }
    auto& ps = w.particles;
    if (kept) {
        for (std::int32_t p : w.frozen.live) {
            ps.referencePosition[p] = ps.position[p];
            ps.referenceRadius[p] = ps.radius[p];
        }
    } else {
        ps.referencePosition.assign(ps.position.begin(), ps.position.end());
        ps.referenceRadius.assign(ps.radius.begin(), ps.radius.end());
    }
    for (auto& d : w.walls.displacementSinceBuild) d.setZero();
    w.maxDisplacement = 0.0;
    w.needRebuild = false;
    ++w.rebuilds;
}

template bool neighborsStale<2>(const WorldState<2>&) noexcept;
template bool neighborsStale<3>(const WorldState<3>&) noexcept;
template void rebuildNeighbors<2>(WorldState<2>&, Exec&);
template void rebuildNeighbors<3>(WorldState<3>&, Exec&);
template void buildGatherTables<2>(PairList<2>&, std::size_t);
template void buildGatherTables<3>(PairList<3>&, std::size_t);
template void buildWallGatherTable<2>(WallPairList<2>&, std::size_t);
template void buildWallGatherTable<3>(WallPairList<3>&, std::size_t);
template void refreshActiveSet<2>(WorldState<2>&);
template void refreshActiveSet<3>(WorldState<3>&);
template double effectiveSkin<2>(const WorldState<2>&) noexcept;
template double effectiveSkin<3>(const WorldState<3>&) noexcept;

}  // namespace rhizo
