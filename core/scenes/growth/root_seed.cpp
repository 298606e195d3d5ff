#include "core/scenes/growth/root_seed.hpp"

#include <algorithm>

#include "core/observe/soil_metrics.hpp"

namespace rhizo {

namespace {

template <int D>
double clearance(const WorldState<D>& s, const AxisBox<D>& box, const Vec<D>& x) {
    double gap = std::min((x - box.lo).minCoeff(), (box.hi - x).minCoeff());
    const auto& ps = s.particles;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        gap = std::min(gap, (ps.position[k] - x).norm() - ps.radius[k]);
    }
    return gap;
}

}  // namespace

template <int D>
Vec<D> rootSeedNear(const World<D>& world, double diameter) {
    const auto& s = world.state();
    const AxisBox<D> box = wallBox(s);
    constexpr int kLateral = D == 2 ? 41 : 9, kDepth = 11;
    Vec<D> best = 0.5 * (box.lo + box.hi);
    double bestGap = -1e300;
    const int lateralPoints = D == 2 ? kLateral : kLateral * kLateral;
    for (int i = 0; i < lateralPoints; ++i) {
        for (int j = 0; j < kDepth; ++j) {
            Vec<D> x;
            int rest = i;
            for (int a = 0; a < D - 1; ++a) {
                const double f =
                    kSeedLateralStart + kSeedLateralSpan * (rest % kLateral) / (kLateral - 1.0);
                rest /= kLateral;
                x[a] = box.lo[a] + f * (box.hi[a] - box.lo[a]);
            }
            x[D - 1] =
                box.hi[D - 1] - diameter * (kSeedDepthTop + kSeedDepthSpan * j / (kDepth - 1.0));
            const double gap = clearance(s, box, x);
            if (gap > bestGap) {
                bestGap = gap;
                best = x;
            }
        }
    }
    return best;
}

template Vec<2> rootSeedNear<2>(const World<2>&, double);
template Vec<3> rootSeedNear<3>(const World<3>&, double);

}  // namespace rhizo
