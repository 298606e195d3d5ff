#pragma once
/// A uniform cell grid (linked cells) over a set of bodies, the neighbour build's building block
/// (neighbor_grid.cpp, and the frozen bodies' grid kept between builds, frozen_grid.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/particles/particle_store.hpp"

namespace rhizo {

template <int D>
struct CellGrid {
    Vec<D> lo = Vec<D>::Zero();          ///< the lowest corner [m]
    double cell = 1.0;                   ///< cell edge [m]
    std::array<std::int64_t, D> dims{};  ///< cells per axis
    std::vector<std::int32_t> start;     ///< ncells + 1 offsets into items
    std::vector<std::int32_t> items;     ///< particle indices by cell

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
CellGrid<D> layGrid(const ParticleStore<D>& ps, const std::vector<std::int32_t>& members,
                    double cellSize) {
    CellGrid<D> g;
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
void forEachNear(const CellGrid<D>& g, const Vec<D>& x, double reach, const F& f) {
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

/// The median of `radius` [m] (the upper one for an even count).
inline double medianRadius(const Column<double>& radius) {
    std::vector<double> r(radius.begin(), radius.end());
    auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
    std::nth_element(r.begin(), mid, r.end());
    return *mid;
}

}  // namespace rhizo
