#include "core/scenes/specimen/specimen_generation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rhizo {

namespace {

/// E[d^D] for d uniform in [a, b]: the mean body volume is (π/4 or π/6) times it.
template <int D>
double meanPowerD(double a, double b) {
    if (b - a <= 1e-15 * b) return std::pow(a, D);
    return (std::pow(b, D + 1) - std::pow(a, D + 1)) / ((D + 1) * (b - a));
}

/// A uniform cell grid over the region, cell edge ≥ the largest diameter, holding the indices
/// of placed bodies.
template <int D>
struct PlacementGrid {
    AxisBox<D> region;
    double cell = 0.0;
    Eigen::Matrix<std::int64_t, D, 1> dims;
    std::vector<std::vector<std::int32_t>> cells;

    PlacementGrid(const AxisBox<D>& box, double cellSize) : region(box), cell(cellSize) {
        std::int64_t total = 1;
        for (int a = 0; a < D; ++a) {
            dims[a] = std::max<std::int64_t>(
                1, static_cast<std::int64_t>((box.hi[a] - box.lo[a]) / cellSize));
            total *= dims[a];
        }
        cells.resize(static_cast<std::size_t>(total));
    }
    Eigen::Matrix<std::int64_t, D, 1> coord(const Vec<D>& x) const {
        Eigen::Matrix<std::int64_t, D, 1> c;
        for (int a = 0; a < D; ++a) {
            const auto k = static_cast<std::int64_t>((x[a] - region.lo[a]) / cell);
            c[a] = std::clamp<std::int64_t>(k, 0, dims[a] - 1);
        }
        return c;
    }
    std::size_t flat(const Eigen::Matrix<std::int64_t, D, 1>& c) const {
        std::int64_t f = 0;
        for (int a = D - 1; a >= 0; --a) f = f * dims[a] + c[a];
        return static_cast<std::size_t>(f);
    }
    /// Calls fn(index) for the bodies in the 3^D cells around x.
    template <class Fn>
    bool anyNear(const Vec<D>& x, const Fn& fn) const {
        const auto c = coord(x);
        Eigen::Matrix<std::int64_t, D, 1> lo, hi, k;
        for (int a = 0; a < D; ++a) {
            lo[a] = std::max<std::int64_t>(0, c[a] - 1);
            hi[a] = std::min<std::int64_t>(dims[a] - 1, c[a] + 1);
        }
        k = lo;
        while (true) {
            for (std::int32_t idx : cells[flat(k)]) {
                if (fn(idx)) return true;
            }
            int a = 0;
            while (a < D && ++k[a] > hi[a]) {
                k[a] = lo[a];
                ++a;
            }
            if (a == D) return false;
        }
    }
};

}  // namespace

template <int D>
std::vector<double> drawRadii(const SizeDistribution& sizes, double solidVolume,
                              std::size_t maxCount, Rng& rng) {
    std::vector<SieveFraction> fractions = sizes.fractions;
    if (fractions.empty()) fractions.push_back({sizes.minDiameter, sizes.maxDiameter, 1.0});
    // Number probability of a fraction ∝ its mass share / its mean body volume.
    std::vector<double> cumulative;
    double sum = 0.0;
    for (const SieveFraction& f : fractions) {
        sum += f.massFraction / meanPowerD<D>(f.minDiameter, f.maxDiameter);
        cumulative.push_back(sum);
    }
    std::vector<double> radii;
    double volume = 0.0;
    while (volume < solidVolume) {
        if (radii.size() >= maxCount) return {};
        const double u = rng.uniform() * sum;
        const auto pick = static_cast<std::size_t>(
            std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
        const SieveFraction& f = fractions[std::min(pick, fractions.size() - 1)];
        const double r = 0.5 * rng.uniform(f.minDiameter, f.maxDiameter);
        radii.push_back(r);
        volume += bodyVolume<D>(r);
    }
    const double scale = std::pow(solidVolume / volume, 1.0 / D);
    for (double& r : radii) r *= scale;
    return radii;
}

template <int D>
Result<std::vector<Vec<D>>> placeWithoutOverlap(const std::vector<double>& radii, double scale,
                                                const AxisBox<D>& region, Rng& rng, int attempts) {
    std::vector<std::int32_t> order(radii.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::int32_t a, std::int32_t b) { return radii[a] > radii[b]; });
    const double rmax = radii.empty() ? 0.0 : radii[order.front()] * scale;
    PlacementGrid<D> grid(region, 2.0 * rmax);
    std::vector<Vec<D>> positions(radii.size(), Vec<D>::Zero());
    for (std::int32_t k : order) {
        const double r = radii[k] * scale;
        bool placed = false;
        for (int t = 0; t < attempts && !placed; ++t) {
            Vec<D> x;
            for (int a = 0; a < D; ++a) {
                x[a] = rng.uniform(region.lo[a] + r, std::fmax(region.lo[a] + r, region.hi[a] - r));
            }
            const bool blocked = grid.anyNear(x, [&](std::int32_t other) {
                const double touch = r + radii[other] * scale;
                return (positions[other] - x).squaredNorm() < touch * touch;
            });
            if (!blocked) {
                positions[k] = x;
                grid.cells[grid.flat(grid.coord(x))].push_back(k);
                placed = true;
            }
        }
        if (!placed) {
            return failedPrecondition("no free spot for a body of radius " + std::to_string(r) +
                                      " m after " + std::to_string(attempts) + " random tries");
        }
    }
    return positions;
}

template std::vector<double> drawRadii<2>(const SizeDistribution&, double, std::size_t, Rng&);
template std::vector<double> drawRadii<3>(const SizeDistribution&, double, std::size_t, Rng&);
template Result<std::vector<Vec2>> placeWithoutOverlap<2>(const std::vector<double>&, double,
                                                          const AxisBox<2>&, Rng&, int);
template Result<std::vector<Vec3>> placeWithoutOverlap<3>(const std::vector<double>&, double,
                                                          const AxisBox<3>&, Rng&, int);

}  // namespace rhizo
