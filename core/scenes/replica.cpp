#include "core/scenes/replica.hpp"

#include <cmath>
#include <string>

#include "core/base/format.hpp"
#include "core/base/rng.hpp"

namespace rhizo {

template <int D>
Status disturbIntoReplica(World<D>& world, std::uint64_t replica, double kick) {
    if (!std::isfinite(kick) || kick < 0.0) {
        return invalidArgument("replica kick = " + fmt(kick) + " m/s: must be finite and >= 0");
    }
    if (replica == 0 || kick == 0.0) return Status::ok();
    Rng rng(replica);
    const auto& ps = world.state().particles;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        if (ps.motion[i] != Motion::kFree) continue;
        Vec<D> dv;
        for (int a = 0; a < D; ++a) dv[a] = rng.uniform(-kick, kick);
        // A free body keeps its own velocity through setMotion: prescribe the disturbed one for
        // an instant (the world books the energy change as external work), then free it.
        const ParticleId id = ps.id[i];
        const Vec<D> v = ps.velocity[i] + dv;
        const Spin<D> w = ps.spin[i];
        RHIZO_RETURN_IF_ERROR(world.setMotion(id, Motion::kPrescribed, v, w));
        RHIZO_RETURN_IF_ERROR(world.setMotion(id, Motion::kFree, v, w));
    }
    return Status::ok();
}

template Status disturbIntoReplica<2>(World<2>&, std::uint64_t, double);
template Status disturbIntoReplica<3>(World<3>&, std::uint64_t, double);

}  // namespace rhizo
