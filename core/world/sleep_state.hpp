#pragma once
/// The state of sleeping grains (core/world/sleep.hpp), saved in checkpoints. Columns are indexed
/// by stable id (ParticleStore::indexOfId), so a re-sort leaves them alone; they grow to the id
/// count at the next check (a body added since starts awake, with nothing counted).

#include <cstdint>

#include "core/base/column.hpp"
#include "core/contact/contact_history.hpp"
#include "core/math/vec.hpp"
#include "core/particles/particle_store.hpp"

namespace rhizo {

/// The contacts a sleeper has with other frozen bodies: not listed while both bodies are frozen
/// (a frozen body pairs only with live ones), so the neighbour build keeps their history here,
/// keyed by stable ids, and gives it back when the pair is listed again (one of them woke). A
/// pair whose two bodies are frozen does not change, so the history given back is exactly the
/// one it had when it left the lists (core/neighbor/kept_contacts.hpp).
template <int D>
struct KeptContacts {
    Column<ParticleId> a;               ///< the lower stable id, ascending (then by b)
    Column<ParticleId> b;               ///< the higher stable id
    Column<ContactHistory<D>> history;  ///< the pair's history with a as its first body

    std::size_t size() const noexcept { return a.size(); }
};

template <int D>
struct SleepState {
    Column<std::int32_t> calm;    ///< consecutive calm checks of an awake grain
    Column<std::uint8_t> asleep;  ///< 1: frozen by sleeping (not dormant soil)
    /// 1: live (not frozen) at the last check and not woken by it: its contacts with sleepers
    /// were listed then, so a change of their force is a change of the sleepers' load. A contact
    /// with a body that became live since (woken, added) is new: it joins the reference load.
    Column<std::uint8_t> liveAtCheck;
    Column<Vec<D>> load;          ///< sleeper's reference load from its live contacts [N]
    Column<double> loadScale;     ///< sleeper's Σ|F_c| when it fell asleep [N]
    std::int64_t fellAsleep = 0;  ///< grains that fell asleep so far
    std::int64_t wokeUp = 0;      ///< sleepers woken so far
    KeptContacts<D> kept;         ///< the sleepers' contacts with frozen bodies (not listed)
};

}  // namespace rhizo
