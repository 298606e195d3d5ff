#pragma once
/// The persistent pair lists: every particle pair within the Verlet cutoff (Ri + Rj + skin) and
/// every particle–wall pair within R + skin, with contact history and per-pair force slots.
///
/// Pairs are sorted by (i, j) in current dense indices, i < j, so the contacts of particle i as
/// the first body are contiguous (`iBegin`); `jBegin`/`jPairs` is a CSR table of the pairs where
/// a particle is the second body, in pair order. The gather pass walks both in a fixed order,
/// which makes the force sums independent of the thread count. At a rebuild the old list is
/// mapped to the new indices, re-sorted, and its history carried over by a merge join.

#include <cstdint>

#include "core/base/column.hpp"
#include "core/contact/contact_history.hpp"
#include "core/math/vec.hpp"

namespace rhizo {

template <int D>
struct PairList {
    Column<std::int32_t> i;               ///< dense index of the first body (i < j)
    Column<std::int32_t> j;               ///< dense index of the second body
    Column<ContactHistory<D>> history;
    Column<std::int32_t> bond;            ///< intact bond of this pair, or −1
    Column<Vec<D>> forceOnJ;              ///< slot: force on j this step [N]
    Column<Spin<D>> torqueOnI;            ///< slot [N·m]
    Column<Spin<D>> torqueOnJ;            ///< slot [N·m]
    Column<std::int32_t> iBegin;          ///< size N+1: pairs with first body p are [iBegin[p], iBegin[p+1])
    Column<std::int32_t> jBegin;          ///< size N+1, offsets into jPairs
    Column<std::int32_t> jPairs;          ///< pair indices grouped by second body

    std::size_t size() const noexcept { return i.size(); }
    void resize(std::size_t n) {
        i.resize(n);
        j.resize(n);
        history.resize(n);
        bond.resize(n);
        forceOnJ.resize(n);
        torqueOnI.resize(n);
        torqueOnJ.resize(n);
    }
    /// Index of the pair (lo, hi) with lo < hi, or −1. Binary search within lo's run.
    std::int32_t find(std::int32_t lo, std::int32_t hi) const noexcept {
        std::int32_t first = iBegin[lo];
        std::int32_t last = iBegin[lo + 1];
        while (first < last) {
            const std::int32_t mid = first + (last - first) / 2;
            if (j[mid] < hi) {
                first = mid + 1;
            } else {
                last = mid;
            }
        }
        return (first < iBegin[lo + 1] && j[first] == hi) ? first : -1;
    }
};

template <int D>
struct WallPairList {
    Column<std::int32_t> particle;        ///< dense index, sorted, then by wall
    Column<std::int32_t> wall;            ///< wall index
    Column<ContactHistory<D>> history;
    Column<Vec<D>> forceOnWall;           ///< slot: force on the wall [N]
    Column<Spin<D>> torqueOnParticle;     ///< slot [N·m]
    Column<double> normalStiffness;       ///< slot: k_n while touching, else 0 [N/m] (servo)
    Column<std::int32_t> begin;           ///< size N+1: wall pairs of particle p

    std::size_t size() const noexcept { return particle.size(); }
    void resize(std::size_t n) {
        particle.resize(n);
        wall.resize(n);
        history.resize(n);
        forceOnWall.resize(n);
        torqueOnParticle.resize(n);
        normalStiffness.resize(n);
    }
};

}  // namespace rhizo
