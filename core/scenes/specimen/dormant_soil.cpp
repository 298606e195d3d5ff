#include "core/scenes/specimen/dormant_soil.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/base/format.hpp"

namespace rhizo {

namespace {

template <int D>
Status validateRegion(const World<D>& world, const AxisBox<D>& box, const char* name,
                      MaterialId soil) {
    for (int k = 0; k < D; ++k) {
        if (!std::isfinite(box.lo[k]) || !std::isfinite(box.hi[k]) || !(box.lo[k] < box.hi[k])) {
            return invalidArgument(std::string(name) + ": lo[" + std::to_string(k) +
                                   "] = " + fmt(box.lo[k]) + " m must be below hi[" +
                                   std::to_string(k) + "] = " + fmt(box.hi[k]) + " m, both finite");
        }
    }
    if (soil >= world.state().materials.count()) {
        return invalidArgument("soil material " + std::to_string(soil) +
                               " is not a material of the world");
    }
    return Status::ok();
}

template <int D>
bool contains(const AxisBox<D>& box, const Vec<D>& x) noexcept {
    return (x.array() >= box.lo.array()).all() && (x.array() < box.hi.array()).all();
}

/// Sets `to` on every body of material `soil` now in motion `from` whose centre is inside
/// `box` (or outside it, with `inside` false); returns how many.
template <int D>
Result<std::size_t> switchMotion(World<D>& world, const AxisBox<D>& box, bool inside,
                                 MaterialId soil, Motion from, Motion to) {
    const auto& ps = world.state().particles;
    std::vector<ParticleId> chosen;
    for (std::size_t p = 0; p < ps.size(); ++p) {
        if (ps.motion[p] != from || ps.material[p] != soil) continue;
        if (contains(box, ps.position[p]) == inside) chosen.push_back(ps.id[p]);
    }
    for (ParticleId id : chosen) {
        RHIZO_RETURN_IF_ERROR(world.setMotion(id, to, Vec<D>::Zero(), zeroSpin<D>()));
    }
    return chosen.size();
}

}  // namespace

template <int D>
Result<std::size_t> freezeOutside(World<D>& world, const AxisBox<D>& active, MaterialId soil) {
    RHIZO_RETURN_IF_ERROR(validateRegion(world, active, "active box", soil));
    return switchMotion(world, active, false, soil, Motion::kFree, Motion::kFrozen);
}

template <int D>
Result<std::size_t> wakeInside(World<D>& world, const AxisBox<D>& box, MaterialId soil) {
    RHIZO_RETURN_IF_ERROR(validateRegion(world, box, "wake box", soil));
    return switchMotion(world, box, true, soil, Motion::kFrozen, Motion::kFree);
}

template <int D>
std::size_t frozenCount(const WorldState<D>& w) noexcept {
    const auto& m = w.particles.motion;
    return static_cast<std::size_t>(std::count(m.begin(), m.end(), Motion::kFrozen));
}

template Result<std::size_t> freezeOutside<2>(World<2>&, const AxisBox<2>&, MaterialId);
template Result<std::size_t> freezeOutside<3>(World<3>&, const AxisBox<3>&, MaterialId);
template Result<std::size_t> wakeInside<2>(World<2>&, const AxisBox<2>&, MaterialId);
template Result<std::size_t> wakeInside<3>(World<3>&, const AxisBox<3>&, MaterialId);
template std::size_t frozenCount<2>(const WorldState<2>&) noexcept;
template std::size_t frozenCount<3>(const WorldState<3>&) noexcept;

}  // namespace rhizo
