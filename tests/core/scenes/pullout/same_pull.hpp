#pragma once
/// Bitwise equality of two pulls (thread counts, checkpoints): every sample of the series and
/// the result's scalars that a resumed or re-threaded pull must reproduce exactly.

#include <cstddef>

#include "core/scenes/pullout/pullout.hpp"

namespace rhizo::test {

template <int D>
bool samePull(const PulloutResult<D>& a, const PulloutResult<D>& b) {
    if (a.series.size() != b.series.size()) return false;
    for (std::size_t k = 0; k < a.series.size(); ++k) {
        const PulloutSample &p = a.series[k], &q = b.series[k];
        if (p.displacement != q.displacement || p.force != q.force || p.slip != q.slip ||
            p.brokenBonds != q.brokenBonds || p.shaftStress != q.shaftStress) {
            return false;
        }
    }
    return a.peakForce == b.peakForce && a.energy == b.energy && a.steps == b.steps &&
           a.rootShaftNormalStressAtPeak == b.rootShaftNormalStressAtPeak;
}

}  // namespace rhizo::test
