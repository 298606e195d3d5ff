/// World<D> mutators that extend the material tables and switch the time-step policy: used by
/// scenes that add bodies of a new kind to an existing world (roots into a prepared specimen).

#include <cmath>

#include "core/base/format.hpp"
#include "core/neighbor/neighbor_list.hpp"
#include "core/world/world.hpp"
#include "core/world/world_validation.hpp"

namespace rhizo {

template <int D>
Result<MaterialId> World<D>::addMaterial(double density,
                                         const std::vector<ContactParams>& withEach) {
    const MaterialTable& m = state_.materials;
    const std::size_t n = m.count();
    if (n >= 255) return invalidArgument("materials: at most 255 materials");
    if (withEach.size() != n + 1) {
        return invalidArgument(
            "addMaterial.withEach has " + std::to_string(withEach.size()) +
            " entries: must be one per existing material plus itself = " + std::to_string(n + 1));
    }
    MaterialTable next;
    next.density = m.density;
    next.density.push_back(density);
    next.bond = m.bond;
    next.contact.resize((n + 1) * (n + 1));
    for (std::size_t a = 0; a <= n; ++a) {
        for (std::size_t b = 0; b <= n; ++b) {
            // The new material n meets material k through withEach[k], itself through withEach[n].
            const std::size_t other = a == n ? b : a;
            next.contact[a * (n + 1) + b] =
                (a < n && b < n) ? m.contact[a * n + b] : withEach[other];
        }
    }
    RHIZO_RETURN_IF_ERROR(validateMaterials<D>(next, state_.settings.contactModel));
    state_.materials = std::move(next);
    return static_cast<MaterialId>(n);
}

template <int D>
Result<std::uint8_t> World<D>::addBondParams(const BondParams& params) {
    MaterialTable next = state_.materials;
    next.bond.push_back(params);
    RHIZO_RETURN_IF_ERROR(validateMaterials<D>(next, state_.settings.contactModel));
    state_.materials = std::move(next);
    return static_cast<std::uint8_t>(state_.materials.bond.size() - 1);
}

template <int D>
Status World<D>::setAdaptiveTimeStep(double maxTimeStep) {
    if (!std::isfinite(maxTimeStep) || maxTimeStep <= 0.0) {
        return invalidArgument("maxTimeStep = " + fmt(maxTimeStep) + " s: must be finite and > 0");
    }
    state_.settings.adaptiveTimeStep = true;
    state_.settings.timeStep = maxTimeStep;
    if (neighborsStale(state_)) rebuildNeighbors(state_, *exec_);
    return checkTimeStep();
}

template Result<MaterialId> World<2>::addMaterial(double, const std::vector<ContactParams>&);
template Result<MaterialId> World<3>::addMaterial(double, const std::vector<ContactParams>&);
template Result<std::uint8_t> World<2>::addBondParams(const BondParams&);
template Result<std::uint8_t> World<3>::addBondParams(const BondParams&);
template Status World<2>::setAdaptiveTimeStep(double);
template Status World<3>::setAdaptiveTimeStep(double);

}  // namespace rhizo
