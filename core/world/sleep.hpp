#pragma once
/// Sleeping grains (issue 17 §3: nothing spent on soil that does not move). Dormant soil is
/// frozen by the scene beyond a margin of the root; sleeping freezes, on its own, the grains that
/// have come to rest anywhere outside a margin of the root, and wakes them when a neighbour moves.
/// It is built on the same mechanism (Motion::kFrozen: a frozen body pairs only with live ones,
/// costs nothing in the per-body passes and keeps the contacts it has with live bodies).
///
/// Every settings.sleep.checkEvery steps (at the end of the step; decisions read only the state,
/// in dense-index and pair order, serially, so they are the same at any thread count):
/// - a free grain of the soil material, not bonded, not touching a moving wall (a velocity or an
///   engaged servo) and outside the box around every non-soil or prescribed body widened by
///   rootMargin, is calm when |v| < v_sleep, |ω|·R < v_sleep and |F + m·g + F_ext| ≤ f_sleep ·
///   Σ|F_c| (m|g| without contacts); after calmChecks calm checks in a row it falls asleep:
///   frozen, v = ω = 0 (its kinetic energy booked as external work for the watchdog). It keeps
///   the load L_ref it gets from its live contacts, walls and external force then, and Σ|F_c|.
/// - a sleeper wakes (free, at rest) when a live body touching it moves faster than v_wake, when
///   |L − L_ref| > f_wake · Σ|F_c| (L over the contacts listed at the last check too: a contact
///   with a body woken since joins L_ref instead, so a waking grain does not wake its sleeping
///   neighbours by the mere return of their contact), or when it is inside the root's margin.
/// - at every other step, a sleeper touched by a live body faster than v_wake wakes at once: an
///   impact lasts a few contact times, far less than checkEvery steps, and a check would miss it.
///   That test visits the listed pairs only (no sums, no allocation unless someone wakes). A
///   woken grain resumes at rest, so waking spreads only as far as the grains it reaches move.
/// v_sleep = sleepSpeedRatio·√(|g|·2R), v_wake likewise (world_settings.hpp says why).
///
/// What it approximates: a sleeper is a fixed body, as dormant soil is. Its contacts with other
/// frozen bodies are not listed while both are frozen; their history (tangential spring, rolling
/// moment) is kept by stable ids and given back unchanged when the pair is listed again
/// (core/neighbor/kept_contacts.hpp), so a grain that sleeps and wakes keeps its frictional
/// support: it resumes exactly the contacts it fell asleep with. What remains is that a sleeper
/// is rigid until a check sees its load change. Measured (tests/bench/README.md, "Sleeping"): a
/// bed at rest runs ~12× faster with its result unchanged to 1e-5; a bed ploughed at 5 mm/s
/// sleeps by half, runs in the same time (every change of the sleepers rebuilds the lists), keeps
/// its height to 0.01 mm and gives a plough force 17 % high (inside the scatter with
/// wakeForceRatio 0.02); at 50 mm/s it hardly sleeps and runs 2× slower: use it for quiet
/// stages. Stresses summed over contacts miss the frozen–frozen ones (dormant_soil.hpp).

#include <cstddef>

#include "core/world/world_state.hpp"

namespace rhizo {

/// What one sleep check did.
struct SleepReport {
    std::size_t fellAsleep = 0;  ///< grains frozen by this check
    std::size_t woke = 0;        ///< sleepers freed by this check
};

/// When settings.sleep is enabled: the sleep check when the step count is a multiple of its
/// checkEvery, the wake test of touching fast bodies otherwise (nothing when it is off). A change
/// regroups the bodies at the next neighbour build, as World::setMotion does.
template <int D>
SleepReport sleepPass(WorldState<D>& w);

/// The number of sleeping grains.
template <int D>
std::size_t sleeperCount(const WorldState<D>& w) noexcept;

/// Frees every sleeping grain (at rest, as it slept) and returns how many: World::setSleep calls
/// it when sleeping is switched off, so that no grain stays frozen with nothing left to wake it.
template <int D>
std::size_t wakeAllSleepers(WorldState<D>& w);

}  // namespace rhizo
