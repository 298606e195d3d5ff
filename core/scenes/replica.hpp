#pragma once
/// Replicas of a run: the same state with every free body's velocity disturbed by a tiny random
/// amount, a disturbance with no physical meaning. A granular pull is chaotic, so replicas that
/// differ only by it measure how far chaos alone moves a result (its "chaos floor"), which a
/// difference between two settings must exceed before it means anything (tests/bench/README.md:
/// 2–5 % on the peak of the 40 mm reference pull).
///
/// Replica 0 is the state as it is; replica r > 0 adds to each component of every free body's
/// velocity a number uniform in [−kick, kick) drawn from a stream seeded by r, in the order of
/// the particle store: deterministic, and the same at any thread count. The world books the
/// change of kinetic energy as external work (World::setMotion), so the energy balance closes.

#include <cstdint>

#include "core/base/status.hpp"
#include "core/world/world.hpp"

namespace rhizo {

/// The default disturbance [m/s]: 1e-6 m/s, 1e-4 of a 0.01 m/s pull.
inline constexpr double kReplicaKick = 1e-6;

/// Disturbs `world` into replica `replica` (nothing for 0). kInvalidArgument when kick is
/// negative or not finite.
template <int D>
Status disturbIntoReplica(World<D>& world, std::uint64_t replica, double kick = kReplicaKick);

extern template Status disturbIntoReplica<2>(World<2>&, std::uint64_t, double);
extern template Status disturbIntoReplica<3>(World<3>&, std::uint64_t, double);

}  // namespace rhizo
