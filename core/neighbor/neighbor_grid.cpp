#include "core/neighbor/neighbor_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace rhizo {

namespace {

template <int D>
struct Grid {
    Vec<D> lo;
    double cell = 1.0;
    std::array<std::int64_t, D> dims{};
    std::vector<std::int32_t> start;  // ncells + 1
    std::vector<std::int32_t> items;  // particle indices by cell

    std::int64_t coord(double x, int axis) const {
        const auto c = static_cast<std::int64_t>(std::floor((x - lo[axis]) / cell));
        return std::clamp<std::int64_t>(c, 0, dims[axis] - 1);
    }
    std::int64_t key(const std::array<std::int64_t, D>& c) const {
        std::int64_t k = c[D - 1];
        for (int a = D - 2; a >= 0; --a) k = k * dims[a] + c[a];
        return k;
    }
    std::int64_t keyOf(const Vec<D>& x) const {
        std::array<std::int64_t, D> c;
        for (int a = 0; a < D; ++a) c[a] = coord(x[a], a);
        return key(c);
    }
    std::int64_t cellCount() const {
        std::int64_t n = 1;
        for (auto d : dims) n *= d;
        return n;
    }
};

/// Lays a grid over `members` with cells of at least `cellSize`, at most ~2N + 64 cells.
template <int D>
Grid<D> layGrid(const ParticleStore<D>& ps, const std::vector<std::int32_t>& members,
                double cellSize) {
    Grid<D> g;
    Vec<D> lo = Vec<D>::Constant(0.0);
    Vec<D> hi = Vec<D>::Constant(0.0);
    if (!members.empty()) {
        lo = hi = ps.position[members[0]];
        for (auto p : members) {
            lo = lo.cwiseMin(ps.position[p]);
            hi = hi.cwiseMax(ps.position[p]);
        }
    }
    const double maxCells = 2.0 * static_cast<double>(members.size()) + 64.0;
    double cell = cellSize;
    for (;;) {
        double count = 1.0;
        for (int a = 0; a < D; ++a) count *= std::floor((hi[a] - lo[a]) / cell) + 1.0;
        if (count <= maxCells) break;
        cell *= 1.5;
    }
    g.lo = lo;
    g.cell = cell;
    for (int a = 0; a < D; ++a) {
        g.dims[a] = static_cast<std::int64_t>(std::floor((hi[a] - lo[a]) / cell)) + 1;
    }
    const std::int64_t n = g.cellCount();
    g.start.assign(static_cast<std::size_t>(n + 1), 0);
    std::vector<std::int64_t> keys(members.size());
    for (std::size_t k = 0; k < members.size(); ++k) {
        keys[k] = g.keyOf(ps.position[members[k]]);
        ++g.start[keys[k] + 1];
    }
    for (std::int64_t c = 0; c < n; ++c) g.start[c + 1] += g.start[c];
    g.items.resize(members.size());
    std::vector<std::int32_t> fill(g.start.begin(), g.start.end() - 1);
    for (std::size_t k = 0; k < members.size(); ++k) g.items[fill[keys[k]]++] = members[k];
    return g;
}

/// Calls f(j) for every binned particle in the cells overlapping [x − reach, x + reach].
template <int D, class F>
void forEachNear(const Grid<D>& g, const Vec<D>& x, double reach, const F& f) {
    std::array<std::int64_t, D> lo, hi, c;
    for (int a = 0; a < D; ++a) {
        lo[a] = g.coord(x[a] - reach, a);
        hi[a] = g.coord(x[a] + reach, a);
    }
    c = lo;
    for (;;) {
        const std::int64_t k = g.key(c);
        for (std::int32_t s = g.start[k]; s < g.start[k + 1]; ++s) f(g.items[s]);
        int a = 0;
        while (a < D && ++c[a] > hi[a]) {
            c[a] = lo[a];
            ++a;
        }
        if (a == D) break;
    }
}

template <int D>
bool within(const ParticleStore<D>& ps, std::int32_t i, std::int32_t j, double skin) {
    const double cut = ps.radius[i] + ps.radius[j] + skin;
    return (ps.position[j] - ps.position[i]).squaredNorm() < cut * cut;
}

double medianRadius(const Column<double>& radius) {
    std::vector<double> r(radius.begin(), radius.end());
    auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
    std::nth_element(r.begin(), mid, r.end());
    return *mid;
}

}  // namespace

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
    const Grid<D> grid = layGrid(ps, small, 2.0 * maxSmall + skin);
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
    const Grid<D> grid = layGrid(ps, all, cellSize);
    return grid.items;  // counting sort by cell, stable in index order
}

template void findCandidatePairs<2>(const ParticleStore<2>&, double, Exec&,
                                    std::vector<IndexPair>&);
template void findCandidatePairs<3>(const ParticleStore<3>&, double, Exec&,
                                    std::vector<IndexPair>&);
template std::vector<std::int32_t> spatialOrder<2>(const ParticleStore<2>&, double);
template std::vector<std::int32_t> spatialOrder<3>(const ParticleStore<3>&, double);

}  // namespace rhizo
