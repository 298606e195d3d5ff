#include "core/neighbor/neighbor_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/neighbor/cell_grid.hpp"

namespace rhizo {

template <int D>
void findCandidatePairs(const ParticleStore<D>& ps, double skin, Exec& exec,
                        std::vector<IndexPair>& out) {
    out.clear();
    const auto n = static_cast<std::int32_t>(ps.size());
    if (n < 2) return;
    const double largeAbove = kLargeRatio * medianRadius(ps.radius);
    std::vector<std::int32_t> small, large;
    std::vector<std::uint8_t> isSmall(static_cast<std::size_t>(n), 0);
    double maxSmall = 0.0;
    for (std::int32_t p = 0; p < n; ++p) {
        if (ps.radius[p] > largeAbove) {
            large.push_back(p);
        } else {
            small.push_back(p);
            isSmall[p] = 1;
            maxSmall = std::max(maxSmall, ps.radius[p]);
        }
    }
    const CellGrid<D> grid = layGrid(ps, small, 2.0 * maxSmall + skin);
    const Motion* const motion = ps.motion.data();
    auto frozen = [motion](std::int32_t p) { return motion[p] == Motion::kFrozen; };
    const bool anyFrozen = std::any_of(ps.motion.begin(), ps.motion.end(),
                                       [](Motion m) { return m == Motion::kFrozen; });

    // Small–small pairs, in fixed chunks of first bodies.
    constexpr std::int32_t kChunk = 512;
    const std::int32_t chunks = (n + kChunk - 1) / kChunk;
    std::vector<std::vector<IndexPair>> found(static_cast<std::size_t>(chunks));
    exec.forRange(static_cast<std::size_t>(chunks), 1, [&](std::size_t c0, std::size_t c1) {
        for (std::size_t c = c0; c < c1; ++c) {
            auto& buf = found[c];
            const std::int32_t end =
                std::min<std::int32_t>(n, (static_cast<std::int32_t>(c) + 1) * kChunk);
            for (std::int32_t i = static_cast<std::int32_t>(c) * kChunk; i < end; ++i) {
                if (!isSmall[i] || frozen(i)) continue;  // a frozen body's free neighbours list it
                const std::size_t first = buf.size();
                forEachNear(grid, ps.position[i], grid.cell * 0.999999, [&](std::int32_t j) {
                    if ((j > i || frozen(j)) && within(ps, i, j, skin)) {
                        buf.emplace_back(std::min(i, j), std::max(i, j));
                    }
                });
                std::sort(buf.begin() + static_cast<std::ptrdiff_t>(first), buf.end());
            }
        }
    });
    std::size_t total = 0;
    for (auto& f : found) total += f.size();
    out.reserve(total);
    for (auto& f : found) out.insert(out.end(), f.begin(), f.end());
    if (anyFrozen) std::sort(out.begin(), out.end());  // (frozen j < free i) pairs came from i
    if (large.empty()) return;

    // Pairs with a large body: each large body queries the grid; large–large by brute force.
    std::vector<IndexPair> extra;
    for (std::size_t a = 0; a < large.size(); ++a) {
        const std::int32_t L = large[a];
        forEachNear(grid, ps.position[L], ps.radius[L] + maxSmall + skin, [&](std::int32_t s) {
            if (!(frozen(L) && frozen(s)) && within(ps, L, s, skin))
                extra.emplace_back(std::min(L, s), std::max(L, s));
        });
        for (std::size_t b = a + 1; b < large.size(); ++b) {
            const std::int32_t M = large[b];
            if (!(frozen(L) && frozen(M)) && within(ps, L, M, skin))
                extra.emplace_back(std::min(L, M), std::max(L, M));
        }
    }
    std::sort(extra.begin(), extra.end());
    std::vector<IndexPair> merged;
    merged.reserve(out.size() + extra.size());
    std::merge(out.begin(), out.end(), extra.begin(), extra.end(), std::back_inserter(merged));
    out.swap(merged);
}

template <int D>
std::vector<std::int32_t> spatialOrder(const ParticleStore<D>& ps, double cellSize) {
    const auto n = static_cast<std::int32_t>(ps.size());
    std::vector<std::int32_t> all(static_cast<std::size_t>(n));
    for (std::int32_t p = 0; p < n; ++p) all[p] = p;
    const CellGrid<D> grid = layGrid(ps, all, cellSize);
    return grid.items;  // counting sort by cell, stable in index order
}

template void findCandidatePairs<2>(const ParticleStore<2>&, double, Exec&,
                                    std::vector<IndexPair>&);
template void findCandidatePairs<3>(const ParticleStore<3>&, double, Exec&,
                                    std::vector<IndexPair>&);
template std::vector<std::int32_t> spatialOrder<2>(const ParticleStore<2>&, double);
template std::vector<std::int32_t> spatialOrder<3>(const ParticleStore<3>&, double);

}  // namespace rhizo
