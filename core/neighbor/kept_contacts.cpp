#include "core/neighbor/kept_contacts.hpp"

#include <algorithm>

namespace rhizo {

namespace {

using IdPair = std::pair<ParticleId, ParticleId>;

template <int D>
bool isZero(const ContactHistory<D>& h) noexcept {
    bool zero = h.referenceOverlap == 0.0 && spinNorm2(h.rollingMoment) == 0.0;
    if constexpr (D == 2) {
        zero = zero && h.shearForce == 0.0;
    } else {
        zero = zero && h.shearForce.squaredNorm() == 0.0;
    }
    return zero;
}

template <int D>
bool asleep(const WorldState<D>& w, std::int32_t p) noexcept {
    const auto id = static_cast<std::size_t>(w.particles.id[p]);
    return id < w.sleep.asleep.size() && w.sleep.asleep[id] != 0;
}

/// The pair (i, j) of dense indices as stable ids, lower first, and whether that swaps it.
template <int D>
std::pair<IdPair, bool> idKey(const ParticleStore<D>& ps, std::int32_t i, std::int32_t j) {
    const ParticleId a = ps.id[i], b = ps.id[j];
    return a < b ? std::pair{IdPair{a, b}, false} : std::pair{IdPair{b, a}, true};
}

/// The kept pair of `key`, or −1 (binary search: the store is sorted by (a, b)).
template <int D>
std::int64_t findKept(const KeptContacts<D>& kept, const IdPair& key) {
    std::size_t first = 0, last = kept.size();
    while (first < last) {
        const std::size_t mid = first + (last - first) / 2;
        if (IdPair{kept.a[mid], kept.b[mid]} < key) {
            first = mid + 1;
        } else {
            last = mid;
        }
    }
    const bool found = first < kept.size() && IdPair{kept.a[first], kept.b[first]} == key;
    return found ? static_cast<std::int64_t>(first) : -1;
}

/// Gives the fresh slots their kept histories; returns the store's slots given back.
template <int D>
std::vector<std::uint8_t> giveBack(WorldState<D>& w, const std::vector<std::int32_t>& fresh) {
    const auto& kept = w.sleep.kept;
    std::vector<std::uint8_t> used(kept.size(), 0);
    if (kept.size() == 0) return used;
    auto& pl = w.pairs;
    for (std::int32_t c : fresh) {
        const auto [key, swapped] = idKey(w.particles, pl.i[c], pl.j[c]);
        const std::int64_t k = findKept(kept, key);
        if (k < 0) continue;
        const ContactHistory<D>& h = kept.history[static_cast<std::size_t>(k)];
        pl.history[c] = swapped ? h.swapped() : h;
        used[static_cast<std::size_t>(k)] = 1;
    }
    return used;
}

/// The dropped pairs to keep, sorted by their ids.
template <int D>
std::vector<std::pair<IdPair, ContactHistory<D>>> toKeep(
    const WorldState<D>& w, const std::vector<DroppedPair<D>>& dropped) {
    const auto& ps = w.particles;
    std::vector<std::pair<IdPair, ContactHistory<D>>> out;
    for (const auto& [pair, h] : dropped) {
        const auto [i, j] = pair;
        const bool frozen = ps.motion[i] == Motion::kFrozen && ps.motion[j] == Motion::kFrozen;
        if (!frozen || isZero(h) || !(asleep(w, i) || asleep(w, j))) continue;
        const auto [key, swapped] = idKey(ps, i, j);
        out.emplace_back(key, swapped ? h.swapped() : h);
    }
    std::sort(out.begin(), out.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    return out;
}

}  // namespace

template <int D>
void carryKeptContacts(WorldState<D>& w, const std::vector<DroppedPair<D>>& dropped,
                       const std::vector<std::int32_t>& fresh, bool frozenChanged) {
    const std::vector<std::uint8_t> used = giveBack(w, fresh);
    const auto added = toKeep(w, dropped);
    const bool anyUsed = std::find(used.begin(), used.end(), 1) != used.end();
    if (added.empty() && !anyUsed && !frozenChanged) return;
    const auto& ps = w.particles;
    auto stays = [&](std::size_t k, const KeptContacts<D>& kept) {
        if (used[k]) return false;
        if (!frozenChanged) return true;
        const std::int32_t i = ps.indexOf(kept.a[k]);
        const std::int32_t j = ps.indexOf(kept.b[k]);
        return i >= 0 && j >= 0 && ps.motion[i] == Motion::kFrozen &&
               ps.motion[j] == Motion::kFrozen;
    };
    // Merge the kept pairs that stay with the added ones (both sorted; an added pair replaces a
    // kept one of the same ids, which the invariant rules out).
    const KeptContacts<D> old = std::move(w.sleep.kept);
    KeptContacts<D> next;
    auto push = [&](const IdPair& key, const ContactHistory<D>& h) {
        next.a.push_back(key.first);
        next.b.push_back(key.second);
        next.history.push_back(h);
    };
    std::size_t n = 0;
    for (std::size_t k = 0; k < old.size(); ++k) {
        const IdPair key{old.a[k], old.b[k]};
        for (; n < added.size() && added[n].first < key; ++n) push(added[n].first, added[n].second);
        if (n < added.size() && added[n].first == key) continue;
        if (stays(k, old)) push(key, old.history[k]);
    }
    for (; n < added.size(); ++n) push(added[n].first, added[n].second);
    w.sleep.kept = std::move(next);
}

template void carryKeptContacts<2>(WorldState<2>&, const std::vector<DroppedPair<2>>&,
                                   const std::vector<std::int32_t>&, bool);
template void carryKeptContacts<3>(WorldState<3>&, const std::vector<DroppedPair<3>>&,
                                   const std::vector<std::int32_t>&, bool);

}  // namespace rhizo
