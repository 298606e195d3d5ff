#pragma once
/// The sleepers' contacts across neighbour builds (issue 17 §3). A frozen body pairs only with
/// live ones, so a contact between a sleeper and another frozen body (a sleeper, dormant soil)
/// leaves the lists when both are frozen. Its two bodies do not move while they are, so the
/// contact does not change: the build keeps its history (tangential spring, rolling moment,
/// reference overlap) in SleepState::kept, keyed by the two stable ids, and gives it back
/// unchanged when the pair is listed again because one of them woke. Without it a grain that
/// sleeps and wakes would find its springs at zero each time and lose its frictional support.
///
/// Only pairs with a sleeper are kept (dormant soil alone behaves as before: a world that never
/// sleeps is unchanged bit for bit), and only histories other than zero (a zero one is what a
/// new pair starts with). Serial, in sorted order: the same at any thread count.
///
/// Invariant after every build: both bodies of every kept pair are frozen. A build with the
/// frozen grid kept (no body froze or woke since the last one) finds nothing to give back and
/// nothing stale, so it skips the pass over the store and stays O(live bodies).

#include <cstdint>
#include <utility>
#include <vector>

#include "core/neighbor/neighbor_grid.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

/// An old pair the build did not list again: its key in the new dense indices, its history.
template <int D>
using DroppedPair = std::pair<IndexPair, ContactHistory<D>>;

/// Carries the kept histories across the build that has just filled w.pairs (its i, j and
/// history columns; the gather tables need not be built): gives back the kept history of each
/// slot in `fresh` (new pairs, history zero) whose ids are kept, and takes it out of the store;
/// keeps each pair of `dropped` whose two bodies are frozen, one of them asleep, and whose
/// history is not zero; when `frozenChanged` (a body froze or woke since the last build), drops
/// the kept pairs with a live body that the build did not list (out of reach: no contact).
template <int D>
void carryKeptContacts(WorldState<D>& w, const std::vector<DroppedPair<D>>& dropped,
                       const std::vector<std::int32_t>& fresh, bool frozenChanged);

}  // namespace rhizo
