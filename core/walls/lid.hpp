#pragma once
/// The lid of a box: the wall that closes it from above, i.e. the first wall whose inward normal
/// is exactly −e_{D−1} (gravity acts along −axis D−1). A specimen's box (boxWalls) has it last,
/// but worlds rebuilt by scenes (the shear box) or written by hand need not: every scene and
/// runner finds the lid here, by its normal, never by its index.

#include <cmath>
#include <cstddef>
#include <optional>

#include "core/math/vec.hpp"
#include "core/walls/wall.hpp"

namespace rhizo {

/// Index of the lid in `walls`, or nullopt when no wall faces down.
template <int D>
std::optional<std::size_t> lidWall(const WallStore<D>& walls) noexcept {
    for (std::size_t w = 0; w < walls.spec.size(); ++w) {
        if (walls.spec[w].normal == -Vec<D>::Unit(D - 1)) return w;
    }
    return std::nullopt;
}

/// Horizontal cross-section of the box [lo, hi] the lid presses on [m²] (2D: m per m, t = 1 m).
template <int D>
double lidArea(const Vec<D>& lo, const Vec<D>& hi) noexcept {
    double area = 1.0;
    for (int a = 0; a < D - 1; ++a) area *= hi[a] - lo[a];
    return area;
}

/// Stress the lid carries [Pa]: the magnitude of the vertical force the particles exert on it
/// (WallStore::force, read after a step) over the box's cross-section lidArea(lo, hi); 0 when
/// there is no lid.
template <int D>
double lidStress(const WallStore<D>& walls, const Vec<D>& lo, const Vec<D>& hi) noexcept {
    const std::optional<std::size_t> lid = lidWall(walls);
    if (!lid || *lid >= walls.force.size()) return 0.0;
    return std::fabs(walls.force[*lid][D - 1]) / lidArea<D>(lo, hi);
}

}  // namespace rhizo
