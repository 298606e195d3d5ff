#include "core/particles/particle_store.hpp"

#include <cassert>

namespace rhizo {

namespace {
template <class Col>
void permuteColumn(Col& column, std::span<const std::int32_t> order) {
    Col sorted(column.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = column[order[k]];
    column.swap(sorted);
}
}  // namespace

template <int D>
void ParticleStore<D>::permute(std::span<const std::int32_t> order) {
    assert(order.size() == size());
    permuteColumn(position, order);
    permuteColumn(velocity, order);
    permuteColumn(spin, order);
    permuteColumn(force, order);
    permuteColumn(torque, order);
    permuteColumn(radius, order);
    permuteColumn(mass, order);
    permuteColumn(invMass, order);
    permuteColumn(invInertia, order);
    permuteColumn(inertia, order);
    permuteColumn(material, order);
    permuteColumn(motion, order);
    permuteColumn(prescribedVelocity, order);
    permuteColumn(prescribedSpin, order);
    permuteColumn(externalForce, order);
    permuteColumn(id, order);
    permuteColumn(referencePosition, order);
    permuteColumn(referenceRadius, order);
    for (std::size_t k = 0; k < size(); ++k) indexOfId[id[k]] = static_cast<std::int32_t>(k);
}

template <int D>
void ParticleStore<D>::refreshInverse(std::size_t k) noexcept {
    const bool free = motion[k] == Motion::kFree;
    invMass[k] = free ? 1.0 / mass[k] : 0.0;
    invInertia[k] = free ? 1.0 / inertia[k] : 0.0;
}

template struct ParticleStore<2>;
template struct ParticleStore<3>;

}  // namespace rhizo
