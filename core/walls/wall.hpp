#pragma once
/// Walls: infinite planes that particles touch on their inner side (the side `normal` points
/// to). They use the same contact laws as particle pairs, as an infinite-mass, infinite-radius
/// partner that does not rotate. A wall moves with a prescribed velocity, or a servo sets its
/// velocity along its normal to hold a target force or stress (physics.md §7, direct shear).
/// An axis-aligned box is a set of 2·D planes facing inwards (`boxWalls`).

#include <cstdint>
#include <vector>

#include "core/base/column.hpp"
#include "core/math/vec.hpp"
#include "core/particles/particle_store.hpp"

namespace rhizo {

/// Holds the compressive force the particles exert on a wall along −normal at a target.
/// Per step the wall velocity along its normal is v = relaxation·(F − F*)/(Σk_n·Δt) pointing
/// away from the particles when F > F* — a fraction `relaxation` of the force error is closed
/// per step through the current contact stiffness — capped at `maxSpeed`.
struct ServoSettings {
    bool enabled = false;
    double targetForce = 0.0;   ///< F* [N] (2D: N/m); used when targetStress is 0
    double targetStress = 0.0;  ///< σ* [Pa], compression positive; F* = σ*·area when > 0
    double area = 0.0;          ///< wall area the stress acts on [m²] (2D: m per m)
    double relaxation = 0.2;    ///< fraction of the force error closed per step [-], (0, 1]
    double maxSpeed = 0.1;      ///< [m/s], > 0

    double target() const noexcept { return targetStress > 0.0 ? targetStress * area : targetForce; }
};

template <int D>
struct WallSpec {
    Vec<D> point = Vec<D>::Zero();   ///< a point on the plane [m]
    Vec<D> normal = Vec<D>::Zero();  ///< towards the particles; normalised on creation
    Vec<D> velocity = Vec<D>::Zero();  ///< prescribed velocity [m/s] (servo: along normal)
    MaterialId material = 0;
    ServoSettings servo;
};

template <int D>
struct WallStore {
    std::vector<WallSpec<D>> spec;
    std::vector<Vec<D>> force;           ///< force the particles exert on each wall [N]
    std::vector<double> contactStiffness;  ///< Σk_n of the wall's contacts this step [N/m]
    std::vector<Vec<D>> displacementSinceBuild;  ///< [m], for the neighbour-list trigger

    std::size_t size() const noexcept { return spec.size(); }
};

/// The 2·D inward-facing planes of the box [lo, hi].
template <int D>
std::vector<WallSpec<D>> boxWalls(const Vec<D>& lo, const Vec<D>& hi, MaterialId material) {
    std::vector<WallSpec<D>> walls;
    for (int axis = 0; axis < D; ++axis) {
        WallSpec<D> low;
        low.point = lo;
        low.normal = Vec<D>::Unit(axis);
        low.material = material;
        WallSpec<D> high;
        high.point = hi;
        high.normal = -Vec<D>::Unit(axis);
        high.material = material;
        walls.push_back(low);
        walls.push_back(high);
    }
    return walls;
}

}  // namespace rhizo
