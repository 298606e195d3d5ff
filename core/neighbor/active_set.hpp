#pragma once
/// The bodies the per-body passes visit (contact zeroing and i-side pairs, gather, integration):
/// every body that is not frozen, and every frozen body that is the first body of a listed pair
/// (the pair pass computes a pair from its first body's chunk). Frozen bodies outside the set
/// keep force and torque 0 and never move, so leaving them out changes no result; it spends
/// nothing on dormant soil (DESIGN: model no more than a scene needs).
///
/// Kept as maximal runs of dense indices so loops stay contiguous; a compact index c in
/// [0, count()) maps to the c-th member. Derived: rebuilt with the pair lists, never saved.
/// With nothing frozen it is the single run [0, n), and the passes chunk exactly as over [0, n).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace rhizo {

struct ActiveSet {
    std::vector<std::int32_t> runBegin;  ///< dense index of run r's first member
    std::vector<std::int32_t> offset;    ///< compact index of run r's first member; + count
    /// Smallest radius among the bodies outside the set [m] (∞ if none), or, when the build kept
    /// the frozen grid, the smallest frozen radius (no larger, and the minimum over all bodies it
    /// gives with the members' radii is the same); they cannot change it without a rebuild
    /// (World::setRadius on a frozen body marks the lists stale).
    double outsideMinRadius = std::numeric_limits<double>::infinity();

    std::size_t count() const noexcept {
        return offset.empty() ? 0 : static_cast<std::size_t>(offset.back());
    }

    /// Calls f(begin, end) over the dense index runs of compact indices [b, e), in order.
    template <class F>
    void forEachRun(std::size_t b, std::size_t e, const F& f) const {
        if (b >= e) return;
        // The run holding compact index b: the last r with offset[r] ≤ b.
        auto r = static_cast<std::size_t>(
            std::upper_bound(offset.begin(), offset.end() - 1, static_cast<std::int32_t>(b)) -
            offset.begin() - 1);
        for (; b < e; ++r) {
            const auto runEnd = static_cast<std::size_t>(offset[r + 1]);
            const std::size_t stop = std::min(e, runEnd);
            const auto first = static_cast<std::size_t>(runBegin[r]) + (b - offset[r]);
            f(first, first + (stop - b));
            b = stop;
        }
    }
};

}  // namespace rhizo
