#pragma once
/// ParticleStore<D>: struct-of-arrays storage of every body in a World (soil grains and root
/// nodes alike). Loops run over dense indices 0..size(); the order changes when the neighbour
/// grid re-sorts particles spatially, so anything that must survive a re-sort holds the stable
/// `id` and maps it through `indexOf(id)`.
///
/// Hot arrays (position, velocity, spin, force, torque, radius, inverse mass/inertia) are kept
/// apart from cold ones (material, motion mode, stable id, reference position).
/// Units: SI. In 2D a body is a disk of unit thickness; mass and inertia are per metre.
/// Thread-safety: passes write disjoint indices; structural changes (add, permute) are serial.

#include <cstdint>
#include <span>
#include <vector>

#include "core/base/column.hpp"
#include "core/math/vec.hpp"

namespace rhizo {

using ParticleId = std::int32_t;
using MaterialId = std::uint8_t;

/// How a particle moves. Free bodies follow Newton's law; prescribed bodies move with their
/// prescribed velocity and spin whatever the forces (clamps, fixed obstacles: velocity 0).
/// Frozen bodies are dormant soil ("nothing spent on soil that does not move"): held still where
/// they are, and the contacts between two frozen bodies are not listed, so that they cost nothing.
/// A frozen body still pushes the free bodies it touches, as a fixed obstacle does; its own force
/// and torque totals miss its frozen–frozen contacts. Waking it (setMotion to kFree) lists those
/// contacts again at the next step, with their tangential and rolling history started afresh.
enum class Motion : std::uint8_t { kFree = 0, kPrescribed = 1, kFrozen = 2 };

template <int D>
struct ParticleStore {
    // hot
    Column<Vec<D>> position;    ///< [m]
    Column<Vec<D>> velocity;    ///< [m/s]
    Column<Spin<D>> spin;       ///< angular velocity [rad/s]
    Column<Vec<D>> force;       ///< total force of the current step [N]
    Column<Spin<D>> torque;     ///< total torque of the current step [N·m]
    Column<double> radius;      ///< [m]
    Column<double> mass;        ///< [kg] (2D: per metre of thickness unless set explicitly)
    Column<double> invMass;     ///< [1/kg]; 0 for prescribed and frozen bodies
    Column<double> invInertia;  ///< [1/(kg·m²)]; 0 for prescribed and frozen bodies
    // cold
    Column<double> inertia;             ///< [kg·m²]
    Column<MaterialId> material;        ///< index into the world's material table
    Column<Motion> motion;              ///< free, prescribed or frozen
    Column<Vec<D>> prescribedVelocity;  ///< [m/s], used when motion == kPrescribed (0 when frozen)
    Column<Spin<D>> prescribedSpin;    ///< [rad/s], used when motion == kPrescribed (0 when frozen)
    Column<Vec<D>> externalForce;      ///< constant applied load [N] (2D: N/m), free bodies
    Column<ParticleId> id;             ///< stable id, survives re-sorts
    Column<Vec<D>> referencePosition;  ///< position at the last neighbour-list build [m]
    Column<double> referenceRadius;    ///< radius at the last neighbour-list build [m]
    Column<std::int32_t> indexOfId;    ///< dense index of each stable id (size = next id)

    std::size_t size() const noexcept { return position.size(); }
    std::int32_t indexOf(ParticleId stableId) const noexcept { return indexOfId[stableId]; }

    /// Applies a permutation: new index k holds the particle that was at old index order[k].
    void permute(std::span<const std::int32_t> order);
    /// Restores invMass/invInertia from mass/inertia and the motion mode.
    void refreshInverse(std::size_t index) noexcept;
};

}  // namespace rhizo
