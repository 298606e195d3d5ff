#include "core/neighbor/frozen_grid.hpp"

#include <algorithm>
#include <cmath>

namespace rhizo {

namespace {

bool isFrozen(Motion m) noexcept { return m == Motion::kFrozen; }

/// Builds `fg` from scratch over every body of `ps`.
template <int D>
void buildFrozenGrid(FrozenGrid<D>& fg, const ParticleStore<D>& ps) {
    const auto n = static_cast<std::int32_t>(ps.size());
    fg = FrozenGrid<D>{};
    fg.largeAbove = n > 0 ? kLargeRatio * medianRadius(ps.radius) : 0.0;
    std::vector<std::int32_t> small;
    for (std::int32_t p = 0; p < n; ++p) {
        if (!isFrozen(ps.motion[p])) {
            fg.live.push_back(p);
            continue;
        }
        fg.minRadius = std::min(fg.minRadius, ps.radius[p]);
        if (ps.radius[p] > fg.largeAbove) {
            fg.large.push_back(p);
        } else {
            small.push_back(p);
            fg.maxSmallRadius = std::max(fg.maxSmallRadius, ps.radius[p]);
        }
    }
    // Any cell size finds the same pairs; this one suits the usual skin (half a radius).
    if (!small.empty()) fg.grid = layGrid(ps, small, 2.5 * fg.maxSmallRadius);
    fg.bodies = ps.size();
    fg.valid = true;
}

/// Appends the pairs of live small body i: with the live small bodies after it (`live`, whose
/// largest radius is `maxLive`), and with the frozen small ones.
template <int D>
void smallPairs(const FrozenGrid<D>& fg, const CellGrid<D>& live, double maxLive,
                const ParticleStore<D>& ps, double skin, std::int32_t i,
                std::vector<IndexPair>& buf) {
    const Vec<D>& x = ps.position[i];
    forEachNear(live, x, ps.radius[i] + maxLive + skin, [&](std::int32_t j) {
        if (j > i && within(ps, i, j, skin)) buf.emplace_back(i, j);
    });
    if (fg.grid.items.empty()) return;
    forEachNear(fg.grid, x, ps.radius[i] + fg.maxSmallRadius + skin, [&](std::int32_t j) {
        if (within(ps, i, j, skin)) buf.emplace_back(std::min(i, j), std::max(i, j));
    });
}

/// Appends the pairs with a large body: a live large body with every small body and with the
/// other large ones (live after it, or frozen); a frozen large body with the live small ones.
template <int D>
void largePairs(const FrozenGrid<D>& fg, const CellGrid<D>& live, double maxLive,
                const std::vector<std::int32_t>& liveLarge, const ParticleStore<D>& ps, double skin,
                std::vector<IndexPair>& out) {
    auto add = [&](std::int32_t a, std::int32_t b) {
        if (within(ps, a, b, skin)) out.emplace_back(std::min(a, b), std::max(a, b));
    };
    for (std::size_t k = 0; k < liveLarge.size(); ++k) {
        const std::int32_t L = liveLarge[k];
        const Vec<D>& x = ps.position[L];
        forEachNear(live, x, ps.radius[L] + maxLive + skin, [&](std::int32_t s) { add(L, s); });
        if (!fg.grid.items.empty()) {
            forEachNear(fg.grid, x, ps.radius[L] + fg.maxSmallRadius + skin,
                        [&](std::int32_t s) { add(L, s); });
        }
        for (std::size_t m = k + 1; m < liveLarge.size(); ++m) add(L, liveLarge[m]);
        for (std::int32_t F : fg.large) add(L, F);
    }
    for (std::int32_t F : fg.large) {
        forEachNear(live, ps.position[F], ps.radius[F] + maxLive + skin,
                    [&](std::int32_t s) { add(F, s); });
    }
}

/// The frozen bodies whose gap to `wall` is below `reach` [m], ascending.
template <int D>
FrozenNearWall<D> frozenNear(const ParticleStore<D>& ps, const WallSpec<D>& wall, double reach) {
    FrozenNearWall<D> near{wall.point, wall.normal, reach, {}};
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (!isFrozen(ps.motion[p])) continue;
        const double gap = (ps.position[p] - wall.point).dot(wall.normal) - ps.radius[p];
        if (gap < reach) near.bodies.push_back(static_cast<std::int32_t>(p));
    }
    return near;
}

/// True when the frozen pairs of `wall` for `skin` are all among `near`'s bodies: the wall kept
/// its normal and moved less than half the spare reach (the other half covers rounding).
template <int D>
bool stillCovers(const FrozenNearWall<D>& near, const WallSpec<D>& wall, double skin) {
    if (near.reach < 0.0 || near.normal != wall.normal) return false;
    return (wall.point - near.point).norm() < 0.5 * (near.reach - skin);
}

}  // namespace

