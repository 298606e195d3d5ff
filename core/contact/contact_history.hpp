#pragma once
/// History of one contact, carried from step to step and across neighbour-list rebuilds (by
/// merge join) and checkpoints. Both linear-family laws use the same struct; the plain linear
/// law leaves `rollingMoment` at zero.
///
/// Orientation (n̂ from i to j): `shearForce` is the elastic shear force on j — in 2D a scalar
/// along t̂ = perp(n̂), unchanged when the pair is swapped; in 3D a vector, negated when swapped.
/// `rollingMoment` is the moment on j; negated when swapped (2D and 3D).

#include <type_traits>

#include "core/math/vec.hpp"

namespace rhizo {

template <int D>
struct ContactHistory {
    Tangent<D> shearForce;  ///< elastic shear force on j [N]
    Spin<D> rollingMoment;  ///< elastic rolling moment on j [N·m]
    /// Overlap [m] the normal spring is measured from. 0 for ordinary contacts; a pair whose
    /// bond broke starts from its overlap at that moment, and the reference only ever shrinks
    /// (it follows the overlap down as the pair opens), so the chain creates no force by itself.
    double referenceOverlap;

    static ContactHistory zero() {
        ContactHistory h;
        if constexpr (D == 2) {
            h.shearForce = 0.0;
        } else {
            h.shearForce = Vec3::Zero();
        }
        h.rollingMoment = zeroSpin<D>();
        h.referenceOverlap = 0.0;
        return h;
    }
    /// The same history seen from the swapped pair (j, i).
    ContactHistory swapped() const {
        ContactHistory h = *this;
        if constexpr (D == 3) h.shearForce = -shearForce;
        h.rollingMoment = -rollingMoment;
        return h;
    }
};

static_assert(std::is_trivially_copyable_v<ContactHistory<2>>);
static_assert(sizeof(ContactHistory<2>) == 3 * sizeof(double));
static_assert(sizeof(ContactHistory<3>) == 7 * sizeof(double));

}  // namespace rhizo
