#pragma once
/// Gather (DESIGN §3, step 5) and integration (step 6). Wall motion is walls/wall_motion.hpp.
///
/// Gather: per particle, the sum over its unbonded pairs as first body (which the contact pass
/// leaves in ParticleStore::force/torque), then the slots of its bonded pairs as first body, then
/// the slots where it is the second body, then its wall contacts — always in that order, so the
/// sums do not depend on threads.
/// Integration: central differences (leapfrog) for translation and rotation,
///   v(t+Δt/2) = v(t−Δt/2) + Δt·(F + m·g + F_ext + F_d)/m,  x(t+Δt) = x(t) + Δt·v(t+Δt/2),
/// with optional local (Cundall) damping F_d,k = −α·|F_k|·sign(v_k) per degree of freedom.
/// Prescribed bodies take their prescribed velocity and spin whatever the force; the work the
/// forces do on them is accumulated for the watchdog's energy balance.

#include "core/exec/exec.hpp"
#include "core/world/world_state.hpp"

namespace rhizo {

template <int D>
void gatherForces(WorldState<D>& w, Exec& exec);

struct IntegrationReport {
    double maxDisplacement;  ///< max |x − x_ref| + radius growth since the last build [m]
    double workOnBodies;     ///< external work on the particles this step [J]: by prescribed
                             ///< bodies through their contacts, and by external loads
};

template <int D>
IntegrationReport integrate(WorldState<D>& w, Exec& exec);

/// Closes a step's bookkeeping: adds the work on the bodies and `wallWork` [J] (walls/
/// wall_motion.hpp) to the watchdog's external work, keeps the displacement for the
/// neighbour-list trigger, and advances the step count and the time by Δt.
template <int D>
void finishStep(WorldState<D>& w, const IntegrationReport& moved, double wallWork) noexcept;

}  // namespace rhizo
