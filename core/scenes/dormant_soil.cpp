#include "core/scenes/dormant_soil.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/base/format.hpp"

namespace rhizo {

template <int D>
Result<std::size_t> freezeOutside(World<D>& world, const AxisBox<D>& active, MaterialId soil) {
    for (int k = 0; k < D; ++k) {
        if (!std::isfinite(active.lo[k]) || !std::isfinite(active.hi[k]) ||
            !(active.lo[k] < active.hi[k])) {
            return invalidArgument("active box: lo[" + std::to_string(k) + "] = " +
                                   fmt(active.lo[k]) + " m must be below hi[" + std::to_string(k) +
                                   "] = " + fmt(active.hi[k]) + " m, both finite");
        }
    }
    const auto& ps = world.state().particles;
    if (soil >= world.state().materials.count()) {
        return invalidArgument("soil material " + std::to_string(soil) +
                               " is not a material of the world");
    }
    std::vector<ParticleId> outside;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.motion[p] != Motion::kFree || ps.material[p] != soil) continue;
        const Vec<D>& x = ps.position[p];
        const bool inside =
            (x.array() >= active.lo.array()).all() && (x.array() < active.hi.array()).all();
        if (!inside) outside.push_back(ps.id[p]);
    }
    for (ParticleId id : outside) {
        RHIZO_RETURN_IF_ERROR(world.setMotion(id, Motion::kFrozen, Vec<D>::Zero(), zeroSpin<D>()));
    }
    return outside.size();
}

template <int D>
std::size_t frozenCount(const WorldState<D>& w) noexcept {
    const auto& m = w.particles.motion;
    return static_cast<std::size_t>(std::count(m.begin(), m.end(), Motion::kFrozen));
}

template Result<std::size_t> freezeOutside<2>(World<2>&, const AxisBox<2>&, MaterialId);
template Result<std::size_t> freezeOutside<3>(World<3>&, const AxisBox<3>&, MaterialId);
template std::size_t frozenCount<2>(const WorldState<2>&) noexcept;
template std::size_t frozenCount<3>(const WorldState<3>&) noexcept;

}  // namespace rhizo