template <int D>
bool refreshFrozenGrid(FrozenGrid<D>& fg, const ParticleStore<D>& ps) {
    if (fg.valid) {
        for (std::size_t p = fg.bodies; p < ps.size(); ++p) {
            if (isFrozen(ps.motion[p])) fg.valid = false;
        }
    }
    if (!fg.valid) {
        buildFrozenGrid(fg, ps);
        return false;
    }
    for (std::size_t p = fg.bodies; p < ps.size(); ++p) {
        fg.live.push_back(static_cast<std::int32_t>(p));
    }
    fg.bodies = ps.size();
    return true;
}

template <int D>
void remapFrozenGrid(FrozenGrid<D>& fg, const std::vector<std::int32_t>& newIndex) {
    auto remap = [&](std::vector<std::int32_t>& v, bool sort) {
        for (auto& p : v) p = newIndex[p];
        if (sort) std::sort(v.begin(), v.end());
    };
    remap(fg.grid.items, false);  // order within a cell does not matter (pairs are sorted)
    remap(fg.large, true);
    remap(fg.live, true);
    for (auto& near : fg.walls) remap(near.bodies, true);
    remap(fg.frozenMembers, true);
}

template <int D>
void findDormantCandidatePairs(const FrozenGrid<D>& fg, const ParticleStore<D>& ps, double skin,
                               Exec& exec, std::vector<IndexPair>& out) {
    out.clear();
    std::vector<std::int32_t> small, large;
    double maxSmall = 0.0;
    for (std::int32_t p : fg.live) {
        if (ps.radius[p] > fg.largeAbove) {
            large.push_back(p);
        } else {
            small.push_back(p);
            maxSmall = std::max(maxSmall, ps.radius[p]);
        }
    }
    const CellGrid<D> live = layGrid(ps, small, 2.0 * maxSmall + skin);
    // Live small bodies, in fixed chunks (the order does not matter: the list is sorted).
    constexpr std::size_t kChunk = 512;
    const std::size_t chunks = (small.size() + kChunk - 1) / kChunk;
    std::vector<std::vector<IndexPair>> found(chunks + 1);
    exec.forRange(chunks, 1, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c) {
            const std::size_t end = std::min(small.size(), (c + 1) * kChunk);
            for (std::size_t k = c * kChunk; k < end; ++k)
                smallPairs(fg, live, maxSmall, ps, skin, small[k], found[c]);
        }
    });
    largePairs(fg, live, maxSmall, large, ps, skin, found[chunks]);
    std::size_t total = 0;
    for (const auto& f : found) total += f.size();
    out.reserve(total);
    for (const auto& f : found) out.insert(out.end(), f.begin(), f.end());
    std::sort(out.begin(), out.end());
}

template <int D>
void findDormantWallPairs(FrozenGrid<D>& fg, const ParticleStore<D>& ps, const WallStore<D>& walls,
                          double skin, std::vector<IndexPair>& out) {
    out.clear();
    fg.walls.resize(walls.size());
    auto test = [&](std::int32_t p, std::size_t k) {
        const auto& wall = walls.spec[k];
        const double dist = (ps.position[p] - wall.point).dot(wall.normal);
        if (dist < ps.radius[p] + skin) out.emplace_back(p, static_cast<std::int32_t>(k));
    };
    for (std::int32_t p : fg.live) {
        for (std::size_t k = 0; k < walls.size(); ++k) test(p, k);
    }
    for (std::size_t k = 0; k < walls.size(); ++k) {
        if (!stillCovers(fg.walls[k], walls.spec[k], skin)) {
            // Room for the wall to move by a few grain radii before the lists are found again.
            const double reach = skin + 4.0 * std::max(fg.maxSmallRadius, skin);
            fg.walls[k] = frozenNear(ps, walls.spec[k], reach);
        }
        for (std::int32_t p : fg.walls[k].bodies) test(p, k);
    }
    std::sort(out.begin(), out.end());
}

template bool refreshFrozenGrid<2>(FrozenGrid<2>&, const ParticleStore<2>&);
template bool refreshFrozenGrid<3>(FrozenGrid<3>&, const ParticleStore<3>&);
template void remapFrozenGrid<2>(FrozenGrid<2>&, const std::vector<std::int32_t>&);
template void remapFrozenGrid<3>(FrozenGrid<3>&, const std::vector<std::int32_t>&);
template void findDormantCandidatePairs<2>(const FrozenGrid<2>&, const ParticleStore<2>&, double,
                                           Exec&, std::vector<IndexPair>&);
template void findDormantCandidatePairs<3>(const FrozenGrid<3>&, const ParticleStore<3>&, double,
                                           Exec&, std::vector<IndexPair>&);
template void findDormantWallPairs<2>(FrozenGrid<2>&, const ParticleStore<2>&, const WallStore<2>&,
                                      double, std::vector<IndexPair>&);
template void findDormantWallPairs<3>(FrozenGrid<3>&, const ParticleStore<3>&, const WallStore<3>&,
                                      double, std::vector<IndexPair>&);

}  // namespace rhizo
